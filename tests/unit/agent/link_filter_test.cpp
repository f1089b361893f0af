// The receive path: link model decisions, latency queue and counters, under random hostile input.
#include "swarm/agent/link_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace swarm::agent {
namespace {

PeerTableConfig table_config(std::uint32_t n = 6, std::uint32_t self = 0) {
    PeerTableConfig c;
    c.self_id = self;
    c.agent_count = n;
    c.stale_timeout = 0.5;
    return c;
}

PeerState sample(std::uint32_t id, std::uint64_t seq, double t) {
    PeerState s;
    s.id = id;
    s.seq = seq;
    s.t = t;
    s.position = Eigen::Vector3d(id, 0.0, 0.0);
    return s;
}

TEST(LinkFilter, IdealLinkUsesEverySample) {
    LinkFilter f(table_config(), guidance::LinkModel({}, 1));
    for (std::uint64_t k = 0; k < 50; ++k) {
        const double t = 0.02 * static_cast<double>(k);
        for (std::uint32_t id = 1; id < 6; ++id) {
            EXPECT_EQ(f.offer(sample(id, k, t), t, t, Eigen::Vector3d::Zero()),
                      LinkFilter::Outcome::kUsed);
        }
        f.advance(t);
        EXPECT_EQ(f.table().size(), 5u);
    }
    for (std::uint32_t id = 1; id < 6; ++id) {
        EXPECT_EQ(f.counters()[id].offered, 50u);
        EXPECT_EQ(f.counters()[id].used, 50u);
    }
}

TEST(LinkFilter, FullLossLeavesTheTableEmpty) {
    guidance::LinkConfig c;
    c.loss = 1.0;
    LinkFilter f(table_config(), guidance::LinkModel(c, 1));
    for (std::uint64_t k = 0; k < 100; ++k) {
        for (std::uint32_t id = 1; id < 6; ++id) {
            EXPECT_EQ(f.offer(sample(id, k, 0.0), 0.0, 0.0, Eigen::Vector3d::Zero()),
                      LinkFilter::Outcome::kDropped);
        }
        f.advance(0.0);
        EXPECT_EQ(f.table().size(), 0u);
    }
    EXPECT_EQ(f.counters()[3].dropped, 100u);
}

TEST(LinkFilter, LatencyHoldsASampleUntilItsUsableTime) {
    guidance::LinkConfig c;
    c.latency = 0.1;
    LinkFilter f(table_config(), guidance::LinkModel(c, 1));
    EXPECT_EQ(f.offer(sample(1, 1, 1.0), 1.0, 1.0, Eigen::Vector3d::Zero()),
              LinkFilter::Outcome::kQueued);
    f.advance(1.08);
    EXPECT_EQ(f.table().find(1), nullptr);
    f.advance(1.1);
    ASSERT_NE(f.table().find(1), nullptr);
    EXPECT_EQ(f.counters()[1].delayed, 1u);
    EXPECT_EQ(f.counters()[1].used, 1u);
    // A latency base in the past (lockstep: the state time) makes the sample usable at once.
    EXPECT_EQ(f.offer(sample(1, 2, 1.0), 1.0, 1.2, Eigen::Vector3d::Zero()),
              LinkFilter::Outcome::kUsed);
}

TEST(LinkFilter, JitterReordersAndTheOlderSampleIsRejected) {
    guidance::LinkConfig c;
    c.jitter = 0.2;  // uniform [0, 0.2] s: samples 20 ms apart overtake each other
    LinkFilter f(table_config(), guidance::LinkModel(c, 3));
    double t = 0.0;
    for (std::uint64_t k = 1; k <= 500; ++k, t += 0.02) {
        (void)f.offer(sample(1, k, t), t, t, Eigen::Vector3d::Zero());
        const std::uint64_t before = f.table().find(1) ? f.table().find(1)->state.seq : 0;
        f.advance(t);
        const std::uint64_t after = f.table().find(1) ? f.table().find(1)->state.seq : 0;
        EXPECT_GE(after, before);  // never goes backwards
    }
    const LinkCounters& lc = f.counters()[1];
    EXPECT_GT(lc.rejected_by[static_cast<int>(Reject::kOlder)], 0u);
    EXPECT_EQ(lc.offered, lc.rejected + lc.dropped + lc.used + f.queued());
}

TEST(LinkFilter, RandomHostileTrafficNeverEntersTheTableAndCountersBalance) {
    guidance::LinkConfig c;
    c.loss = 0.2;
    c.latency = 0.01;
    c.jitter = 0.03;
    c.jitter_distribution = guidance::LatencyDistribution::kExponential;
    LinkFilter f(table_config(8, 3), guidance::LinkModel(c, 11));
    std::mt19937_64 rng(5);
    std::uniform_int_distribution<int> kind(0, 9);
    std::uniform_int_distribution<std::uint32_t> id(0, 9);  // 8 and 9 are unknown
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::uint64_t hostile = 0;
    double t = 0.0;
    for (int i = 0; i < 20000; ++i, t += 0.001) {
        PeerState s = sample(id(rng), static_cast<std::uint64_t>(i), t);
        switch (kind(rng)) {
            case 0:
                s.position.z() = nan;
                ++hostile;
                break;
            case 1:
                s.velocity.x() = 1e9;
                ++hostile;
                break;
            case 2:
                s.seq = 0;
                s.t = 0.0;
                break;  // replay: rejected unless the entry expired
            default:
                break;
        }
        (void)f.offer(s, t, t, Eigen::Vector3d::Zero());
        f.advance(t);
        for (const auto* e : f.table().entries()) {
            ASSERT_TRUE(e->state.position.allFinite());
            ASSERT_LT(e->state.velocity.norm(), 1e3);
            ASSERT_NE(e->state.id, 3u);
            ASSERT_LT(e->state.id, 8u);
        }
    }
    f.advance(t + 10.0);  // drain the latency queue
    ASSERT_EQ(f.queued(), 0u);
    std::uint64_t malformed = 0;
    for (const auto& lc : f.counters()) {
        EXPECT_EQ(lc.offered, lc.rejected + lc.dropped + lc.used);
        malformed += lc.rejected_by[static_cast<int>(Reject::kNonFinite)] +
                     lc.rejected_by[static_cast<int>(Reject::kOutOfBounds)];
    }
    EXPECT_GT(f.unknown_sender(), 0u);
    // Hostile samples from unknown or own ids are counted there, not as malformed.
    EXPECT_LE(malformed, hostile);
    EXPECT_GT(malformed, hostile / 2);
}

}  // namespace
}  // namespace swarm::agent
