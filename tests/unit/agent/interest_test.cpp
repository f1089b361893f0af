// Interest management, the pure rule and the in-process engine (issue 14): the timing grid, the
// tracker's enter/leave/missing-beacon rules, and the engine's properties: a far agent is offered
// none of a peer's states, a sufficient margin changes nothing, too small a margin does.
#include "swarm/agent/interest.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "swarm/agent/network_engine.hpp"
#include "swarm/common/error.hpp"
#include "swarm/sim/engine.hpp"
#include "swarm/sim/scenario.hpp"
#include "table2_short.hpp"

namespace swarm::agent {
namespace {

// The network engine's scenario (table2_short.hpp) with R = 7 m and Table 2's speed bound.
sim::Scenario table2(std::vector<std::string> overrides = {}) {
    overrides.insert(overrides.begin(),
                     {"constraints.max_speed_dev=3.8", "network.sensing_radius=7"});
    return test::table2_short(overrides);
}

InterestRule rule(double enter, double leave, std::int64_t b, std::int64_t d) {
    InterestRule r;
    r.enter_radius = enter;
    r.leave_radius = leave;
    r.timing.beacon_period = b;
    r.timing.discovery_delay = d;
    return r;
}

TEST(InterestTiming, BeaconStepLagsByTheDelayOnTheBeaconGrid) {
    sim::InterestTiming t;
    t.beacon_period = 25;
    t.discovery_delay = 10;
    EXPECT_EQ(t.beacon_step_for(0), 0);
    EXPECT_EQ(t.beacon_step_for(34), 0);
    EXPECT_EQ(t.beacon_step_for(35), 25);
    EXPECT_EQ(t.beacon_step_for(59), 25);
    EXPECT_EQ(t.beacon_step_for(60), 50);
    EXPECT_DOUBLE_EQ(t.staleness(0.02), 0.7);
}

TEST(InterestTiming, ScenarioDefaultsAndAutoMargin) {
    const auto s = table2({"network.interest.enabled=true"});
    const auto t = sim::interest_timing(s);
    EXPECT_EQ(t.beacon_period, 25);    // 50 Hz / 2 Hz
    EXPECT_EQ(t.discovery_delay, 10);  // 0.2 s at 50 Hz
    EXPECT_NEAR(t.margin, 2 * 3.8 * 0.7, 1e-12);
    const auto lat = table2({"network.interest.enabled=true", "network.links.latency=0.1"});
    EXPECT_NEAR(sim::interest_timing(lat).margin, 2 * 3.8 * 0.8, 1e-12);
    const auto fixed = table2({"network.interest.enabled=true", "network.interest.margin=2"});
    EXPECT_DOUBLE_EQ(sim::interest_timing(fixed).margin, 2.0);
}

TEST(InterestTiming, BadSettingsNameTheField) {
    try {
        (void)table2({"network.interest.beacon_rate_hz=60"});
        FAIL() << "beacon rate above the state rate accepted";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("network.interest.beacon_rate_hz"), std::string::npos)
            << e.what();
    }
    try {
        (void)table2({"network.interest.enabled=true", "constraints.max_speed_dev=inf"});
        FAIL() << "auto margin without a speed bound accepted";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("max_speed_dev"), std::string::npos) << e.what();
    }
}

TEST(InterestTracker, EntersWithinRadiusLeavesBeyondHysteresis) {
    InterestTracker t(0, 3, rule(10, 12, 1, 0));
    EXPECT_FALSE(t.update(0));  // no own beacon yet: unchanged
    t.initial({{0, 0, 0}, {9, 0, 0}, {11, 0, 0}});
    EXPECT_TRUE(t.update(0));
    EXPECT_EQ(t.ids(), (std::vector<std::uint32_t>{1}));
    // Agent 1 moves to 11.5: inside the hysteresis band, stays; agent 2 to 10: enters.
    t.beacon(0, 1, {0, 0, 0});
    t.beacon(1, 1, {11.5, 0, 0});
    t.beacon(2, 1, {10, 0, 0});
    EXPECT_TRUE(t.update(1));
    EXPECT_EQ(t.ids(), (std::vector<std::uint32_t>{1, 2}));
    // Agent 1 beyond 12: leaves. Agent 2's beacon of step 2 is lost: its step-1 beacon judges it.
    t.beacon(0, 2, {0, 0, 0});
    t.beacon(1, 2, {12.5, 0, 0});
    EXPECT_TRUE(t.update(2));
    EXPECT_EQ(t.ids(), (std::vector<std::uint32_t>{2}));
    EXPECT_EQ(t.changes(), 3u);
    EXPECT_FALSE(t.complete(2));
    EXPECT_EQ(t.missing(2), (std::vector<std::uint32_t>{2}));
    EXPECT_FALSE(t.update(2));  // same beacon step: not re-evaluated
}

