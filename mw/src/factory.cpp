// The only place that knows which backends were compiled in (CMake options SWARM_WITH_FASTDDS /
// SWARM_WITH_CYCLONEDDS define SWARM_HAVE_* for this file alone).

#include <string>

#include "swarm/common/error.hpp"
#include "swarm/mw/participant.hpp"

#if SWARM_HAVE_FASTDDS
#include "../fastdds/backend.hpp"
#endif
#if SWARM_HAVE_CYCLONEDDS
#include "../cyclonedds/backend.hpp"
#endif

namespace swarm::mw {

std::unique_ptr<Participant> make_participant(const ParticipantConfig& config) {
    switch (config.vendor) {
        case Vendor::kFastDds:
#if SWARM_HAVE_FASTDDS
            return fastdds::make_participant(config);
#else
            break;
#endif
        case Vendor::kCycloneDds:
#if SWARM_HAVE_CYCLONEDDS
            return cyclonedds::make_participant(config);
#else
            break;
#endif
    }
    throw ConfigError("DDS vendor '" + std::string(vendor_name(config.vendor)) +
                      "' was not compiled in (CMake options SWARM_WITH_FASTDDS/CYCLONEDDS)");
}

}  // namespace swarm::mw
