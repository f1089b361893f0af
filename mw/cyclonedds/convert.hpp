#pragma once
// Domain messages <-> idlc types (swarm.h generated from idl/swarm.idl at build time).
//
// to_wire() may point into `in` (the ClockGrant member sequence borrows the vector's buffer):
// `out` must not outlive `in` and must never be freed with dds_sample_free.

#include "swarm/mw/messages.hpp"
#include "swarm_idl_cyclone/swarm.h"

namespace swarm::mw::cyclonedds {

void to_wire(const msg::AgentState& in, swarm_State& out);
void from_wire(const swarm_State& in, msg::AgentState& out);
void to_wire(const msg::FormationCommand& in, swarm_FormationCommand& out);
void from_wire(const swarm_FormationCommand& in, msg::FormationCommand& out);
void to_wire(const msg::RunControl& in, swarm_RunControl& out);
void from_wire(const swarm_RunControl& in, msg::RunControl& out);
void to_wire(const msg::ClockGrant& in, swarm_ClockGrant& out);
void from_wire(const swarm_ClockGrant& in, msg::ClockGrant& out);
void to_wire(const msg::LinkStats& in, swarm_LinkStats& out);
void from_wire(const swarm_LinkStats& in, msg::LinkStats& out);

}  // namespace swarm::mw::cyclonedds
