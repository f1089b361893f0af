#pragma once
// The step logic of one distributed agent, independent of the middleware and of the time source
// (pure: no DDS, no clock, no printing). The runtime feeds it commands and peer samples and
// tells it which step to compute; a realtime clock and a lockstep grant (issue 5) only differ in
// when they call step() and which instant they pass as a sample's latency base.
//
// Step k (t_k = k dt, dt = 1 / network.state_rate_hz), the same order as the in-process engine:
//   1. release the latency queue up to t_k and expire stale peers (LinkFilter::advance);
//   2. neighbours: kd-tree over the peer table, closed ball of network.sensing_radius around the
//      own position, ascending id (NeighbourSelector; dead-reckoned to t_k if
//      network.dead_reckoning);
//   3. the phase in force at step k (the command with the latest start step <= k) and the
//      formation origin at t_k (PhaseSchedule, the same closed form as sim::Schedule);
//   4. sim::step_agent, with the seeded switch perturbation (sim::switch_perturbation) on the
//      first step this agent computes in a new phase > 0;
//   5. the own state x_{k+1} at t_{k+1}, to be published.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "swarm/agent/link_filter.hpp"
#include "swarm/agent/neighbours.hpp"
#include "swarm/agent/peer_table.hpp"
#include "swarm/guidance/params.hpp"
#include "swarm/mw/messages.hpp"
#include "swarm/plant/factory.hpp"
#include "swarm/plant/vehicle.hpp"
#include "swarm/sim/scenario.hpp"

namespace swarm::agent {

/// A formation phase as commanded by the supervisor (msg::FormationCommand, Eigen-typed).
struct PhaseCommand {
    std::uint64_t seq = 0;     ///< supervisor's command sequence number
    std::uint32_t phase = 0;   ///< phase index in the scenario
    double t_effective = 0.0;  ///< simulation time from which the phase applies [s]
    guidance::PhaseParams params;
};

/// Phase i of the scenario as the supervisor commands it, numbered seq: the one conversion
/// scenario -> command (the supervisor, the in-process network engine and `swarm sim` all use it).
[[nodiscard]] PhaseCommand phase_command(const sim::Scenario& scenario, std::size_t i,
                                         std::uint64_t seq);
/// PhaseCommand <-> the wire message: the one place the phase parameters are copied field by field.
[[nodiscard]] msg::FormationCommand to_message(const PhaseCommand& c) noexcept;
[[nodiscard]] PhaseCommand from_message(const msg::FormationCommand& m) noexcept;
/// PeerState <-> the wire message.
[[nodiscard]] PeerState from_message(const msg::AgentState& m) noexcept;
[[nodiscard]] msg::AgentState to_message(const PeerState& s) noexcept;

/// The phases known from commands, on the agent's step grid.
class PhaseSchedule {
  public:
    explicit PhaseSchedule(double dt) : dt_(dt) {}
    /// Adds or replaces (newer seq wins) the command of a phase index. Returns true if the
    /// schedule changed. Commands with a non-finite or negative t_effective are ignored.
    bool add(const PhaseCommand& c);
    /// The command in force during step k, or nullptr if none starts at or before k.
    [[nodiscard]] const PhaseCommand* in_force(std::int64_t k) const noexcept;
    /// Formation origin at t_k, world [m]: sum over the phases of u_x * steps * dt, the closed
    /// form of sim::Schedule::formation_origin. Before the first known phase its u_x is assumed.
    [[nodiscard]] Eigen::Vector3d origin(std::int64_t k) const noexcept;
    [[nodiscard]] std::int64_t start_step(const PhaseCommand& c) const noexcept;
    [[nodiscard]] bool empty() const noexcept { return commands_.empty(); }

  private:
    double dt_;
    std::vector<PhaseCommand> commands_;  ///< ascending (start step, phase)
};

struct AgentStepResult {
    PeerState state;                      ///< own state after the step (x_{k+1} at t_{k+1})
    std::uint32_t phase = 0;              ///< phase index applied in this step
    bool phase_changed = false;           ///< first step of this agent in that phase
    std::size_t neighbours = 0;           ///< neighbours used
    double max_neighbour_distance = 0.0;  ///< farthest neighbour used, from the own position [m]
};

class AgentCore {
  public:
    /// Builds the vehicle at its seeded initial state (sim::initial_states(scenario)[id]), the
    /// link model (seed = scenario.seed) and the peer table. Throws ConfigError.
    AgentCore(const sim::Scenario& scenario, std::uint32_t id);
    AgentCore(const AgentCore&) = delete;
    AgentCore& operator=(const AgentCore&) = delete;

    [[nodiscard]] std::uint32_t id() const noexcept { return id_; }
    [[nodiscard]] double dt() const noexcept { return dt_; }
    /// Steps in the scenario duration.
    [[nodiscard]] std::int64_t total_steps() const noexcept { return total_steps_; }

    /// A formation command from the supervisor. Returns true if the schedule changed.
    bool command(const PhaseCommand& c) { return schedule_.add(c); }
    /// True once a phase is in force at step k.
    [[nodiscard]] bool ready(std::int64_t k) const noexcept { return schedule_.in_force(k); }

    /// A peer sample taken from the middleware (see LinkFilter::offer for the times).
    LinkFilter::Outcome offer(const PeerState& s, double latency_base, double now) noexcept;

    /// Computes step k. Never throws; a step with no phase in force holds the state.
    AgentStepResult step(std::int64_t k) noexcept;

    /// Starts the agent at step k0 > 0 (a late or restarted agent): its seeded initial state
    /// is moved with the formation origin at t_k0 (the box is around the moving origin).
    void start_at(std::int64_t k0);

    /// The own state now (before the first step: the initial state at t = 0), seq = 0.
    [[nodiscard]] PeerState state() const noexcept;

    /// Interest management: forgets the peers not in `keep` (LinkFilter::retain_only).
    void retain_only(std::span<const std::uint32_t> keep) noexcept { filter_.retain_only(keep); }

    [[nodiscard]] const LinkFilter& links() const noexcept { return filter_; }
    [[nodiscard]] std::span<const std::uint32_t> neighbour_ids() const noexcept {
        return selector_.ids();
    }
    [[nodiscard]] const plant::Vehicle& vehicle() const noexcept { return *vehicle_; }

  private:
    std::uint32_t id_;
    double dt_;
    std::int64_t total_steps_;
    double sensing_radius_;
    std::uint64_t seed_;
    bool perturb_;
    bool dead_reckoning_;
    double amplitude_;
    plant::VehicleConfig vehicle_config_;
    std::unique_ptr<plant::Vehicle> vehicle_;
    LinkFilter filter_;
    NeighbourSelector selector_;
    PhaseSchedule schedule_;
    std::optional<std::uint32_t> last_phase_;
    std::int64_t k_ = 0;  ///< step index of the current state
    std::uint32_t neighbours_ = 0;
};

/// Peer table limits, timeout and identity of an agent of this scenario.
[[nodiscard]] PeerTableConfig peer_table_config(const sim::Scenario& scenario, std::uint32_t id);

}  // namespace swarm::agent
