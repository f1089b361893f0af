// The time master's per-step bookkeeping: who answered, who is removed.
#include <gtest/gtest.h>

#include "swarm/supervisor/time_master.hpp"

namespace swarm::supervisor {
namespace {

TEST(Membership, CompletesWhenEveryMemberAnsweredTheExpectedStep) {
    Membership m({4, 1, 2, 2});
    EXPECT_EQ(m.members(), (std::vector<std::uint32_t>{1, 2, 4}));
    m.expect(5);
    EXPECT_FALSE(m.arrive(1, 4));  // old step
    EXPECT_FALSE(m.arrive(3, 5));  // not a member
    EXPECT_TRUE(m.arrive(1, 5));
    EXPECT_FALSE(m.arrive(1, 5));  // duplicate
    EXPECT_TRUE(m.arrive(4, 5));
    EXPECT_FALSE(m.complete());
    EXPECT_EQ(m.missing(), (std::vector<std::uint32_t>{2}));
    EXPECT_TRUE(m.arrive(2, 5));
    EXPECT_TRUE(m.complete());
    m.expect(6);
    EXPECT_FALSE(m.complete());
}

TEST(Membership, RemovesTheSilentMembersOnly) {
    Membership m({0, 1, 2, 3});
    m.expect(1);
    m.arrive(0, 1);
    m.arrive(3, 1);
    EXPECT_EQ(m.remove_missing(), (std::vector<std::uint32_t>{1, 2}));
    EXPECT_EQ(m.members(), (std::vector<std::uint32_t>{0, 3}));
    EXPECT_TRUE(m.complete());
    EXPECT_FALSE(m.contains(1));
    m.expect(2);
    m.arrive(0, 2);
    m.arrive(3, 2);
    EXPECT_TRUE(m.complete());
}

}  // namespace
}  // namespace swarm::supervisor
