// The time master's stall policy: what it does about a step whose states have not all arrived.
#include <gtest/gtest.h>

#include "swarm/supervisor/time_master.hpp"

namespace swarm::supervisor {
namespace {

StallInput blocked(double since_done, double since_arrival, bool any_answered,
                   bool relayed = false) {
    StallInput in;
    in.blocked = true;
    in.since_done_s = since_done;
    in.since_arrival_s = since_arrival;
    in.any_answered = any_answered;
    in.relayed = relayed;
    return in;
}

TEST(StallPolicy, TimersFollowTheMemberTimeout) {
    const auto p10 = StallPolicy::for_member_timeout(10.0);
    EXPECT_DOUBLE_EQ(p10.relay_after_s, 2.5);
    EXPECT_DOUBLE_EQ(p10.member_timeout_s, 10.0);
    EXPECT_DOUBLE_EQ(p10.stall_limit_s, 100.0);
    const auto p2 = StallPolicy::for_member_timeout(2.0);
    EXPECT_DOUBLE_EQ(p2.relay_after_s, 0.5);
    EXPECT_DOUBLE_EQ(p2.stall_limit_s, 60.0);
}

TEST(StallPolicy, WaitsWhileTheMembersAreNotBlocked) {
    // done > horizon: the members wait for our grant (pacing), not for each other.
    StallInput in = blocked(1e6, 1e6, true);
    in.blocked = false;
    const auto d = decide_stall(StallPolicy::for_member_timeout(10.0), in);
    EXPECT_FALSE(d.relay);
    EXPECT_EQ(d.action, StallAction::kWait);
}

TEST(StallPolicy, WaitsBeforeTheRelayThreshold) {
    const auto p = StallPolicy::for_member_timeout(10.0);
    const auto d = decide_stall(p, blocked(2.5, 2.5, true));  // thresholds are strict
    EXPECT_FALSE(d.relay);
    EXPECT_EQ(d.action, StallAction::kWait);
}

TEST(StallPolicy, RelaysOncePerStall) {
    const auto p = StallPolicy::for_member_timeout(10.0);
    const auto first = decide_stall(p, blocked(2.6, 2.6, true));
    EXPECT_TRUE(first.relay);
    EXPECT_EQ(first.action, StallAction::kWait);
    const auto again = decide_stall(p, blocked(5.0, 5.0, true, /*relayed=*/true));
    EXPECT_FALSE(again.relay);
    EXPECT_EQ(again.action, StallAction::kWait);
}

TEST(StallPolicy, RemovesASilentMemberOnceOthersAnswered) {
    const auto p = StallPolicy::for_member_timeout(10.0);
    EXPECT_EQ(decide_stall(p, blocked(12.0, 10.0, true, true)).action, StallAction::kWait);
    const auto d = decide_stall(p, blocked(12.0, 10.1, true, true));
    EXPECT_EQ(d.action, StallAction::kRemoveAndRegrant);
    EXPECT_FALSE(d.relay);
}

TEST(StallPolicy, ARecentArrivalPostponesTheRemoval) {
    // Long since `done` advanced, but states keep coming: a slow machine, not a dead member.
    const auto p = StallPolicy::for_member_timeout(10.0);
    EXPECT_EQ(decide_stall(p, blocked(50.0, 1.0, true, true)).action, StallAction::kWait);
}

TEST(StallPolicy, NobodyAnsweringIsWaitedOutToTheStallLimitThenAborts) {
    const auto p = StallPolicy::for_member_timeout(10.0);
    // Silence from everyone is a slow machine until the stall limit ...
    EXPECT_EQ(decide_stall(p, blocked(99.0, 99.0, false, true)).action, StallAction::kWait);
    // ... then removing the silent ones would remove everyone.
    EXPECT_EQ(decide_stall(p, blocked(100.5, 100.5, false, true)).action, StallAction::kAbort);
}

TEST(StallPolicy, TheStallLimitRemovesEvenWithRecentArrivals) {
    const auto p = StallPolicy::for_member_timeout(10.0);
    EXPECT_EQ(decide_stall(p, blocked(100.5, 1.0, true, true)).action,
              StallAction::kRemoveAndRegrant);
}

TEST(StallPolicy, RelayAndRemovalCanFallDueTogether) {
    // A loop pass that comes late (a stalled machine) does both, relay first.
    const auto d = decide_stall(StallPolicy::for_member_timeout(10.0), blocked(20.0, 20.0, true));
    EXPECT_TRUE(d.relay);
    EXPECT_EQ(d.action, StallAction::kRemoveAndRegrant);
}

}  // namespace
}  // namespace swarm::supervisor
