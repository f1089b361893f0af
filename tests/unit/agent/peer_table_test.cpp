// Peer table rules: newest sample wins, hostile samples are rejected by kind, stale entries expire.
#include "swarm/agent/peer_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "swarm/common/error.hpp"

namespace swarm::agent {
namespace {

PeerTableConfig config() {
    PeerTableConfig c;
    c.self_id = 2;
    c.agent_count = 5;
    c.stale_timeout = 0.5;
    return c;
}

PeerState sample(std::uint32_t id, std::uint64_t seq, double t) {
    PeerState s;
    s.id = id;
    s.seq = seq;
    s.step = seq;
    s.t = t;
    s.position = Eigen::Vector3d(1.0 * id, 2.0, 3.0);
    s.velocity = Eigen::Vector3d(0.5, 0.0, 0.0);
    return s;
}

TEST(PeerTable, KeepsTheNewestSampleAndRejectsOlderOrDuplicate) {
    PeerTable table(config());
    EXPECT_FALSE(table.update(sample(1, 10, 1.0), 1.0));
    PeerState newer = sample(1, 11, 1.02);
    newer.position.x() = 7.0;
    EXPECT_FALSE(table.update(newer, 1.02));
    EXPECT_EQ(table.find(1)->state.position.x(), 7.0);

    EXPECT_EQ(table.update(sample(1, 9, 0.98), 1.03), Reject::kOlder);   // seq backwards
    EXPECT_EQ(table.update(sample(1, 11, 1.02), 1.03), Reject::kOlder);  // duplicate
    EXPECT_EQ(table.update(sample(1, 12, 1.00), 1.03), Reject::kOlder);  // time backwards
    EXPECT_EQ(table.find(1)->state.seq, 11u);
    EXPECT_EQ(table.find(1)->state.position.x(), 7.0);
    EXPECT_EQ(table.size(), 1u);
}

TEST(PeerTable, RejectsHostileSamplesByKind) {
    PeerTable table(config());
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_EQ(table.update(sample(5, 1, 0.0), 0.0), Reject::kUnknownId);
    EXPECT_EQ(table.update(sample(0xFFFFFFFFu, 1, 0.0), 0.0), Reject::kUnknownId);
    EXPECT_EQ(table.update(sample(2, 1, 0.0), 0.0), Reject::kOwnId);
    for (int field = 0; field < 5; ++field) {
        for (double bad : {nan, inf, -inf}) {
            PeerState s = sample(1, 1, 0.0);
            switch (field) {
                case 0:
                    s.t = bad;
                    break;
                case 1:
                    s.position.y() = bad;
                    break;
                case 2:
                    s.velocity.z() = bad;
                    break;
                case 3:
                    s.euler.x() = bad;
                    break;
                case 4:
                    s.body_rates.y() = bad;
                    break;
            }
            EXPECT_EQ(table.update(s, 0.0), Reject::kNonFinite) << "field " << field;
        }
    }
    PeerState far = sample(1, 1, 0.0);
    far.position.x() = 2e6;
    EXPECT_EQ(table.update(far, 0.0), Reject::kOutOfBounds);
    PeerState fast = sample(1, 1, 0.0);
    fast.velocity.y() = -5e3;
    EXPECT_EQ(table.update(fast, 0.0), Reject::kOutOfBounds);
    EXPECT_EQ(table.update(sample(1, 1, -1.0), 0.0), Reject::kOutOfBounds);
    EXPECT_EQ(table.size(), 0u);
    // A hostile sample does not block the honest one that follows.
    EXPECT_FALSE(table.update(sample(1, 1, 0.0), 0.0));
}

TEST(PeerTable, StaleEntriesExpireAndTheRestartedPeerIsAcceptedAgain) {
    PeerTable table(config());
    ASSERT_FALSE(table.update(sample(0, 100, 1.0), 1.0));
    ASSERT_FALSE(table.update(sample(3, 100, 1.3), 1.3));
    EXPECT_TRUE(table.expire(1.5).empty());  // age 0.5 is not beyond the timeout
    const auto removed = table.expire(1.6);
    ASSERT_EQ(removed.size(), 1u);
    EXPECT_EQ(removed[0], 0u);
    EXPECT_EQ(table.find(0), nullptr);
    EXPECT_NE(table.find(3), nullptr);
    // Within the timeout a restart (seq 0) is "older"; after expiry it is accepted.
    EXPECT_EQ(table.update(sample(3, 0, 1.7), 1.7), Reject::kOlder);
    table.expire(1.9);
    EXPECT_FALSE(table.update(sample(3, 0, 1.9), 1.9));
}

// Probe finding 2: one sample at t = 1e7 held agent 3's slot for the rest of the run (every real
// sample was "older", and now - t > stale_timeout never held). A sample from the future is
// rejected, and the real samples keep coming in.
TEST(PeerTable, ASampleFromTheFutureDoesNotFreezeThePeer) {
    PeerTable table(config());
    ASSERT_FALSE(table.update(sample(3, 1, 1.00), 1.00));
    EXPECT_EQ(table.update(sample(3, 2, 1e7), 1.02), Reject::kFuture);
    for (std::uint64_t k = 3; k < 100; ++k) {
        const double t = 1.0 + 0.02 * static_cast<double>(k);
        EXPECT_FALSE(table.update(sample(3, k, t), t)) << "real sample " << k;
    }
    EXPECT_EQ(table.find(3)->state.seq, 99u);
    // Within max_future (a lockstep peer a window ahead) is accepted.
    const double lead = table.config().max_future;
    EXPECT_FALSE(table.update(sample(4, 1, 10.0 + 0.9 * lead), 10.0));
    EXPECT_EQ(table.update(sample(1, 1, 10.0 + 1.1 * lead), 10.0), Reject::kFuture);
    EXPECT_EQ(reject_name(Reject::kFuture), "future");
}

TEST(PeerTable, EntriesAreInAscendingId) {
    PeerTable table(config());
    for (std::uint32_t id : {4u, 0u, 3u, 1u}) ASSERT_FALSE(table.update(sample(id, 1, 0.0), 0.0));
    const auto e = table.entries();
    ASSERT_EQ(e.size(), 4u);
    for (std::size_t i = 1; i < e.size(); ++i) EXPECT_LT(e[i - 1]->state.id, e[i]->state.id);
}

TEST(PeerTable, RejectsBadConfiguration) {
    PeerTableConfig c = config();
    c.self_id = 5;
    EXPECT_THROW(PeerTable{c}, ConfigError);
    c = config();
    c.agent_count = 0;
    EXPECT_THROW(PeerTable{c}, ConfigError);
    c = config();
    c.stale_timeout = -0.1;
    EXPECT_THROW(PeerTable{c}, ConfigError);
}

}  // namespace
}  // namespace swarm::agent
