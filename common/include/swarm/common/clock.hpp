#pragma once
#include <chrono>
#include <cstdint>

namespace swarm {

/// CLOCK_REALTIME now [ns since the Unix epoch]: the clock of run epochs and DDS timestamps.
[[nodiscard]] inline std::int64_t realtime_ns() noexcept {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
}

}  // namespace swarm
