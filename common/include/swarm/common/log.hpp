#pragma once
// One named spdlog logger per component (STYLE.md), created on first use. Header-only: the
// component that includes it links spdlog itself.

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <memory>
#include <string>

namespace swarm {

/// The logger `name`, writing to stderr; the registered one if it exists already. Call it once
/// per component (e.g. in a function-local static): creating the same name from two threads at
/// once is not safe.
inline std::shared_ptr<spdlog::logger> named_logger(const std::string& name) {
    auto l = spdlog::get(name);
    if (!l) l = spdlog::stderr_color_mt(name);
    return l;
}

}  // namespace swarm
