#include "convert.hpp"

#include <algorithm>

namespace swarm::mw::cyclonedds {
namespace {

void put(const msg::Vec3& in, double (&out)[3]) { std::copy(in.begin(), in.end(), out); }
void get(const double (&in)[3], msg::Vec3& out) { std::copy(in, in + 3, out.begin()); }

}  // namespace

void to_wire(const msg::AgentState& in, swarm_State& out) {
    out.id = in.id;
    out.seq = in.seq;
    out.step = in.step;
    out.t = in.t;
    put(in.position, out.position);
    put(in.velocity, out.velocity);
    put(in.euler, out.euler);
    put(in.body_rates, out.body_rates);
    out.phase = in.phase;
    out.neighbours = in.neighbours;
}

void from_wire(const swarm_State& in, msg::AgentState& out) {
    out.id = in.id;
    out.seq = in.seq;
    out.step = in.step;
    out.t = in.t;
    get(in.position, out.position);
    get(in.velocity, out.velocity);
    get(in.euler, out.euler);
    get(in.body_rates, out.body_rates);
    out.phase = in.phase;
    out.neighbours = in.neighbours;
}

void to_wire(const msg::FormationCommand& in, swarm_FormationCommand& out) {
    out.seq = in.seq;
    out.phase = in.phase;
    out.t_effective = in.t_effective;
    out.mu = in.mu;
    out.r = in.r;
    out.c_r = in.c_r;
    out.l_r = in.l_r;
    out.c_h = in.c_h;
    out.c_e = in.c_e;
    out.l_e = in.l_e;
    put(in.k, out.k);
    out.u_x = in.u_x;
}

void from_wire(const swarm_FormationCommand& in, msg::FormationCommand& out) {
    out.seq = in.seq;
    out.phase = in.phase;
    out.t_effective = in.t_effective;
    out.mu = in.mu;
    out.r = in.r;
    out.c_r = in.c_r;
    out.l_r = in.l_r;
    out.c_h = in.c_h;
    out.c_e = in.c_e;
    out.l_e = in.l_e;
    get(in.k, out.k);
    out.u_x = in.u_x;
}

void to_wire(const msg::RunControl& in, swarm_RunControl& out) {
    out.run_id = in.run_id;
    out.epoch_ns = in.epoch_ns;
    out.duration = in.duration;
    out.run_state = in.state;
    out.time_mode = in.time_mode;
}

void from_wire(const swarm_RunControl& in, msg::RunControl& out) {
    out.run_id = in.run_id;
    out.epoch_ns = in.epoch_ns;
    out.duration = in.duration;
    out.state = in.run_state;
    out.time_mode = in.time_mode;
}

void to_wire(const msg::ClockGrant& in, swarm_ClockGrant& out) {
    out.step = in.step;
    out.t = in.t;
    out.run_id = in.run_id;
    out.command_seq = in.command_seq;
    const auto n = static_cast<std::uint32_t>(in.members.size());
    out.members._maximum = n;
    out.members._length = n;
    // dds_write only reads the sample, so borrowing the vector's storage is safe.
    out.members._buffer = const_cast<std::uint32_t*>(in.members.data());
    out.members._release = false;
}

void from_wire(const swarm_ClockGrant& in, msg::ClockGrant& out) {
    out.step = in.step;
    out.t = in.t;
    out.run_id = in.run_id;
    out.command_seq = in.command_seq;
    if (in.members._buffer == nullptr) {
        out.members.clear();
    } else {
        out.members.assign(in.members._buffer, in.members._buffer + in.members._length);
    }
}

void to_wire(const msg::LinkStats& in, swarm_LinkStats& out) {
    out.receiver = in.receiver;
    out.sender = in.sender;
    out.t = in.t;
    out.offered = in.offered;
    out.dropped = in.dropped;
    out.delayed = in.delayed;
    out.used = in.used;
    out.rejected = in.rejected;
}

void from_wire(const swarm_LinkStats& in, msg::LinkStats& out) {
    out.receiver = in.receiver;
    out.sender = in.sender;
    out.t = in.t;
    out.offered = in.offered;
    out.dropped = in.dropped;
    out.delayed = in.delayed;
    out.used = in.used;
    out.rejected = in.rejected;
}

}  // namespace swarm::mw::cyclonedds
