#include <string>

#include "swarm/common/error.hpp"
#include "swarm/mw/participant.hpp"

namespace swarm::mw {

Vendor parse_vendor(std::string_view name) {
    if (name == "fastdds") return Vendor::kFastDds;
    if (name == "cyclonedds") return Vendor::kCycloneDds;
    throw ConfigError("unknown DDS vendor '" + std::string(name) +
                      "' (allowed: fastdds, cyclonedds)");
}

std::string_view vendor_name(Vendor v) noexcept {
    return v == Vendor::kFastDds ? "fastdds" : "cyclonedds";
}

}  // namespace swarm::mw
