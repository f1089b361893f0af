#pragma once
#include <string_view>

namespace swarm {
/// Project version, recorded with every result file.
inline constexpr std::string_view kVersion = "0.1.0";
}  // namespace swarm
