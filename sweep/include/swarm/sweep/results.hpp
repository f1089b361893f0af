#pragma once
// Aggregation of the runs' summary.json files into DIR/results.csv.
//
// One row per run in expand() order. Columns:
//   run_id, <axis names...>, seed, engine, vendor, status, reference_id,
//   per phase P (names in order of first appearance over the runs):
//     P_converged (1/0), P_t_converge [s, absolute], P_convergence_time [s after the phase's
//     start], P_energy_end [m^2/s], P_energy_gap [m^2/s],
//     P_pattern_error [m], P_min_separation [m], P_separation_violations [-],
//     P_max_speed_dev [m/s], P_mean_neighbours [-], P_lambda2 [-]
//   min_separation [m] (whole run), t_end [s],
//   links_offered, links_dropped, links_delayed, links_used, links_rejected, links_expired
//   [samples],
//   states_hash,
//   reproducible (1: sim/lockstep, a pure function of scenario and seed; 0: realtime, wall-clock
//   scheduling enters), udp_received, udp_dropped, udp_drop_fraction (the run's network namespace
//   counters, scripts/lossy-netns.sh; empty when the run was not wrapped), delivered_fraction
//   (states the agents received over states their peers published: sum of the agents'
//   counters.json `offered` over (N - 1) x sum of their `steps`; empty for sim), state_age_p50,
//   state_age_p99 [s] (mean over the agents of the percentiles of their counters.json
//   timing.state_age_s: how old a neighbour's state is when used; empty for sim)
// P_energy_gap = E_end(run, P) - E_end(reference run of the same seed, P): the potential
// minimum of a phase is the energy the ideal-communication run reaches at its end
// (docs/study.md). Numbers: shortest round-trip decimal; missing/null/NaN: empty; inf: "inf".
// Wall time is not in results.csv (so a rerun gives an identical file): see timing.csv.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "swarm/sweep/sweep.hpp"

namespace swarm::sweep {

/// The outcome of one run as the aggregation sees it.
struct RunResult {
    std::string status;                     ///< "ok", "failed", "pending"
    std::optional<nlohmann::json> summary;  ///< summary.json when status == "ok"
    /// Measured transport facts: {"udp_received", "udp_dropped", "delivered_fraction",
    /// "state_age_p50", "state_age_p99"} (any subset), gathered by the sweep command from the
    /// run directory.
    std::optional<nlohmann::json> transport;
};

/// The delivered fraction of a DDS run from its agents' counters.json contents (one per
/// agent): sum over agents i and senders j != i of links[j].offered, over (N - 1) x the sum of
/// the agents' steps. nullopt when fewer than 2 agents or no steps.
[[nodiscard]] std::optional<double> delivered_fraction(const std::vector<nlohmann::json>& counters);

/// Mean over the agents' counters.json of timing.state_age_s.<key> (key "p50", "p99") [s];
/// nullopt when no agent reports it.
[[nodiscard]] std::optional<double> mean_state_age(const std::vector<nlohmann::json>& counters,
                                                   const std::string& key);

/// results.csv text; results[i] belongs to runs[i]. `engine` is the sweep's engine name.
[[nodiscard]] std::string results_csv(const SweepSpec& spec, const std::vector<RunSpec>& runs,
                                      const std::vector<RunResult>& results,
                                      const std::string& engine);

/// Formats a JSON value as a CSV cell (numbers shortest round-trip, bools 1/0, null empty,
/// strings as is, quoted if they hold ',' or '"').
[[nodiscard]] std::string csv_cell(const nlohmann::json& value);

}  // namespace swarm::sweep
