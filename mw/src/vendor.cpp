#include <string>

#include "swarm/common/error.hpp"
#include "swarm/mw/participant.hpp"
#include "swarm/qos/profiles.hpp"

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

std::string network_config_path(std::string_view network, Vendor vendor) {
    if (network == "loopback") return {};
    if (network == "fastdds-shm-only") {
        if (vendor != Vendor::kFastDds) {
            throw ConfigError("network 'fastdds-shm-only' carries Fast DDS processes only, not " +
                              std::string(vendor_name(vendor)) + " (use --dds fastdds)");
        }
        return qos::config_file("fastdds_shm_only.xml");
    }
    throw ConfigError("unknown network '" + std::string(network) +
                      "' (allowed: loopback, fastdds-shm-only)");
}

}  // namespace swarm::mw
