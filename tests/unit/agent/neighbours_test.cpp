// Neighbour selection over the peer table equals a brute-force scan, in ascending id.
#include "swarm/agent/neighbours.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace swarm::agent {
namespace {

TEST(NeighbourSelector, EqualsBruteForceOverThePeerTable) {
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> coord(-20.0, 20.0);
    std::bernoulli_distribution present(0.7);
    for (int trial = 0; trial < 200; ++trial) {
        PeerTableConfig c;
        c.agent_count = 40;
        c.self_id = static_cast<std::uint32_t>(trial % 40);
        PeerTable table(c);
        for (std::uint32_t id = 0; id < c.agent_count; ++id) {
            if (id == c.self_id || !present(rng)) continue;
            PeerState s;
            s.id = id;
            s.seq = 1;
            s.position = Eigen::Vector3d(coord(rng), coord(rng), coord(rng));
            ASSERT_FALSE(table.update(s, 0.0));
        }
        const Eigen::Vector3d own(coord(rng), coord(rng), coord(rng));
        const double radius = trial % 10 == 0 ? HUGE_VAL : 2.0 + 0.1 * (trial % 150);
        NeighbourSelector sel;
        sel.select(table, own, radius);

        std::vector<std::uint32_t> expect;
        for (const auto* e : table.entries()) {
            if ((e->state.position - own).norm() <= radius) expect.push_back(e->state.id);
        }
        ASSERT_EQ(std::vector<std::uint32_t>(sel.ids().begin(), sel.ids().end()), expect)
            << "trial " << trial;
        for (std::size_t i = 0; i < expect.size(); ++i) {
            EXPECT_EQ(sel.positions()[i], table.find(expect[i])->state.position);
            EXPECT_LE((sel.positions()[i] - own).norm(), radius);
        }
    }
}

TEST(NeighbourSelector, EmptyTableAndZeroRadius) {
    PeerTableConfig c;
    c.agent_count = 3;
    PeerTable table(c);
    NeighbourSelector sel;
    sel.select(table, Eigen::Vector3d::Zero(), 10.0);
    EXPECT_TRUE(sel.ids().empty());
    PeerState s;
    s.id = 1;
    s.seq = 1;
    s.position = Eigen::Vector3d(1.0, 0.0, 0.0);
    ASSERT_FALSE(table.update(s, 0.0));
    sel.select(table, Eigen::Vector3d::Zero(), 0.5);
    EXPECT_TRUE(sel.ids().empty());
    sel.select(table, Eigen::Vector3d::Zero(), 1.0);  // closed ball
    EXPECT_EQ(sel.ids().size(), 1u);
}

}  // namespace
}  // namespace swarm::agent
