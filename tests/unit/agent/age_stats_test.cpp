// The fixed-bin percentile estimator against a brute-force sort of random data, and the agent's
// age bookkeeping against ages computed by hand from a peer table.
#include "swarm/agent/age_stats.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "swarm/common/error.hpp"

namespace swarm::agent {
namespace {

/// The ceil(q n)-th smallest value (the smallest for q = 0): what Histogram::quantile estimates.
double exact_quantile(std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    const auto n = static_cast<double>(v.size());
    const auto rank = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(q * n - 1e-9)));
    return v[rank - 1];
}

TEST(Histogram, QuantilesWithinOneBinAboveTheSortedValue) {
    std::mt19937_64 rng(7);
    const double qs[] = {0.0, 0.01, 0.1, 0.5, 0.9, 0.99, 0.999, 1.0};
    for (int trial = 0; trial < 60; ++trial) {
        Histogram h(-0.05, 0.45, 1000 + 97 * trial);
        std::vector<double> v;
        const int n = 1 + static_cast<int>(rng() % 5000);
        // Mixtures of shapes the agent sees: a uniform wait, a heavy tail, values on a grid.
        std::uniform_real_distribution<double> uni(0.0, 0.02);
        std::exponential_distribution<double> tail(200.0);
        std::uniform_int_distribution<int> grid(-1, 5);
        for (int i = 0; i < n; ++i) {
            double x = 0.0;
            switch (trial % 3) {
                case 0:
                    x = uni(rng);
                    break;
                case 1:
                    x = uni(rng) + tail(rng);
                    break;
                default:
                    x = 0.02 * grid(rng);
                    break;
            }
            v.push_back(x);
            h.add(x);
        }
        ASSERT_EQ(h.count(), v.size());
        EXPECT_DOUBLE_EQ(h.min(), *std::min_element(v.begin(), v.end()));
        EXPECT_DOUBLE_EQ(h.max(), *std::max_element(v.begin(), v.end()));
        for (double q : qs) {
            const double exact = exact_quantile(v, q);
            const double est = h.quantile(q);
            EXPECT_GE(est, exact - 1e-12) << "trial " << trial << " q " << q;
            EXPECT_LE(est, exact + h.bin_width() + 1e-12) << "trial " << trial << " q " << q;
        }
    }
}

TEST(Histogram, ValuesOutsideTheRangeFallBackToTheExactExtremes) {
    Histogram h(0.0, 1.0, 10);
    std::vector<double> v = {-3.0, -2.0, 0.55, 7.0, 9.0};
    for (double x : v) h.add(x);
    h.add(std::nan(""));
    EXPECT_EQ(h.count(), 5u);
    EXPECT_EQ(h.non_finite(), 1u);
    EXPECT_DOUBLE_EQ(h.quantile(0.2), -3.0);   // rank 1, in the underflow: min
    EXPECT_DOUBLE_EQ(h.quantile(0.4), -3.0);   // rank 2, still underflow: min (<= exact -2)
    EXPECT_NEAR(h.quantile(0.6), 0.6, 1e-12);  // rank 3: bin [0.5, 0.6)
    EXPECT_DOUBLE_EQ(h.quantile(0.8), 9.0);    // overflow: max
    EXPECT_DOUBLE_EQ(h.quantile(1.0), 9.0);
    EXPECT_NEAR(h.mean(), (-3.0 - 2.0 + 0.55 + 7.0 + 9.0) / 5.0, 1e-12);
}

TEST(Histogram, EmptyAndInvalid) {
    Histogram h(0.0, 1.0, 4);
    EXPECT_EQ(h.quantile(0.5), 0.0);
    EXPECT_EQ(h.count(), 0u);
    EXPECT_THROW(Histogram(1.0, 1.0, 4), ConfigError);
    EXPECT_THROW(Histogram(0.0, 1.0, 0), ConfigError);
    EXPECT_THROW(Histogram(0.0, HUGE_VAL, 4), ConfigError);
}

