#pragma once
// One named spdlog logger per component (STYLE.md), created on first use. Header-only: the
// component that includes it links spdlog itself.

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <memory>
#include <string>

namespace swarm {

/// The logger `name`, writing to stderr; the registered one if it exists already. A non-empty
/// `pattern` (spdlog syntax, e.g. "%n: %v" for a command's own one-line messages) is set when
/// the logger is created. Call it once per component (e.g. in a function-local static):
/// creating the same name from two threads at once is not safe.
inline std::shared_ptr<spdlog::logger> named_logger(const std::string& name,
                                                    const std::string& pattern = {}) {
    auto l = spdlog::get(name);
    if (!l) {
        l = spdlog::stderr_color_mt(name);
        if (!pattern.empty()) l->set_pattern(pattern);
    }
    return l;
}

}  // namespace swarm
