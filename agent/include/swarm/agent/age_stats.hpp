#pragma once
// Timing instrumentation of a distributed agent (pure: no DDS, no printing): how old the peer
// information is that the agent receives and uses, and what the process costs. Feeds the
// scaling benchmark (scripts/bench-dds.sh, docs/benchmarks.md "DDS scaling").
//
//  - publish-to-take latency of each taken peer sample: the reader's take time minus the
//    writer's DDS source timestamp (both CLOCK_REALTIME on one machine) [s]. The agent polls
//    its reader once per step, so this includes the wait in the reader cache (up to one dt).
//  - state age at use: at every step k, for every peer entry in the table, t_k - state.t
//    (simulation time; state times are on the peers' step grid, so a fresh sample of a peer that
//    stepped just before us has age -dt, one from the previous step age 0) [s]; and the same
//    against the wall clock at the step, now - state.t, which adds this agent's own lateness.
//  - the process's CPU time, peak RSS and wall time (getrusage), also counted from the first
//    step so that start-up and discovery can be told apart from the steady state.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "swarm/agent/peer_table.hpp"

namespace swarm::agent {

/// Fixed-bin histogram of values in [lo, hi) with an underflow and an overflow count; exact
/// count, min, max and mean. Percentiles are the upper edge of the bin holding the order
/// statistic (so at most one bin width above the exact value, never below it), clamped to the
/// exact [min, max]; values outside [lo, hi) fall back to min or max.
class Histogram {
  public:
    /// Throws ConfigError unless lo < hi (finite) and bins >= 1.
    Histogram(double lo, double hi, std::size_t bins);

    /// Adds one value; non-finite values are counted apart and otherwise ignored.
    void add(double x) noexcept;

    /// The q-quantile, q in [0, 1]: an estimate of the ceil(q n)-th smallest value (the
    /// smallest for q = 0). 0 if the histogram is empty.
    [[nodiscard]] double quantile(double q) const noexcept;

    [[nodiscard]] std::uint64_t count() const noexcept { return count_; }
    [[nodiscard]] std::uint64_t non_finite() const noexcept { return non_finite_; }
    [[nodiscard]] double min() const noexcept { return min_; }
    [[nodiscard]] double max() const noexcept { return max_; }
    [[nodiscard]] double mean() const noexcept;
    [[nodiscard]] double bin_width() const noexcept { return width_; }

    /// {count, mean, min, p50, p90, p99, max, non_finite, lo, width, under, over, bins} (values
    /// in the unit of the data; bins = the non-empty bins as [index, count]).
    [[nodiscard]] nlohmann::json to_json() const;

  private:
    double lo_, hi_, width_;
    std::vector<std::uint64_t> bins_;
    std::uint64_t under_ = 0, over_ = 0, count_ = 0, non_finite_ = 0;
    double min_ = 0.0, max_ = 0.0, sum_ = 0.0;
};

/// CPU time, peak RSS and wall time of this process (getrusage(RUSAGE_SELF), CLOCK_MONOTONIC).
struct ProcessUsage {
    double cpu_s = 0.0;           ///< user + system CPU time since the process started [s]
    double user_s = 0.0;          ///< user CPU time [s]
    double system_s = 0.0;        ///< system CPU time [s]
    double wall_s = 0.0;          ///< CLOCK_MONOTONIC now [s] (differences only)
    std::int64_t max_rss_kb = 0;  ///< peak resident set size [KiB]
    std::int64_t vol_ctx = 0;     ///< voluntary context switches [-]
    std::int64_t invol_ctx = 0;   ///< involuntary context switches (preemptions) [-]
};
[[nodiscard]] ProcessUsage process_usage() noexcept;

/// The agent's timing instrumentation (see the file comment).
class AgeStats {
  public:
    AgeStats();

    /// A peer sample taken from the reader: state time [s] and the writer's source timestamp
    /// and the take time (CLOCK_REALTIME, ns; 0 if unknown). Samples with state_t <= 0 (the
    /// announcements before the start) are not counted.
    void on_sample(double state_t, std::int64_t source_ns, std::int64_t reception_ns) noexcept;

    /// After the step at t_k [s] (simulation time) computed at wall time now [s] (simulation
    /// clock): the age of every entry in the table. The first call also marks the start of the
    /// steady state for the CPU figures.
    void on_step(double t_k, double now, const PeerTable& table) noexcept;

    [[nodiscard]] const Histogram& latency() const noexcept { return latency_; }
    [[nodiscard]] const Histogram& age() const noexcept { return age_; }
    [[nodiscard]] const Histogram& age_wall() const noexcept { return age_wall_; }
    [[nodiscard]] std::uint64_t samples() const noexcept { return samples_; }
    [[nodiscard]] std::uint64_t steps() const noexcept { return steps_; }

    /// {samples, steps, publish_to_take_s, state_age_s, state_age_wall_s, process}; process
    /// holds cpu_s, wall_s, max_rss_kb, ... since the process start and cpu_run_s, wall_run_s
    /// since the first step (read now).
    [[nodiscard]] nlohmann::json to_json() const;

  private:
    Histogram latency_;
    Histogram age_;
    Histogram age_wall_;
    std::uint64_t samples_ = 0;
    std::uint64_t steps_ = 0;
    ProcessUsage at_create_;
    ProcessUsage at_first_step_;
    bool stepped_ = false;
};

}  // namespace swarm::agent
