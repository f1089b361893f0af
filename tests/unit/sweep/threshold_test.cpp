// The threshold search (issue 19) on synthetic outcomes with known flips.
#include "swarm/sweep/threshold.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>

#include "swarm/common/error.hpp"

namespace {

using swarm::sweep::find_thresholds;
using swarm::sweep::Flip;
using swarm::sweep::ThresholdGrid;

// Latency grid of the study: 0 .. 1 s in control periods of 0.02 s, coarse every 0.1 s.
ThresholdGrid latency_grid() { return {0.0, 0.02, 50, 5}; }

// An evaluator from a predicate on the parameter value, counting every evaluation.
struct Counted {
    std::function<bool(double)> ok;
    ThresholdGrid grid;
    std::multiset<std::size_t> asked;
    std::vector<bool> operator()(const std::vector<std::size_t>& idx) {
        std::vector<bool> out;
        for (const auto i : idx) {
            asked.insert(i);
            out.push_back(ok(grid.value(i)));
        }
        return out;
    }
};

TEST(Threshold, FindsAMonotoneThresholdToOneStep) {
    const auto g = latency_grid();
    // Success below 0.13 s: the last success is 0.12 s (index 6), the first failure 0.14 s.
    Counted c{[](double x) { return x < 0.13; }, g, {}};
    const auto r = find_thresholds(g, std::ref(c));
    ASSERT_EQ(r.flips.size(), 1u);
    EXPECT_EQ(r.flips[0].lo, 6u);
    EXPECT_EQ(r.flips[0].hi, 7u);
    EXPECT_TRUE(r.flips[0].outcome_lo);
    EXPECT_FALSE(r.flips[0].outcome_hi);
    EXPECT_EQ(r.first_failure, 7u);
    EXPECT_EQ(r.last_success_to_failure, 7u);
    EXPECT_NEAR(g.value(*r.first_failure), 0.14, 1e-12);
    // Nothing evaluated twice; the coarse scan (11 points) plus one fine window (0 .. 0.3 s).
    for (const auto i : c.asked) EXPECT_EQ(c.asked.count(i), 1u) << i;
    EXPECT_EQ(c.asked.size(), 11u + 16u - 4u);
}

TEST(Threshold, ReportsEveryFlipOfANonMonotoneWindow) {
    const auto g = latency_grid();
    // Fails at 0.16-0.18 s, converges again at 0.20-0.22 s, fails from 0.24 s on: a bisection
    // between 0 and 1 s would report one of these edges; the search reports all three.
    Counted c{[](double x) { return x < 0.15 || (x > 0.19 && x < 0.23); }, g, {}};
    const auto r = find_thresholds(g, std::ref(c));
    ASSERT_EQ(r.flips.size(), 3u);
    const std::vector<std::pair<std::size_t, bool>> want{{7, true}, {9, false}, {11, true}};
    for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_EQ(r.flips[k].lo, want[k].first) << k;
        EXPECT_EQ(r.flips[k].hi, want[k].first + 1) << k;
        EXPECT_EQ(r.flips[k].outcome_lo, want[k].second) << k;
        EXPECT_EQ(r.flips[k].outcome_hi, !want[k].second) << k;
    }
    EXPECT_EQ(r.first_failure, 8u);             // 0.16 s
    EXPECT_EQ(r.last_success_to_failure, 12u);  // 0.24 s
}

TEST(Threshold, AWindowBetweenAgreeingCoarsePointsNearAFlipIsFound) {
    const auto g = latency_grid();
    // Coarse points 0.4 and 0.5 both fail, 0.3 succeeds: the window of success at 0.44 s lies
    // one coarse interval above the flip and is scanned.
    Counted c{[](double x) { return x < 0.35 || std::abs(x - 0.44) < 1e-9; }, g, {}};
    const auto r = find_thresholds(g, std::ref(c));
    ASSERT_EQ(r.flips.size(), 3u);
    EXPECT_EQ(r.flips[0].lo, 17u);
    EXPECT_EQ(r.flips[1].lo, 21u);
    EXPECT_EQ(r.flips[2].lo, 22u);
}

TEST(Threshold, NoFlipWhenAllSucceedOrAllFail) {
    const auto g = latency_grid();
    Counted ok{[](double) { return true; }, g, {}};
    const auto r = find_thresholds(g, std::ref(ok));
    EXPECT_TRUE(r.flips.empty());
    EXPECT_FALSE(r.first_failure);
    EXPECT_FALSE(r.last_success_to_failure);
    EXPECT_EQ(ok.asked.size(), 11u);
    Counted bad{[](double) { return false; }, g, {}};
    const auto f = find_thresholds(g, std::ref(bad));
    EXPECT_TRUE(f.flips.empty());
    EXPECT_EQ(f.first_failure, 0u);
    EXPECT_EQ(f.last_success_to_failure, 0u);
}

TEST(Threshold, GridEndsThatAreNotCoarsePointsAreScanned) {
    // n = 23 with stride 5: coarse 0, 5, ..., 20 and 23; the flip lies between 21 and 22.
    const ThresholdGrid g{0.0, 1.0, 23, 5};
    Counted c{[](double x) { return x < 21.5; }, g, {}};
    const auto r = find_thresholds(g, std::ref(c));
    ASSERT_EQ(r.flips.size(), 1u);
    EXPECT_EQ(r.flips[0].lo, 21u);
    EXPECT_EQ(r.flips[0].hi, 22u);
}

TEST(Threshold, BadGridAndBadEvaluatorThrow) {
    auto any = [](const std::vector<std::size_t>& i) { return std::vector<bool>(i.size(), true); };
    EXPECT_THROW((void)find_thresholds({0.0, 0.0, 10, 5}, any), swarm::ConfigError);
    EXPECT_THROW((void)find_thresholds({0.0, 0.02, 10, 0}, any), swarm::ConfigError);
    auto short_answer = [](const std::vector<std::size_t>&) { return std::vector<bool>{true}; };
    EXPECT_THROW((void)find_thresholds({0.0, 0.02, 10, 5}, short_answer), swarm::ConfigError);
}

}  // namespace
