#include "convert.hpp"

namespace swarm::mw::fastdds {

void to_wire(const msg::AgentState& in, ::swarm::State& out) {
    out.id(in.id);
    out.seq(in.seq);
    out.step(in.step);
    out.t(in.t);
    out.position(in.position);
    out.velocity(in.velocity);
    out.euler(in.euler);
    out.body_rates(in.body_rates);
    out.phase(in.phase);
    out.neighbours(in.neighbours);
}

void from_wire(const ::swarm::State& in, msg::AgentState& out) {
    out.id = in.id();
    out.seq = in.seq();
    out.step = in.step();
    out.t = in.t();
    out.position = in.position();
    out.velocity = in.velocity();
    out.euler = in.euler();
    out.body_rates = in.body_rates();
    out.phase = in.phase();
    out.neighbours = in.neighbours();
}

void to_wire(const msg::FormationCommand& in, ::swarm::FormationCommand& out) {
    out.seq(in.seq);
    out.phase(in.phase);
    out.t_effective(in.t_effective);
    out.mu(in.mu);
    out.r(in.r);
    out.c_r(in.c_r);
    out.l_r(in.l_r);
    out.c_h(in.c_h);
    out.c_e(in.c_e);
    out.l_e(in.l_e);
    out.k(in.k);
    out.u_x(in.u_x);
}

void from_wire(const ::swarm::FormationCommand& in, msg::FormationCommand& out) {
    out.seq = in.seq();
    out.phase = in.phase();
    out.t_effective = in.t_effective();
    out.mu = in.mu();
    out.r = in.r();
    out.c_r = in.c_r();
    out.l_r = in.l_r();
    out.c_h = in.c_h();
    out.c_e = in.c_e();
    out.l_e = in.l_e();
    out.k = in.k();
    out.u_x = in.u_x();
}

void to_wire(const msg::RunControl& in, ::swarm::RunControl& out) {
    out.run_id(in.run_id);
    out.epoch_ns(in.epoch_ns);
    out.duration(in.duration);
    out.run_state(in.state);
    out.time_mode(in.time_mode);
}

void from_wire(const ::swarm::RunControl& in, msg::RunControl& out) {
    out.run_id = in.run_id();
    out.epoch_ns = in.epoch_ns();
    out.duration = in.duration();
    out.state = in.run_state();
    out.time_mode = in.time_mode();
}

void to_wire(const msg::ClockGrant& in, ::swarm::ClockGrant& out) {
    out.step(in.step);
    out.t(in.t);
    out.run_id(in.run_id);
    out.command_seq(in.command_seq);
    out.members(in.members);
}

void from_wire(const ::swarm::ClockGrant& in, msg::ClockGrant& out) {
    out.step = in.step();
    out.t = in.t();
    out.run_id = in.run_id();
    out.command_seq = in.command_seq();
    out.members = in.members();
}

void to_wire(const msg::LinkStats& in, ::swarm::LinkStats& out) {
    out.receiver(in.receiver);
    out.sender(in.sender);
    out.t(in.t);
    out.offered(in.offered);
    out.dropped(in.dropped);
    out.delayed(in.delayed);
    out.used(in.used);
    out.rejected(in.rejected);
}

void from_wire(const ::swarm::LinkStats& in, msg::LinkStats& out) {
    out.receiver = in.receiver();
    out.sender = in.sender();
    out.t = in.t();
    out.offered = in.offered();
    out.dropped = in.dropped();
    out.delayed = in.delayed();
    out.used = in.used();
    out.rejected = in.rejected();
}

}  // namespace swarm::mw::fastdds
