#pragma once
// Domain messages exchanged over the middleware: plain structs, no DDS types, each followed by
// its one description (describe.hpp: topic, type name, QoS profile, fields in wire order). The
// codec, the vendor conversions, CSV export and the recorder's dispatch are templates over these
// descriptions; idl/swarm.idl is the wire definition (same field order, units and frames).
// Adding a message or a field: docs/middleware.md, "Adding a message or a field".
//
// World frame everywhere: x forward along the formation's travel, y left, z up [m].

#include <array>
#include <cstdint>
#include <string>
#include <tuple>
#include <vector>

#include "swarm/mw/describe.hpp"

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

/// Topic "swarm_beacon" (RELIABLE, TRANSIENT_LOCAL), keyed by id: interest management (issue
/// 14). Each agent's position at every B-th step, to every agent (docs/middleware.md).
struct Beacon {
    std::uint32_t id = 0;    ///< agent id (key)
    std::uint64_t step = 0;  ///< simulation step index of the position
    double t = 0.0;          ///< simulation time of the position [s]
    Vec3 position{};         ///< world frame [m]
    Vec3 velocity{};         ///< world frame [m/s]
};

}  // namespace swarm::msg

namespace swarm::mw {

template <>
struct Description<msg::AgentState> {
    using M = msg::AgentState;
    static constexpr std::string_view kTopic = "swarm_state";
    static constexpr std::string_view kType = "swarm::State";
    static constexpr std::string_view kQos = "state";
    static constexpr std::string_view kRecordQos = "state_record";
    static constexpr auto kSequence = &M::seq;
    static constexpr std::tuple kFields{
        key_field("id", &M::id, "id"),
        field("seq", &M::seq, "seq"),
        field("step", &M::step, "step"),
        field("t", &M::t, "t_s"),
        field("position", &M::position, "x_m,y_m,z_m"),
        field("velocity", &M::velocity, "vx_mps,vy_mps,vz_mps"),
        field("euler", &M::euler, "roll_rad,pitch_rad,yaw_rad"),
        field("body_rates", &M::body_rates, "p_radps,q_radps,r_radps"),
        field("phase", &M::phase, "phase"),
        field("neighbours", &M::neighbours, "neighbours"),
    };
};

template <>
struct Description<msg::FormationCommand> {
    using M = msg::FormationCommand;
    static constexpr std::string_view kTopic = "swarm_command";
    static constexpr std::string_view kType = "swarm::FormationCommand";
    static constexpr std::string_view kQos = "command";
    static constexpr auto kSequence = &M::seq;
    static constexpr std::tuple kFields{
        field("seq", &M::seq, "seq"),
        field("phase", &M::phase, "phase"),
        field("t_effective", &M::t_effective, "t_effective_s"),
        field("mu", &M::mu, "mu"),
        field("r", &M::r, "r_m"),
        field("c_r", &M::c_r, "c_r_m2ps"),
        field("l_r", &M::l_r, "l_r_m"),
        field("c_h", &M::c_h, "c_h_mps"),
        field("c_e", &M::c_e, "c_e_m2ps"),
        field("l_e", &M::l_e, "l_e_m2"),
        field("k", &M::k, "k_a,k_b,k_c"),
        field("u_x", &M::u_x, "u_x_mps"),
    };
};

template <>
struct Description<msg::RunControl> {
    using M = msg::RunControl;
    static constexpr std::string_view kTopic = "swarm_run";
    static constexpr std::string_view kType = "swarm::RunControl";
    static constexpr std::string_view kQos = "run";
    // `state` is run_state in IDL (identifiers there are case-insensitive: it clashes with State).
    static constexpr std::tuple kFields{
        field("run_id", &M::run_id, "run_id"),          field("epoch_ns", &M::epoch_ns, "epoch_ns"),
        field("duration", &M::duration, "duration_s"),  field("run_state", &M::state, "state"),
        field("time_mode", &M::time_mode, "time_mode"),
    };
};

/// CSV: members are agent ids separated by spaces in one column.
template <>
struct Description<msg::ClockGrant> {
    using M = msg::ClockGrant;
    static constexpr std::string_view kTopic = "swarm_clock";
    static constexpr std::string_view kType = "swarm::ClockGrant";
    static constexpr std::string_view kQos = "clock";
    // Grants carry a horizon that advances by several steps (and repeats after a removal): no
    // per-sample sequence number; the recorder counts arrivals.
    static constexpr std::tuple kFields{
        field("step", &M::step, "step"),
        field("t", &M::t, "t_s"),
        field("run_id", &M::run_id, "run_id"),
        field("command_seq", &M::command_seq, "command_seq"),
        field("members", &M::members, "members"),
    };
};

template <>
struct Description<msg::LinkStats> {
    using M = msg::LinkStats;
    static constexpr std::string_view kTopic = "swarm_link_stats";
    static constexpr std::string_view kType = "swarm::LinkStats";
    static constexpr std::string_view kQos = "stats";
    static constexpr std::tuple kFields{
        key_field("receiver", &M::receiver, "receiver"),
        key_field("sender", &M::sender, "sender"),
        field("t", &M::t, "t_s"),
        field("offered", &M::offered, "offered"),
        field("dropped", &M::dropped, "dropped"),
        field("delayed", &M::delayed, "delayed"),
        field("used", &M::used, "used"),
        field("rejected", &M::rejected, "rejected"),
    };
};

template <>
struct Description<msg::Beacon> {
    using M = msg::Beacon;
    static constexpr std::string_view kTopic = "swarm_beacon";
    static constexpr std::string_view kType = "swarm::Beacon";
    static constexpr std::string_view kQos = "beacon";
    static constexpr std::tuple kFields{
        key_field("id", &M::id, "id"),
        field("step", &M::step, "step"),
        field("t", &M::t, "t_s"),
        field("position", &M::position, "x_m,y_m,z_m"),
        field("velocity", &M::velocity, "vx_mps,vy_mps,vz_mps"),
    };
};

/// Every message of the swarm, in the order the recorder lists them. A new message is added here
/// (and in the Cyclone backend's WireOf table; docs/middleware.md).
using Messages = TypeList<msg::AgentState, msg::FormationCommand, msg::RunControl, msg::ClockGrant,
                          msg::LinkStats, msg::Beacon>;

}  // namespace swarm::mw
