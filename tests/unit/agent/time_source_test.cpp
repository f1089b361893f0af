// The realtime clock's step instants: on the epoch grid plus the agent's stagger offset.
#include "swarm/agent/time_source.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace swarm::agent {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

TEST(RealtimeClock, StepsAreDueOnTheGridShiftedByTheOffset) {
    const double dt = 0.02;
    // Epoch 10 s ago: step 500 (t = 10 s) is due without an offset, not with 15 ms of it.
    const std::int64_t epoch = realtime_ns() - 10 * kSecond;
    const RealtimeClock plain(epoch, dt);
    const RealtimeClock shifted(epoch, dt, 0.015);
    EXPECT_TRUE(plain.step_due(500));
    EXPECT_FALSE(plain.step_due(501));
    EXPECT_FALSE(shifted.step_due(500));
    EXPECT_TRUE(shifted.step_due(499));
    EXPECT_EQ(shifted.offset(), 0.015);
    // The simulation time itself is not shifted: both clocks read the same t.
    EXPECT_NEAR(plain.now(), shifted.now(), 1e-3);
    EXPECT_NEAR(plain.now(), 10.0, 0.5);
}

TEST(RealtimeClock, WaitsUntilTheShiftedInstantAtMost) {
    const double dt = 0.02;
    const std::int64_t epoch = realtime_ns();
    RealtimeClock shifted(epoch, dt, 0.01);
    shifted.wait_for(0, std::chrono::milliseconds(50));  // until t = 10 ms
    EXPECT_TRUE(shifted.step_due(0));
    EXPECT_GE(shifted.now(), 0.01);
    EXPECT_LT(shifted.now(), 0.045);  // generous: a shared machine may be slow to wake us
}

TEST(FirstReportTime, SpreadsTheSwarmsReportsOverOneInterval) {
    // 30 agents at 50 Hz, one report per second: every agent reports first within [1 s, 2 s)
    // and no two on the same step (the instants are interval / 30 = 33 ms apart, dt = 20 ms).
    const double dt = 0.02;
    const int n = 30;
    std::set<long> steps;
    for (std::uint32_t id = 0; id < static_cast<std::uint32_t>(n); ++id) {
        const double t = first_report_time(1.0, id, n);
        EXPECT_GE(t, 1.0) << "agent " << id;
        EXPECT_LT(t, 2.0) << "agent " << id;
        steps.insert(std::lround(std::ceil(t / dt - 1e-9)));
    }
    EXPECT_EQ(steps.size(), static_cast<std::size_t>(n));
    // Ids beyond the count wrap instead of leaving the interval; a count of 0 is one agent.
    EXPECT_DOUBLE_EQ(first_report_time(1.0, 31, n), first_report_time(1.0, 1, n));
    EXPECT_DOUBLE_EQ(first_report_time(2.0, 5, 0), 2.0);
}

TEST(AnnounceInterval, KeepsTheSwarmsAnnouncementsNearABudgetAndWithinBounds) {
    using std::chrono::milliseconds;
    // Small swarms announce at the base period (9 agents: 72 deliveries per round).
    EXPECT_EQ(announce_interval(milliseconds(50), 9), milliseconds(50));
    EXPECT_EQ(announce_interval(milliseconds(100), 1), milliseconds(100));
    EXPECT_EQ(announce_interval(milliseconds(100), 0), milliseconds(100));
    // Large ones stretch it: N (N - 1) deliveries per round / interval <= 5000 per second.
    for (int n : {30, 40, 60}) {
        const auto every = announce_interval(milliseconds(50), n);
        const double per_second = n * (n - 1) / (static_cast<double>(every.count()) * 1e-3);
        EXPECT_LE(per_second, 5000.0 + 1e-9) << n << " agents";
        EXPECT_GT(per_second, 4000.0) << n << " agents";  // not slower than needed
    }
    // Never more than a second, unless the base itself is longer.
    EXPECT_EQ(announce_interval(milliseconds(50), 500), milliseconds(1000));
    EXPECT_EQ(announce_interval(milliseconds(2000), 500), milliseconds(2000));
}

}  // namespace
}  // namespace swarm::agent
