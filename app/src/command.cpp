#include "swarm/app/command.hpp"

#include <spdlog/spdlog.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "swarm/common/error.hpp"

namespace swarm::app {

namespace {
std::atomic<bool> g_stop{false};
}

std::vector<CommandSpec>& command_registry() {
    static std::vector<CommandSpec> registry;  // function-local: safe across static init order
    return registry;
}

CommandRegistrar::CommandRegistrar(std::string name, std::string description, SetupFn setup) {
    command_registry().push_back({std::move(name), std::move(description), std::move(setup)});
}

CLI::Validator finite_range(double lo, double hi, bool lo_open) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s%g, %g]", lo_open ? "(" : "[", lo, hi);
    const std::string desc = buf;
    return CLI::Validator(
        [lo, hi, lo_open, desc](std::string& text) -> std::string {
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            if (text.empty() || end == text.c_str() || *end != '\0' || !std::isfinite(v)) {
                return "value " + text + " is not a finite number";
            }
            if ((lo_open ? !(v > lo) : !(v >= lo)) || !(v <= hi)) {
                return "value " + text + " out of range " + desc;
            }
            return std::string();
        },
        "FINITE in " + desc);
}

void set_log_level(const std::string& level) {
    const auto l = spdlog::level::from_str(level);
    if (l == spdlog::level::off && level != "off") {
        throw ConfigError("--log-level " + level + ": unknown (trace|debug|info|warn|error|off)");
    }
    spdlog::set_level(l);
}

bool stop_requested() noexcept { return g_stop.load(std::memory_order_relaxed); }
void request_stop() noexcept { g_stop.store(true, std::memory_order_relaxed); }

std::string& mutable_command_line() {
    static std::string line;
    return line;
}
const std::string& command_line() { return mutable_command_line(); }

}  // namespace swarm::app
