// Fuzz target: the scenario loader (sim::parse_scenario), as `swarm sim/check/launch` and the
// analysis of a recording (its stored scenario text) run it. Lines "#set FIELD=VALUE" of the
// input (YAML comments) become --set overrides, so the override path is fuzzed too.
// Contract: any input either loads or throws ConfigError (exit 2); anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "swarm/common/error.hpp"
#include "swarm/sim/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    std::vector<std::string> overrides;
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line) && overrides.size() < 8;) {
        if (line.rfind("#set ", 0) == 0) overrides.push_back(line.substr(5));
    }
    try {
        (void)swarm::sim::parse_scenario(text, "fuzz.yaml", overrides, "/nonexistent-fuzz-dir");
    } catch (const swarm::ConfigError&) {
    }
    return 0;
}
