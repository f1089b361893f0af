// Fuzz target: the airframe loader (plant::parse_airframe). Contract: loads or throws ConfigError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "swarm/common/error.hpp"
#include "swarm/plant/airframe.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        (void)swarm::plant::parse_airframe(text, "fuzz.yaml");
    } catch (const swarm::ConfigError&) {
    }
    return 0;
}
