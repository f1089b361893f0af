// The in-process network engine (the agents' receive path in memory, lockstep order): equal to
// the snapshot engine bit for bit for ideal links, deterministic in the seed with impaired
// links, and the link model's loss and latency show up where they should.
#include "swarm/agent/network_engine.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "swarm/sim/engine.hpp"
#include "swarm/sim/scenario.hpp"
#include "table2_short.hpp"

namespace swarm::agent {
namespace {

sim::Scenario table2(const std::vector<std::string>& overrides = {}) {
    return test::table2_short(overrides);
}

TEST(NetworkEngine, EqualsSnapshotEngineBitForBitWithIdealLinks) {
    for (const char* radius : {"inf", "7"}) {
        const auto s = table2({std::string("network.sensing_radius=") + radius});
        ASSERT_FALSE(NetworkEngine::required(s));
        sim::Engine snapshot(s);
        NetworkEngine network(s);
        const auto a = sim::run(snapshot, s);
        const auto b = sim::run(network, s);
        EXPECT_EQ(a.state_count, 9u * 401u) << radius;
        EXPECT_EQ(a.state_count, b.state_count) << radius;
        EXPECT_EQ(a.state_hash, b.state_hash) << "sensing radius " << radius;
        ASSERT_EQ(a.frames.size(), b.frames.size());
        for (std::size_t i = 0; i < 9; ++i) {
            EXPECT_EQ(a.frames.back().position[i], b.frames.back().position[i]) << i;
        }
    }
}

TEST(NetworkEngine, ImpairedRunIsAFunctionOfTheSeed) {
    const std::vector<std::string> impaired{"network.links.loss=0.3", "network.links.latency=0.2",
                                            "network.links.jitter=0.05"};
    auto with_seed = [&](int seed) {
        auto o = impaired;
        o.push_back("seed=" + std::to_string(seed));
        const auto s = table2(o);
        EXPECT_TRUE(NetworkEngine::required(s));
        NetworkEngine e(s);
        const auto out = sim::run(e, s);
        return std::pair(out.state_hash, e.totals().dropped);
    };
    const auto a = with_seed(5);
    const auto b = with_seed(5);
    const auto c = with_seed(6);
    EXPECT_EQ(a, b);
    EXPECT_NE(a.first, c.first);
    EXPECT_NE(a.second, c.second);
}

TEST(NetworkEngine, LossDropsItsShareOfTheOfferedSamples) {
    const auto s = table2({"network.links.loss=0.3"});
    NetworkEngine e(s);
    (void)sim::run(e, s);
    const LinkTotals t = e.totals();
    EXPECT_EQ(t.offered, 9u * 8u * 400u);  // every state of every step to every other agent
    EXPECT_EQ(t.offered, t.dropped + t.used + t.rejected);
    const double share = static_cast<double>(t.dropped) / static_cast<double>(t.offered);
    EXPECT_NEAR(share, 0.3, 0.02);  // 28800 Bernoulli draws: sigma 0.003
}

TEST(NetworkEngine, LatencyDelaysEverySampleByItsStepCount) {
    // 0.1 s latency = 5 control steps: the newest peer state an agent holds at step k is x_{k-5}.
    const auto s = table2({"network.links.latency=0.1", "network.stale_timeout=1"});
    NetworkEngine e(s);
    for (int k = 0; k < 50; ++k) e.step();
    const PeerTable& table = e.core(0).links().table();
    ASSERT_EQ(table.size(), 8u);
    for (const PeerTable::Entry* entry : table.entries()) {
        EXPECT_EQ(entry->state.step, 49u - 5u) << "peer " << entry->state.id;
    }
    EXPECT_GT(e.totals().delayed, 0u);
}

TEST(NetworkEngine, DeadReckoningChangesTheRunOnlyWhenStatesAreOld) {
    const auto fresh = table2({"network.dead_reckoning=true"});
    ASSERT_TRUE(NetworkEngine::required(fresh));
    NetworkEngine dr(fresh);
    sim::Engine snapshot(fresh);
    // Age 0 everywhere: extrapolating by v * 0 leaves every position as received.
    EXPECT_EQ(sim::run(dr, fresh).state_hash, sim::run(snapshot, fresh).state_hash);

    const auto late = table2({"network.links.latency=0.2", "network.stale_timeout=1"});
    auto late_dr_s = late;
    late_dr_s.network.dead_reckoning = true;
    NetworkEngine plain(late), reckoned(late_dr_s);
    EXPECT_NE(sim::run(plain, late).state_hash, sim::run(reckoned, late_dr_s).state_hash);
}

}  // namespace
}  // namespace swarm::agent