TEST(AgeStats, AgesOfEveryTableEntryAtEveryStep) {
    PeerTableConfig c;
    c.self_id = 0;
    c.agent_count = 4;
    c.stale_timeout = 10.0;
    PeerTable table(c);
    const double dt = 0.02;
    AgeStats stats;
    std::vector<double> ages;
    std::vector<double> wall_ages;
    std::mt19937_64 rng(3);
    std::uniform_int_distribution<int> lag(-1, 3);
    std::uniform_real_distribution<double> late(0.0, 0.004);
    for (int k = 1; k <= 200; ++k) {
        for (std::uint32_t id = 1; id < c.agent_count; ++id) {
            if (id == 3 && k < 50) continue;  // agent 3 not known yet
            PeerState s;
            s.id = id;
            s.seq = static_cast<std::uint64_t>(k);
            s.t = std::max(0.0, (k - lag(rng)) * dt);
            (void)table.update(s, k * dt);  // older samples are rejected: the entry stays
        }
        const double now = k * dt + late(rng);
        stats.on_step(k * dt, now, table);
        for (const auto* e : table.entries()) {
            ages.push_back(k * dt - e->state.t);
            wall_ages.push_back(now - e->state.t);
        }
    }
    EXPECT_EQ(stats.steps(), 200u);
    ASSERT_EQ(stats.age().count(), ages.size());
    for (double q : {0.5, 0.9, 0.99}) {
        EXPECT_GE(stats.age().quantile(q), exact_quantile(ages, q) - 1e-12);
        EXPECT_LE(stats.age().quantile(q),
                  exact_quantile(ages, q) + stats.age().bin_width() + 1e-12);
        EXPECT_GE(stats.age_wall().quantile(q), exact_quantile(wall_ages, q) - 1e-12);
        EXPECT_LE(stats.age_wall().quantile(q),
                  exact_quantile(wall_ages, q) + stats.age_wall().bin_width() + 1e-12);
    }
    EXPECT_DOUBLE_EQ(stats.age().max(), *std::max_element(ages.begin(), ages.end()));
}

TEST(AgeStats, LatencyFromTimestampsSkipsAnnouncements) {
    AgeStats stats;
    stats.on_sample(0.0, 1'000'000, 2'000'000);           // announcement before the start (t = 0)
    stats.on_sample(0.02, 5'000'000'000, 5'001'500'000);  // 1.5 ms
    stats.on_sample(0.04, 5'020'000'000, 5'031'000'000);  // 11 ms
    stats.on_sample(0.06, 0, 5'050'000'000);  // no source timestamp: counted, no latency
    EXPECT_EQ(stats.samples(), 3u);
    ASSERT_EQ(stats.latency().count(), 2u);
    EXPECT_NEAR(stats.latency().min(), 0.0015, 1e-12);
    EXPECT_NEAR(stats.latency().max(), 0.011, 1e-12);
    const nlohmann::json j = stats.to_json();
    EXPECT_EQ(j["samples"].get<std::uint64_t>(), 3u);
    EXPECT_EQ(j["publish_to_take_s"]["count"].get<std::uint64_t>(), 2u);
    EXPECT_GT(j["process"]["max_rss_kb"].get<std::int64_t>(), 0);
    EXPECT_GE(j["process"]["cpu_s"].get<double>(), 0.0);
}

TEST(ProcessUsage, CpuTimeGrowsWithWork) {
    const ProcessUsage a = process_usage();
    volatile double x = 0.0;
    for (int i = 0; i < 20'000'000; ++i) x = x + std::sqrt(static_cast<double>(i));
    const ProcessUsage b = process_usage();
    EXPECT_GT(b.cpu_s, a.cpu_s);
    EXPECT_GT(b.wall_s, a.wall_s);
    EXPECT_GE(b.max_rss_kb, a.max_rss_kb);
}

}  // namespace
}  // namespace swarm::agent
