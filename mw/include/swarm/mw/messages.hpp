#pragma once
// Domain messages exchanged over the middleware: plain structs, no DDS types. Each backend
// converts between these and its generated IDL types in one file per concern (idl/swarm.idl is
// the wire definition; field order, units and frames are the same).
//
// World frame everywhere: x forward along the formation's travel, y left, z up [m].

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace swarm::msg {

using Vec3 = std::array<double, 3>;

/// Topic "swarm_state", keyed by id. Published by each agent at the control rate.
struct AgentState {
    std::uint32_t id = 0;          ///< agent id (key)
    std::uint64_t seq = 0;         ///< per-writer sequence number, +1 per sample
    std::uint64_t step = 0;        ///< simulation step index k of this state
    double t = 0.0;                ///< simulation time of this state [s]
    Vec3 position{};               ///< world frame [m]
    Vec3 velocity{};               ///< world frame [m/s]
    Vec3 euler{};                  ///< roll, pitch, yaw, world frame [rad]
    Vec3 body_rates{};             ///< p, q, r, body FRD axes [rad/s]
    std::uint32_t phase = 0;       ///< index of the formation phase the agent is applying
    std::uint32_t neighbours = 0;  ///< neighbours used in the step that produced this state;
                                   ///< in a step-0 announcement: the peers received so far [-]
};

/// Topic "swarm_command" (RELIABLE, TRANSIENT_LOCAL). A formation phase, effective at t_effective.
struct FormationCommand {
    std::uint64_t seq = 0;     ///< command sequence number (monotonic per supervisor)
    std::uint32_t phase = 0;   ///< phase index in the scenario
    double t_effective = 0.0;  ///< simulation time from which the phase applies [s]
    double mu = 0.0;           ///< bifurcation parameter [-]
    double r = 0.0;            ///< radius [m]
    double c_r = 0.0;          ///< repulsion amplitude [m^2/s]
    double l_r = 0.0;          ///< repulsion length [m]
    double c_h = 0.0;          ///< hyperbolic amplitude [m/s]
    double c_e = 0.0;          ///< exponential amplitude [m^2/s]
    double l_e = 0.0;          ///< exponential length scale [m^2]
    Vec3 k{};                  ///< formation vector (a, b, c) [-]
    double u_x = 0.0;          ///< formation speed along world x [m/s]
};

/// Topic "swarm_run" (RELIABLE, TRANSIENT_LOCAL). Start epoch and end of the run.
struct RunControl {
    std::uint64_t run_id = 0;    ///< identifies the run (the supervisor's seed/time)
    std::int64_t epoch_ns = 0;   ///< wall-clock time (CLOCK_REALTIME, ns) of sim time 0
    double duration = 0.0;       ///< scenario duration [s]
    std::uint8_t state = 0;      ///< 0 = running, 1 = stop (agents exit cleanly)
    std::uint8_t time_mode = 0;  ///< 0 = realtime (epoch clock), 1 = lockstep (ClockGrant)
};

/// Topic "swarm_clock" (RELIABLE). Lockstep time grant: the members may compute every step up
/// to `step` (each once they hold every member's state of it); the latest grant names them.
struct ClockGrant {
    std::uint64_t step = 0;              ///< horizon: the last step the members may compute
    double t = 0.0;                      ///< simulation time every member has reached [s]
    std::uint64_t run_id = 0;            ///< RunControl::run_id of the run
    std::uint64_t command_seq = 0;       ///< FormationCommand seq to hold first (0: none)
    std::vector<std::uint32_t> members;  ///< agent ids whose states every step needs
};

/// Topic "swarm_link_stats" (RELIABLE). Per directed link counters, published by the receiver.
struct LinkStats {
    std::uint32_t receiver = 0;  ///< agent id of the receiver (key)
    std::uint32_t sender = 0;    ///< agent id of the sender
    double t = 0.0;              ///< simulation time of the report [s]
    std::uint64_t offered = 0;   ///< samples that arrived from the middleware
    std::uint64_t dropped = 0;   ///< dropped by the link model
    std::uint64_t delayed = 0;   ///< held back by the latency model at least one step
    std::uint64_t used = 0;      ///< entered the peer table
    std::uint64_t rejected = 0;  ///< rejected as malformed/hostile
};

}  // namespace swarm::msg
