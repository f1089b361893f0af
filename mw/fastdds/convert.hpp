#pragma once
// Domain messages <-> fastddsgen types (swarm.h generated from idl/swarm.idl at build time).

#include "swarm/mw/messages.hpp"
#include "swarm_idl_fastdds/swarm.h"

namespace swarm::mw::fastdds {

void to_wire(const msg::AgentState& in, ::swarm::State& out);
void from_wire(const ::swarm::State& in, msg::AgentState& out);
void to_wire(const msg::FormationCommand& in, ::swarm::FormationCommand& out);
void from_wire(const ::swarm::FormationCommand& in, msg::FormationCommand& out);
void to_wire(const msg::RunControl& in, ::swarm::RunControl& out);
void from_wire(const ::swarm::RunControl& in, msg::RunControl& out);
void to_wire(const msg::ClockGrant& in, ::swarm::ClockGrant& out);
void from_wire(const ::swarm::ClockGrant& in, msg::ClockGrant& out);
void to_wire(const msg::LinkStats& in, ::swarm::LinkStats& out);
void from_wire(const ::swarm::LinkStats& in, msg::LinkStats& out);

}  // namespace swarm::mw::fastdds
