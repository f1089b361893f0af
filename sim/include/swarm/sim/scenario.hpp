#pragma once
// Scenario files (YAML): the complete, validated description of a run.
//
// Every field has a unit, a default and an allowed range (scenario_schema(); the table is
// printed by `swarm check --schema` and reproduced in docs/scenario-format.md). Unknown keys are
// errors, so typos do not silently fall back to defaults. Errors are ConfigError with messages
// `FILE:LINE: field 'phases[1].mu': value 99 out of range [-10, 10]`, or, for a command-line
// override, `--set phases[1].mu=99: field 'phases[1].mu': ...`.
//
// Phases inherit every field they omit from the previous phase (phase 0 from the defaults).

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "swarm/guidance/link_model.hpp"
#include "swarm/guidance/metrics.hpp"
#include "swarm/guidance/params.hpp"
#include "swarm/plant/factory.hpp"

namespace swarm::sim {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// `agents.init`: the seeded initial-condition generator.
struct InitConfig {
    std::string generator = "uniform_box";               ///< only "uniform_box" so far
    Eigen::Vector3d box_min{-10.0, -10.0, -10.0};        ///< box corner, formation frame at t=0 [m]
    Eigen::Vector3d box_max{10.0, 10.0, 10.0};           ///< box corner, formation frame at t=0 [m]
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< initial velocity, world [m/s]
    double min_separation = 1.0;                         ///< between any two initial positions [m]
    std::optional<std::uint64_t> seed;                   ///< generator seed; absent: the run seed
};

/// `agents`.
struct AgentsConfig {
    int count = 10;  ///< number of agents, ids 0..count-1
    InitConfig init;
};

/// `time`: fixed-step integration.
struct TimeConfig {
    double dt = 0.01;              ///< integration step [s]
    double duration = 100.0;       ///< simulated time [s]
    double output_interval = 0.1;  ///< spacing of the output frames [s] (rounded to steps)
};

/// One entry of `phases`: parameters in force from t_start to the next phase's t_start.
struct Phase {
    std::string name;      ///< e.g. "A"
    double t_start = 0.0;  ///< [s]
    guidance::PhaseParams params;
};

/// `perturbation`: seeded symmetry breaking at every phase switch (errata item 8).
struct PerturbationConfig {
    bool enabled = true;
    double amplitude = 1e-3;  ///< displacement of each agent at a switch [m]
};

/// `constraints`: the limits the parameters were chosen for (checked by `swarm check`, and
/// reported against the run's metrics).
struct Constraints {
    double max_speed_dev = kInf;  ///< bound on |xdot - u_c| [m/s] (Table 1: 5, Table 2: 3.8)
    double min_separation = 0.0;  ///< required pairwise separation [m] (Table 1: 1, Table 2: 2)
};

/// `network`: what each agent perceives of the others.
/// Interest management (issue 14): an agent receives full-rate states only of the agents whose
/// latest beacon lies within sensing_radius + margin of its own; beacons (position, velocity) go
/// to everyone at beacon_rate_hz. docs/middleware.md "Interest management".
struct InterestConfig {
    bool enabled = false;
    /// Extra distance beyond the sensing radius [m]; < 0: auto = interest_margin(scenario).
    double margin = -1.0;
    double hysteresis = 1.0;       ///< an agent leaves the set beyond radius + margin + this [m]
    double beacon_rate_hz = 2.0;   ///< beacon publication rate [Hz] (<= state_rate_hz)
    double discovery_delay = 0.2;  ///< a beacon is used this long after its step [s]
};

struct NetworkConfig {
    double sensing_radius = kInf;  ///< neighbours used by the repulsion [m]
    double state_rate_hz = 50.0;   ///< state publication rate (distributed runs) [Hz]
    double stale_timeout = 0.5;    ///< peer state older than this is dropped (distributed) [s]
    guidance::LinkConfig links;    ///< per-link impairments (agents, and `swarm sim` via
                                   ///< agent::NetworkEngine)
    /// Mitigation beyond the paper: a neighbour's position is extrapolated from its last
    /// received state by its velocity times the state's age (dead reckoning).
    bool dead_reckoning = false;
    InterestConfig interest;
    /// Real UDP loss under DDS (issue 19): each datagram received is dropped with this
    /// probability in a network namespace of the run (scripts/lossy-netns.sh). Only `swarm sweep`
    /// acts on it (engines realtime and lockstep wrap the run); other commands ignore it [-].
    double transport_loss = 0.0;
    /// QoS of the state topic in realtime runs (issue 19): "best_effort" (profile `state`, the
    /// default), "reliable_1" / "reliable_8" (profiles `state_reliable_1` / `state_reliable_8`:
    /// RELIABLE, KEEP_LAST 1 / 8). Lockstep runs keep their own reliable profile.
    std::string state_qos = "best_effort";
};

struct Scenario {
    std::string name;              ///< `name`, default: the file stem
    std::string description;       ///< free text
    std::filesystem::path source;  ///< the file it was loaded from ("" for a string)
    std::uint64_t seed = 1;        ///< run seed (--seed overrides it)
    AgentsConfig agents;
    plant::VehicleConfig vehicle;  ///< airframe resolved relative to the scenario file
    TimeConfig time;
    std::vector<Phase> phases;  ///< ascending t_start, phases[0].t_start == 0
    PerturbationConfig perturbation;
    Constraints constraints;
    NetworkConfig network;
    guidance::MetricsOptions metrics;  ///< sensing_radius copied from network

