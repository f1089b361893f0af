// The lockstep inbox: states of a step collected in any arrival order, duplicates and hostile
// input bounded, handed out in ascending id.
#include "swarm/agent/lockstep.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace swarm::agent {
namespace {

PeerState state(std::uint32_t id, std::uint64_t step, double x = 0.0) {
    PeerState s;
    s.id = id;
    s.step = step;
    s.seq = step + 1;
    s.t = 0.02 * static_cast<double>(step);
    s.position.x() = x;
    return s;
}

TEST(LockstepInbox, CompletesInAnyArrivalOrderAndHandsOutAscendingIds) {
    std::mt19937 rng(4);
    const std::vector<std::uint32_t> members{0, 1, 2, 3, 4, 5};
    LockstepInbox box(2, 6);
    for (std::uint64_t k = 0; k < 20; ++k) {
        std::vector<PeerState> arriving;
        for (std::uint32_t id : members) {
            if (id != 2) arriving.push_back(state(id, k, static_cast<double>(id)));
            if (id != 2 && k + 1 < 20) arriving.push_back(state(id, k + 1));  // one step ahead
        }
        std::shuffle(arriving.begin(), arriving.end(), rng);
        for (const auto& s : arriving) (void)box.add(s);
        ASSERT_TRUE(box.complete(k, members)) << k;
        const auto got = box.take(k, members);
        ASSERT_EQ(got.size(), 5u);
        for (std::size_t i = 0; i + 1 < got.size(); ++i) EXPECT_LT(got[i].id, got[i + 1].id);
        for (const auto& s : got) EXPECT_EQ(s.step, k);
        EXPECT_EQ(box.floor(), k + 1);
    }
}

TEST(LockstepInbox, NamesTheMissingMembersAndKeepsTheFirstDuplicate) {
    LockstepInbox box(0, 4);
    const std::vector<std::uint32_t> members{0, 1, 2, 3};
    EXPECT_EQ(box.add(state(1, 0, 1.0)), LockstepInbox::Added::kStored);
    EXPECT_EQ(box.add(state(1, 0, 99.0)), LockstepInbox::Added::kDuplicate);
    EXPECT_FALSE(box.complete(0, members));
    EXPECT_EQ(box.missing(0, members), (std::vector<std::uint32_t>{2, 3}));
    (void)box.add(state(3, 0));
    (void)box.add(state(2, 0));
    ASSERT_TRUE(box.complete(0, members));
    const auto got = box.take(0, members);
    ASSERT_EQ(got.size(), 3u);
    EXPECT_EQ(got[0].position.x(), 1.0);
}

TEST(LockstepInbox, RefusesOldFarAheadForeignAndOwnStates) {
    LockstepInbox box(0, 4);
    (void)box.take(3, std::vector<std::uint32_t>{0, 1});  // now waiting for step 4
    EXPECT_EQ(box.add(state(1, 3)), LockstepInbox::Added::kOld);
    EXPECT_EQ(box.add(state(1, 4 + LockstepInbox::kWindow + 1)), LockstepInbox::Added::kAhead);
    EXPECT_EQ(box.add(state(1, 4 + LockstepInbox::kWindow)), LockstepInbox::Added::kStored);
    EXPECT_EQ(box.add(state(7, 4)), LockstepInbox::Added::kUnknownId);
    EXPECT_EQ(box.add(state(0, 4)), LockstepInbox::Added::kOwnId);
    // Bounded: a flood of distinct hostile steps stores at most (window + 1) per id.
    for (std::uint64_t k = 0; k < 100000; ++k) (void)box.add(state(2, k));
    EXPECT_LE(box.size(), 2 * (LockstepInbox::kWindow + 1));
}

TEST(LockstepClock, LatencyCountsFromTheStateTime) {
    LockstepClock c(0.02);
    EXPECT_FALSE(c.step_due(0));
    c.grant(7);
    EXPECT_TRUE(c.step_due(7));
    EXPECT_FALSE(c.step_due(8));
    EXPECT_DOUBLE_EQ(c.now(), 0.14);
    EXPECT_EQ(c.latency_base(0.1, 123456789), 0.1);
}

}  // namespace
}  // namespace swarm::agent
