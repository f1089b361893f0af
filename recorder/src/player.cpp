#include "swarm/recorder/player.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <thread>

namespace swarm::recorder {

std::int64_t SteadyClock::now_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

void SteadyClock::sleep_until_ns(std::int64_t t_ns, std::int64_t max_ns) {
    const std::int64_t now = now_ns();
    const std::int64_t wait = std::min(t_ns - now, max_ns);
    if (wait > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(wait));
}

void ManualClock::sleep_until_ns(std::int64_t t_ns, std::int64_t max_ns) {
    now_ = std::max(now_, std::min(t_ns, now_ + max_ns));
}

void validate(const PlayOptions& o) {
    // Bounded both ways: at 1e-300 every delay (offset / rate) overflows the clock and all
    // messages go out at once.
    if (!(o.rate >= kMinRate && o.rate <= kMaxRate)) {
        throw ConfigError("--rate " + std::to_string(o.rate) + ": must be in [" +
                          std::to_string(kMinRate) + ", " + std::to_string(kMaxRate) + "]");
    }
    if (o.begin_s && (*o.begin_s < 0.0 || !std::isfinite(*o.begin_s))) {
        throw ConfigError("--begin must be >= 0 s (got " + std::to_string(*o.begin_s) + ")");
    }
    if (o.end_s && (*o.end_s < 0.0 || !std::isfinite(*o.end_s))) {
        throw ConfigError("--end must be >= 0 s (got " + std::to_string(*o.end_s) + ")");
    }
    if (!(o.max_rate == 0.0 || (o.max_rate >= 1.0 && o.max_rate <= 1e9))) {
        throw ConfigError("--max-rate " + std::to_string(o.max_rate) +
                          ": must be 0 (no limit) or in [1, 1e9] messages/s");
    }
    if (o.begin_s && o.end_s && *o.end_s < *o.begin_s) {
        throw ConfigError("--end (" + std::to_string(*o.end_s) + " s) is before --begin (" +
                          std::to_string(*o.begin_s) + " s)");
    }
}

PlayStats play(const StorageReader& reader, const PlayOptions& options, Clock& clock,
               const PublishFn& publish) {
    validate(options);
    constexpr std::int64_t kPollNs = 50'000'000;  // check the stop function at least every 50 ms
    PlayStats stats;
    auto stop = [&options] { return options.stop && options.stop(); };

    // Offsets are relative to the first message of the whole recording.
    std::int64_t start = std::numeric_limits<std::int64_t>::max();
    for (const auto& t : reader.topics()) {
        if (t.message_count > 0) start = std::min(start, t.first_reception_ns);
    }
    if (start == std::numeric_limits<std::int64_t>::max()) return stats;  // empty recording

    MessageFilter filter;
    filter.topics = options.topics;
    if (options.begin_s) filter.begin_ns = start + std::llround(*options.begin_s * 1e9);
    if (options.end_s) filter.end_ns = start + std::llround(*options.end_s * 1e9);

    const std::int64_t min_gap_ns =
        options.max_rate > 0.0 ? std::llround(1e9 / options.max_rate) : 0;
    std::optional<std::int64_t> last_publish;  // clock time of the previous publication

    SerializedMessage m;
    for (;;) {
        auto cursor = reader.read(filter);
        std::int64_t first = 0;
        std::int64_t wall_start = 0;
        bool any = false;
        while (cursor->next(m)) {
            if (!any) {
                first = m.reception_timestamp_ns;
                wall_start = clock.now_ns();
                any = true;
            }
            const double offset =
                static_cast<double>(m.reception_timestamp_ns - first) / options.rate;
            std::int64_t due = wall_start + std::llround(offset);
            if (min_gap_ns > 0 && last_publish && *last_publish + min_gap_ns > due) {
                due = *last_publish + min_gap_ns;
                ++stats.paced;
            }
            while (clock.now_ns() < due) {
                if (stop()) {
                    stats.stopped = true;
                    return stats;
                }
                clock.sleep_until_ns(due, kPollNs);
            }
            if (stop()) {
                stats.stopped = true;
                return stats;
            }
            last_publish = clock.now_ns();
            if (publish(m)) {
                ++stats.published;
            } else {
                ++stats.failed;
            }
        }
        ++stats.loops;
        if (!options.loop || !any || stop()) {
            stats.stopped = stop();
            return stats;
        }
    }
}

}  // namespace swarm::recorder
