// The time master's bookkeeping: which steps every member answered, who is removed.
#include <gtest/gtest.h>

#include "swarm/supervisor/time_master.hpp"

namespace swarm::supervisor {
namespace {

msg::AgentState x(std::uint32_t id, std::uint64_t step, double px = 0.0) {
    msg::AgentState s;
    s.id = id;
    s.step = step;
    s.seq = step + 1;
    s.position = {px, 0.0, 0.0};
    return s;
}

std::vector<std::uint32_t> ids(const std::vector<msg::AgentState>& v) {
    std::vector<std::uint32_t> out;
    for (const auto& s : v) out.push_back(s.id);
    return out;
}

TEST(Membership, ConfirmsAStepWhenEveryMemberAnsweredIt) {
    Membership m({4, 1, 2, 2});
    EXPECT_EQ(m.members(), (std::vector<std::uint32_t>{1, 2, 4}));
    EXPECT_EQ(m.done(), 0U);
    EXPECT_FALSE(m.arrive(x(1, 0)));  // x_0 is the announcement: already known
    EXPECT_FALSE(m.arrive(x(3, 1)));  // not a member
    EXPECT_TRUE(m.arrive(x(4, 1)));
    EXPECT_FALSE(m.arrive(x(4, 1, 9.0)));  // a second copy: the first one wins
    EXPECT_TRUE(m.arrive(x(1, 1)));
    EXPECT_FALSE(m.pop_complete());
    EXPECT_EQ(m.missing(), (std::vector<std::uint32_t>{2}));
    EXPECT_TRUE(m.any_answered());
    EXPECT_TRUE(m.arrive(x(2, 1)));
    const auto step1 = m.pop_complete();
    ASSERT_TRUE(step1);
    EXPECT_EQ(ids(*step1), (std::vector<std::uint32_t>{1, 2, 4}));  // ascending id
    EXPECT_EQ((*step1)[2].position[0], 0.0);                        // the first copy
    EXPECT_EQ(m.done(), 1U);
    EXPECT_FALSE(m.pop_complete());
    EXPECT_FALSE(m.any_answered());
}

TEST(Membership, HoldsStatesOfLaterStepsUntilTheirTurn) {
    Membership m({0, 1}, 4);
    EXPECT_TRUE(m.arrive(x(0, 1)));
    EXPECT_TRUE(m.arrive(x(0, 2)));
    EXPECT_TRUE(m.arrive(x(1, 2)));   // member 1 is ahead of its own step 1 in arrival order
    EXPECT_FALSE(m.arrive(x(1, 6)));  // beyond done + 1 + ahead: refused, bounded memory
    EXPECT_TRUE(m.any_beyond_next());
    EXPECT_FALSE(m.pop_complete());
    EXPECT_TRUE(m.arrive(x(1, 1)));
    EXPECT_TRUE(m.pop_complete());
    EXPECT_TRUE(m.pop_complete());  // step 2 was complete already
    EXPECT_EQ(m.done(), 2U);
    EXPECT_FALSE(m.arrive(x(1, 2)));  // confirmed steps are closed
    EXPECT_EQ(m.held(3).size(), 0U);
}

TEST(Membership, RemovesTheSilentMembersOnlyAndForgetsTheirStates) {
    Membership m({0, 1, 2, 3});
    m.arrive(x(0, 1));
    m.arrive(x(3, 1));
    m.arrive(x(2, 2));  // 2 is silent at step 1 but something of step 2 claims to be from it
    EXPECT_EQ(ids(m.held(1)), (std::vector<std::uint32_t>{0, 3}));
    EXPECT_EQ(m.remove_missing(), (std::vector<std::uint32_t>{1, 2}));
    EXPECT_EQ(m.members(), (std::vector<std::uint32_t>{0, 3}));
    EXPECT_FALSE(m.contains(1));
    EXPECT_TRUE(m.held(2).empty());
    ASSERT_TRUE(m.pop_complete());    // step 1 is complete with the remaining members
    EXPECT_FALSE(m.arrive(x(1, 2)));  // a removed member's late state is not taken
    m.arrive(x(0, 2));
    m.arrive(x(3, 2));
    EXPECT_TRUE(m.pop_complete());
    EXPECT_EQ(m.done(), 2U);
}

TEST(Announcements, CompleteOnlyWhenEveryAnnouncedAgentSeesEveryOther) {
    Announcements a(4);
    auto ann = [](std::uint32_t id, std::uint32_t seen) {
        msg::AgentState s = x(id, 0);
        s.neighbours = seen;
        return s;
    };
    a.add(ann(0, 2));
    a.add(ann(1, 2));
    EXPECT_FALSE(a.complete(3));  // two of three expected
    a.add(ann(2, 1));             // sees only one other
    a.add(x(3, 5));               // not an announcement (step 5): ignored
    a.add(ann(9, 3));             // unknown id: ignored
    EXPECT_EQ(a.states().size(), 3U);
    EXPECT_EQ(a.partial(), 1U);
    EXPECT_FALSE(a.complete(3));
    a.add(ann(2, 2));  // later announcement: now it sees both others
    EXPECT_EQ(a.partial(), 0U);
    EXPECT_TRUE(a.complete(3));
    a.add(ann(3, 3));  // a fourth agent: the others must now see it too
    EXPECT_FALSE(a.complete(3));
    EXPECT_EQ(a.partial(), 3U);
}

TEST(DefaultWindow, ShortensTheHorizonAsTheSwarmGrows) {
    EXPECT_EQ(default_window(1), 32);
    EXPECT_EQ(default_window(16), 32);
    EXPECT_EQ(default_window(17), 4);
    EXPECT_EQ(default_window(40), 4);
    EXPECT_EQ(default_window(41), 1);
    for (std::size_t n = 1; n <= 200; ++n) EXPECT_LE(default_window(n), kMaxWindow) << n;
}

}  // namespace
}  // namespace swarm::supervisor
