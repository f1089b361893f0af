#include "swarm/agent/age_stats.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <ctime>

#include "swarm/common/error.hpp"

namespace swarm::agent {

namespace {

// Latency: 20 us bins up to 0.5 s; age: 100 us bins from -0.1 s (a peer one step ahead has age
// -dt) to 1 s (beyond the default stale timeout of 0.5 s, entries expire).
constexpr double kLatencyHi = 0.5;
constexpr std::size_t kLatencyBins = 25'000;
constexpr double kAgeLo = -0.1;
constexpr double kAgeHi = 1.0;
constexpr std::size_t kAgeBins = 11'000;

double seconds(const timeval& tv) noexcept {
    return static_cast<double>(tv.tv_sec) + 1e-6 * static_cast<double>(tv.tv_usec);
}

nlohmann::json usage_json(const ProcessUsage& now, const ProcessUsage& created,
                          const ProcessUsage* first_step) {
    nlohmann::json j = {{"cpu_s", now.cpu_s},
                        {"user_s", now.user_s},
                        {"system_s", now.system_s},
                        {"wall_s", now.wall_s - created.wall_s},
                        {"max_rss_kb", now.max_rss_kb},
                        {"voluntary_ctx_switches", now.vol_ctx},
                        {"involuntary_ctx_switches", now.invol_ctx}};
    if (first_step != nullptr) {
        j["cpu_run_s"] = now.cpu_s - first_step->cpu_s;
        j["wall_run_s"] = now.wall_s - first_step->wall_s;
    } else {
        j["cpu_run_s"] = 0.0;
        j["wall_run_s"] = 0.0;
    }
    return j;
}

}  // namespace

Histogram::Histogram(double lo, double hi, std::size_t bins)
    : lo_(lo), hi_(hi), width_(0.0), bins_() {
    if (!(std::isfinite(lo) && std::isfinite(hi) && lo < hi) || bins == 0) {
        throw ConfigError("Histogram: need finite lo < hi and bins >= 1");
    }
    width_ = (hi - lo) / static_cast<double>(bins);
    bins_.assign(bins, 0);
}

void Histogram::add(double x) noexcept {
    if (!std::isfinite(x)) {
        ++non_finite_;
        return;
    }
    if (count_ == 0) {
        min_ = max_ = x;
    } else {
        min_ = std::min(min_, x);
        max_ = std::max(max_, x);
    }
    ++count_;
    sum_ += x;
    if (x < lo_) {
        ++under_;
    } else if (x >= hi_) {
        ++over_;
    } else {
        const auto i = static_cast<std::size_t>((x - lo_) / width_);
        ++bins_[std::min(i, bins_.size() - 1)];
    }
}

double Histogram::mean() const noexcept {
    return count_ == 0 ? 0.0 : sum_ / static_cast<double>(count_);
}

double Histogram::quantile(double q) const noexcept {
    if (count_ == 0) return 0.0;
    q = std::clamp(q, 0.0, 1.0);
    // ceil(q n), without q n = 3.0000000000000004 becoming rank 4
    const auto rank = std::max<std::uint64_t>(
        1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_) - 1e-9)));
    std::uint64_t seen = under_;
    if (rank <= seen) return min_;
    for (std::size_t i = 0; i < bins_.size(); ++i) {
        seen += bins_[i];
        if (rank <= seen) {
            const double upper = lo_ + static_cast<double>(i + 1) * width_;
            return std::clamp(upper, min_, max_);
        }
    }
    return max_;
}

nlohmann::json Histogram::to_json() const {
    // The non-empty bins as [index, count] pairs, so that histograms of several agents can be
    // pooled exactly (bin i covers [lo + i width, lo + (i + 1) width)).
    nlohmann::json bins = nlohmann::json::array();
    for (std::size_t i = 0; i < bins_.size(); ++i) {
        if (bins_[i] != 0) bins.push_back({i, bins_[i]});
    }
    return {{"count", count_},
            {"mean", mean()},
            {"min", min_},
            {"p50", quantile(0.5)},
            {"p90", quantile(0.9)},
            {"p99", quantile(0.99)},
            {"max", max_},
            {"non_finite", non_finite_},
            {"lo", lo_},
            {"width", width_},
            {"under", under_},
            {"over", over_},
            {"bins", bins}};
}

ProcessUsage process_usage() noexcept {
    ProcessUsage u;
    rusage ru{};
    if (getrusage(RUSAGE_SELF, &ru) == 0) {
        u.user_s = seconds(ru.ru_utime);
        u.system_s = seconds(ru.ru_stime);
        u.cpu_s = u.user_s + u.system_s;
        u.max_rss_kb = ru.ru_maxrss;  // Linux: KiB
        u.vol_ctx = ru.ru_nvcsw;
        u.invol_ctx = ru.ru_nivcsw;
    }
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    u.wall_s = static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
    return u;
}

AgeStats::AgeStats()
    : latency_(0.0, kLatencyHi, kLatencyBins),
      age_(kAgeLo, kAgeHi, kAgeBins),
      age_wall_(kAgeLo, kAgeHi, kAgeBins),
      at_create_(process_usage()) {}

void AgeStats::on_sample(double state_t, std::int64_t source_ns,
                         std::int64_t reception_ns) noexcept {
    if (!(state_t > 0.0)) return;
    ++samples_;
    if (source_ns > 0 && reception_ns > 0) {
        latency_.add(static_cast<double>(reception_ns - source_ns) * 1e-9);
    }
}

void AgeStats::on_step(double t_k, double now, const PeerTable& table) noexcept {
    if (!stepped_) {
        stepped_ = true;
        at_first_step_ = process_usage();
    }
    ++steps_;
    for (std::uint32_t id = 0; id < table.config().agent_count; ++id) {
        const PeerTable::Entry* e = table.find(id);
        if (e == nullptr) continue;
        age_.add(t_k - e->state.t);
        age_wall_.add(now - e->state.t);
    }
}

nlohmann::json AgeStats::to_json() const {
    return {
        {"samples", samples_},
        {"steps", steps_},
        {"publish_to_take_s", latency_.to_json()},
        {"state_age_s", age_.to_json()},
        {"state_age_wall_s", age_wall_.to_json()},
        {"process", usage_json(process_usage(), at_create_, stepped_ ? &at_first_step_ : nullptr)}};
}

}  // namespace swarm::agent