TEST(InterestTracker, RefusesHostileBeacons) {
    InterestTracker t(1, 2, rule(10, 10, 1, 0));
    EXPECT_FALSE(t.beacon(2, 0, {0, 0, 0}));   // unknown id
    EXPECT_FALSE(t.beacon(0, -1, {0, 0, 0}));  // negative step
    EXPECT_FALSE(t.beacon(0, 0, {std::nan(""), 0, 0}));
    EXPECT_TRUE(t.beacon(0, 0, {1, 0, 0}));
    EXPECT_THROW(InterestTracker(2, 2, rule(1, 1, 1, 0)), ConfigError);
}

// Two agents flying head-on, each at the scenario's bound v = max_speed_dev relative to the
// formation (closing at 2 v), beacons every B steps, used D steps late. Returns the distance at
// the first step where they are within R of each other but not in each other's set (0: never).
double head_on_miss(double margin, double hysteresis = 1.0) {
    const double R = 7.0, v = 3.8, dt = 0.02;
    InterestRule r;
    r.timing.beacon_period = 25;
    r.timing.discovery_delay = 10;
    r.enter_radius = R + margin;
    r.leave_radius = r.enter_radius + hysteresis;
    InterestTracker a(0, 2, r), b(1, 2, r);
    const auto x = [&](std::int64_t k, int who) {
        const double d0 = 60.0, s = v * static_cast<double>(k) * dt;
        return Eigen::Vector3d(who == 0 ? -d0 / 2 + s : d0 / 2 - s, 0, 0);
    };
    for (std::int64_t k = 0; k < 1000; ++k) {
        if (k % r.timing.beacon_period == 0) {
            for (auto* t : {&a, &b}) {
                t->beacon(0, k, x(k, 0));
                t->beacon(1, k, x(k, 1));
            }
        }
        a.update(k);
        b.update(k);
        const double d = (x(k, 0) - x(k, 1)).norm();
        if (d > 0.5 && d <= R && (!a.contains(1) || !b.contains(0))) return d;
        if (d <= 0.5) break;
    }
    return 0.0;
}

TEST(InterestTracker, HeadOnAtTheSpeedBoundIsKnownBeforeTheRadius) {
    // Auto margin: 2 v (B + D) dt = 2 * 3.8 * 0.7 = 5.32 m; never inside R unknown.
    EXPECT_EQ(head_on_miss(5.32), 0.0);
    // A margin of half that: the pair is inside R (by up to the missing 2.66 m) unknown.
    const double miss = head_on_miss(2.66);
    EXPECT_GT(miss, 0.0);
    EXPECT_GT(miss, 7.0 - 2.66 - 0.2);
}

TEST(InterestEngine, SufficientMarginChangesNothing) {
    const auto off = table2();
    const auto on = table2({"network.interest.enabled=true"});
    ASSERT_TRUE(NetworkEngine::required(on));
    NetworkEngine a(off), b(on);
    const auto ra = sim::run(a, off);
    const auto rb = sim::run(b, on);
    EXPECT_EQ(ra.state_hash, rb.state_hash);
    // ... with fewer states offered: the double ring's outer pairs are beyond R + margin.
    EXPECT_EQ(a.totals().offered, 9u * 8u * 400u);
    EXPECT_LT(b.totals().offered, a.totals().offered);
    EXPECT_GT(b.interest()[0].changes(), 0u);
}

TEST(InterestEngine, TooSmallAMarginChangesTheRun) {
    const auto off = table2();
    const auto on = table2({"network.interest.enabled=true", "network.interest.margin=0",
                            "network.interest.hysteresis=0", "network.interest.beacon_rate_hz=0.5",
                            "network.interest.discovery_delay=1"});
    NetworkEngine a(off), b(on);
    EXPECT_NE(sim::run(a, off).state_hash, sim::run(b, on).state_hash);
}

TEST(InterestEngine, FarAgentsAreOfferedNoneOfEachOthersStates) {
    // Spread out far beyond R + margin: pairs that never come near exchange no state at all.
    const auto s = table2({"network.interest.enabled=true", "agents.init.box_min=[-150,-150,-4]",
                           "agents.init.box_max=[150,150,4]", "time.duration=2"});
    NetworkEngine e(s);
    const std::size_t n = e.size();
    const double enter = e.interest()[0].rule().enter_radius;
    std::vector<double> closest(n * n, 1e300);
    while (!e.done()) {
        for (std::size_t i = 0; i < n; ++i) {
            for (std::size_t j = 0; j < n; ++j) {
                const double d =
                    (e.vehicle(i).state().position - e.vehicle(j).state().position).norm();
                closest[i * n + j] = std::min(closest[i * n + j], d);
            }
        }
        e.step();
    }
    EXPECT_EQ(e.step_index(), 100);  // 2 s at 50 Hz
    std::size_t far_pairs = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const auto& counters = e.core(i).links().counters();
        for (std::size_t j = 0; j < n; ++j) {
            if (i == j || closest[i * n + j] <= enter) continue;
            ++far_pairs;
            EXPECT_EQ(counters[j].offered, 0u) << j << " -> " << i;
        }
    }
    EXPECT_GT(far_pairs, n * (n - 1) / 2);  // most pairs are far: the test tests something
}

}  // namespace
}  // namespace swarm::agent
