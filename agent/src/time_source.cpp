#include "swarm/agent/time_source.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

namespace swarm::agent {

double RealtimeClock::to_sim(std::int64_t t_ns) const noexcept {
    return static_cast<double>(t_ns - epoch_ns_) * 1e-9;
}

double RealtimeClock::now() const noexcept { return to_sim(realtime_ns()); }

bool RealtimeClock::step_due(std::int64_t k) const noexcept {
    return now() >= static_cast<double>(k) * dt_ + offset_;
}

void RealtimeClock::wait_for(std::int64_t k, std::chrono::milliseconds max) noexcept {
    const double wait_s = static_cast<double>(k) * dt_ + offset_ - now();
    if (wait_s <= 0.0) return;
    const auto wait = std::chrono::nanoseconds(static_cast<std::int64_t>(std::ceil(wait_s * 1e9)));
    std::this_thread::sleep_for(std::min<std::chrono::nanoseconds>(wait, max));
}

double RealtimeClock::latency_base(double /*state_t*/, std::int64_t reception_ns) const noexcept {
    return reception_ns > 0 ? to_sim(reception_ns) : now();
}

double first_report_time(double interval, std::uint32_t id, int count) noexcept {
    const auto n = static_cast<std::uint32_t>(std::max(1, count));
    return interval * (1.0 + static_cast<double>(id % n) / static_cast<double>(n));
}

std::chrono::milliseconds announce_interval(std::chrono::milliseconds base, int count) noexcept {
    constexpr double kDeliveriesPerSecond = 5000.0;
    const double n = static_cast<double>(std::max(1, count));
    const auto budget = std::chrono::milliseconds(
        static_cast<std::int64_t>(std::ceil(1000.0 * n * (n - 1.0) / kDeliveriesPerSecond)));
    return std::clamp(budget, base, std::max(base, std::chrono::milliseconds(1000)));
}

}  // namespace swarm::agent
