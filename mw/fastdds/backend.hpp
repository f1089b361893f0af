#pragma once
// Fast DDS 2.9 implementation of the middleware seam (internal to mw/).

#include <memory>

#include "swarm/mw/participant.hpp"

namespace swarm::mw::fastdds {

/// Throws swarm::RuntimeError / ConfigError with Fast DDS's reason.
std::unique_ptr<Participant> make_participant(const ParticipantConfig& config);

}  // namespace swarm::mw::fastdds
