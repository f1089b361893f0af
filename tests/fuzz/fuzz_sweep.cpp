// Fuzz target: the sweep loader (sweep::parse_sweep) and the base values it reads from a
// scenario (resolve_base_values; here the input is also the scenario text).
// Contract: loads or throws ConfigError.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>

#include "swarm/common/error.hpp"
#include "swarm/sweep/sweep.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        auto spec = swarm::sweep::parse_sweep(text, "fuzz.yaml", "/nonexistent-fuzz-dir");
        static const std::map<std::string, std::string> kDefaults{{"time.dt", "0.01"}};
        swarm::sweep::resolve_base_values(spec, text, kDefaults);
    } catch (const swarm::ConfigError&) {
    }
    return 0;
}
