#pragma once
// Replay logic: streams a recording and hands each message to a publish function at its original
// reception time offset scaled by the rate. The clock is injected so timing is testable without
// sleeping (ManualClock). Pure: the DDS side lives in the publish function.

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "swarm/recorder/storage.hpp"

namespace swarm::recorder {

/// Time source of the player.
class Clock {
  public:
    virtual ~Clock() = default;
    /// Monotonic time [ns].
    virtual std::int64_t now_ns() = 0;
    /// Sleep until now_ns() >= t_ns or at most max_ns [ns], whichever comes first.
    virtual void sleep_until_ns(std::int64_t t_ns, std::int64_t max_ns) = 0;
};

/// CLOCK_MONOTONIC (std::chrono::steady_clock).
class SteadyClock final : public Clock {
  public:
    std::int64_t now_ns() override;
    void sleep_until_ns(std::int64_t t_ns, std::int64_t max_ns) override;
};

/// Test clock: time advances only by sleeping (instantly) or by advance().
class ManualClock final : public Clock {
  public:
    explicit ManualClock(std::int64_t start_ns = 0) : now_(start_ns) {}
    std::int64_t now_ns() override { return now_; }
    void sleep_until_ns(std::int64_t t_ns, std::int64_t max_ns) override;
    void advance(std::int64_t dt_ns) { now_ += dt_ns; }

  private:
    std::int64_t now_;
};

struct PlayOptions {
    double rate = 1.0;                ///< playback speed factor (> 0): 4 = four times faster
    std::optional<double> begin_s;    ///< start offset from the recording's first message [s]
    std::optional<double> end_s;      ///< end offset from the recording's first message [s]
    std::vector<std::string> topics;  ///< empty = all topics
    bool loop = false;                ///< start over at the end until stopped
    /// At most this many messages per second (0: no limit): a message is published no sooner
    /// than 1 / max_rate after the previous one, later ones keep their recorded times (the
    /// replay catches up after a burst).
    double max_rate = 0.0;
    /// Polled between messages and while waiting; true stops the playback.
    std::function<bool()> stop;
};

struct PlayStats {
    std::uint64_t published = 0;  ///< publish function returned true
    std::uint64_t failed = 0;     ///< publish function returned false
    std::uint64_t loops = 0;      ///< complete passes over the selection
    bool stopped = false;         ///< ended by the stop function
    std::uint64_t paced = 0;      ///< published later than recorded because of max_rate
};

/// Returns false if the message could not be published (counted, playback continues).
using PublishFn = std::function<bool(const SerializedMessage&)>;

inline constexpr double kMinRate = 1e-3;  ///< slowest playback (1000 x slower)
inline constexpr double kMaxRate = 1e6;   ///< fastest playback

/// Validate options (rate in [kMinRate, kMaxRate], begin <= end, begin/end >= 0, max_rate 0
/// or in [1, 1e9]); throws ConfigError.
void validate(const PlayOptions& options);

/// Play the recording. Message i is published at
///   wall(i) = wall_start + (reception(i) - reception(first selected)) / rate
/// where wall_start is the clock's time when the pass starts, or 1 / max_rate after the message
/// before it if that is later. Throws RecordingFormatError if the
/// file turns out corrupt during playback.
PlayStats play(const StorageReader& reader, const PlayOptions& options, Clock& clock,
               const PublishFn& publish);

}  // namespace swarm::recorder
