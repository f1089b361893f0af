#pragma once
// Experiment knobs read from the environment (comparison runs: docs/benchmarks.md). Not a
// configuration surface, but bad input all the same: a value that is not what the knob takes is
// a ConfigError naming the variable and the value (exit 2), never a silent 0 or "off".

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "swarm/common/error.hpp"

namespace swarm {

/// `value` of the environment variable `name` as a number in [lo, hi]; nullptr or "" is unset
/// (nullopt). Anything else (not a whole number text, NaN, inf, out of range) throws ConfigError.
[[nodiscard]] inline std::optional<double> parse_env_number(const char* name, const char* value,
                                                            double lo, double hi) {
    if (value == nullptr || *value == '\0') return std::nullopt;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(value, &end);
    char range[64];
    std::snprintf(range, sizeof range, "[%.12g, %.12g]", lo, hi);
    if (end == value || *end != '\0' || errno == ERANGE || !std::isfinite(v) || v < lo || v > hi) {
        throw ConfigError("environment variable " + std::string(name) + "='" + value +
                          "': not a number in " + range);
    }
    return v;
}

/// `value` of the environment variable `name` as an on/off switch: nullptr, "" or "0" is off,
/// "1" is on; anything else throws ConfigError.
[[nodiscard]] inline bool parse_env_flag(const char* name, const char* value) {
    if (value == nullptr || *value == '\0' || std::string(value) == "0") return false;
    if (std::string(value) == "1") return true;
    throw ConfigError("environment variable " + std::string(name) + "='" + value +
                      "': want 1 (on) or 0 (off)");
}

/// parse_env_number of the variable's present value.
[[nodiscard]] inline std::optional<double> env_number(const char* name, double lo, double hi) {
    return parse_env_number(name, std::getenv(name), lo, hi);
}

/// parse_env_flag of the variable's present value.
[[nodiscard]] inline bool env_flag(const char* name) {
    return parse_env_flag(name, std::getenv(name));
}

}  // namespace swarm