    /// The seed of the initial-condition generator (agents.init.seed or the run seed).
    [[nodiscard]] std::uint64_t init_seed() const { return agents.init.seed.value_or(seed); }
    /// End of phase i [s]: the next phase's t_start, or the duration for the last phase.
    [[nodiscard]] double phase_end(std::size_t i) const;
    /// Phase windows for the metrics, clipped to the duration (phases starting later dropped).
    [[nodiscard]] std::vector<guidance::PhaseWindow> phase_windows() const;
};

/// Interest management on the control grid (dt = 1 / network.state_rate_hz).
struct InterestTiming {
    std::int64_t beacon_period = 1;    ///< B: beacons at steps k with k % B == 0
    std::int64_t discovery_delay = 0;  ///< D: steps after a beacon step before it is used
    double margin = 0.0;               ///< resolved margin [m]
    /// The beacon step the interest set of step k is computed from: max(0, floor((k-D)/B) B).
    [[nodiscard]] std::int64_t beacon_step_for(std::int64_t k) const noexcept;
    /// Longest time from an agent's state to the beacon its neighbours use for it: B + D steps.
    [[nodiscard]] double staleness(double dt) const noexcept {
        return static_cast<double>(beacon_period + discovery_delay) * dt;
    }
};
/// The automatic margin: two agents close at most at 2 constraints.max_speed_dev (the formation
/// speed u_c is common), for as long as the interest set can lag: the beacon period, the
/// discovery delay, the link latency and jitter: 2 v (1/beacon_rate + delay + latency + jitter).
/// Throws ConfigError if the speed bound is not finite.
[[nodiscard]] double interest_auto_margin(const Scenario& scenario);
/// B, D and the margin (explicit or auto) of the scenario. Throws ConfigError.
[[nodiscard]] InterestTiming interest_timing(const Scenario& scenario);

/// Loads and validates a scenario file, applying `FIELD=VALUE` overrides (validated like the
/// file: an override may not name an unknown field). Throws ConfigError.
Scenario load_scenario(const std::filesystem::path& file,
                       const std::vector<std::string>& overrides = {});

/// As load_scenario, from text; `source_name` is used in messages, relative paths resolve
/// against `base_dir`.
Scenario parse_scenario(const std::string& yaml_text, const std::string& source_name,
                        const std::vector<std::string>& overrides = {},
                        const std::filesystem::path& base_dir = {});

/// One row of the parameter schema.
struct FieldInfo {
    std::string path;           ///< e.g. "phases[].mu"
    std::string type;           ///< number, integer, bool, string, vec3, enum, path
    std::string unit;           ///< e.g. "m", "m^2/s", "-"
    std::string default_value;  ///< as text
    std::string range;          ///< allowed values as text, e.g. "[-10, 10]"
    std::string description;
};

/// The schema every scenario is validated against, in file order.
[[nodiscard]] const std::vector<FieldInfo>& scenario_schema();

/// The schema as a Markdown table (docs/scenario-format.md).
[[nodiscard]] std::string schema_markdown();

}  // namespace swarm::sim
