#pragma once
// Cyclone DDS 0.10 (C API) implementation of the middleware seam (internal to mw/).

#include <memory>

#include "swarm/mw/participant.hpp"

namespace swarm::mw::cyclonedds {

/// Throws swarm::RuntimeError / ConfigError with Cyclone's reason.
std::unique_ptr<Participant> make_participant(const ParticipantConfig& config);

}  // namespace swarm::mw::cyclonedds
