// Resampling recorded states onto a common grid: exact for lossless lockstep data, linear
// interpolation across lost samples, agents joining late bound the grid.
#include "swarm/recorder/resample.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "swarm/common/error.hpp"

namespace swarm::recorder {
namespace {

// A trajectory that is linear in t per agent, so linear interpolation must be exact, plus a
// curved one to bound the interpolation error.
Eigen::Vector3d line(std::uint32_t id, double t) {
    return {1.0 + id + 2.0 * t, -3.0 * id + 0.5 * t, 0.25 * t * id};
}
Eigen::Vector3d line_v(std::uint32_t id, double) { return {2.0, 0.5, 0.25 * id}; }

TEST(Resample, LosslessLockstepIsReproducedExactly) {
    std::vector<StateSample> v;
    for (std::uint32_t id = 0; id < 5; ++id) {
        for (int k = 0; k <= 200; ++k) {
            const double t = 0.02 * k;
            v.push_back({id, t, line(id, t), line_v(id, t)});
        }
    }
    std::shuffle(v.begin(), v.end(), std::mt19937(2));
    const auto r = resample(v);
    EXPECT_NEAR(r.dt, 0.02, 1e-12);
    EXPECT_EQ(r.agents, 5U);
    EXPECT_EQ(r.interpolated, 0U);
    ASSERT_EQ(r.frames.size(), 201U);
    for (const auto& f : r.frames) {
        ASSERT_EQ(f.ids.size(), 5U);
        for (std::size_t i = 0; i < 5; ++i) {
            EXPECT_EQ(f.ids[i], i);  // ascending id
            EXPECT_NEAR((f.position[i] - line(f.ids[i], f.t)).norm(), 0.0, 1e-12);
        }
    }
}

TEST(Resample, LostSamplesAreInterpolatedAndLateJoinersBoundTheGrid) {
    std::mt19937 rng(4);
    std::vector<StateSample> v;
    std::size_t dropped = 0;
    for (std::uint32_t id = 0; id < 4; ++id) {
        const int first = id == 3 ? 50 : 0;  // agent 3 starts at t = 1 s
        for (int k = first; k <= 300; ++k) {
            const double t = 0.02 * k;
            const bool keep = k == first || k == 300 || rng() % 5 != 0;
            if (!keep) {
                ++dropped;
                continue;
            }
            v.push_back({id, t, line(id, t), line_v(id, t)});
            // a duplicate of the same step must not disturb anything
            if (k % 37 == 0) v.push_back({id, t, line(id, t), line_v(id, t)});
        }
    }
    const auto r = resample(v);
    EXPECT_NEAR(r.dt, 0.02, 1e-12);
    ASSERT_FALSE(r.frames.empty());
    EXPECT_NEAR(r.frames.front().t, 1.0, 1e-9);
    EXPECT_NEAR(r.frames.back().t, 6.0, 1e-9);
    EXPECT_GT(r.interpolated, 0U);
    EXPECT_LE(r.interpolated, dropped);
    EXPECT_GE(r.max_gap_s, 0.04 - 1e-12);
    for (const auto& f : r.frames) {
        for (std::size_t i = 0; i < f.ids.size(); ++i) {
            // linear trajectories: interpolation is exact up to rounding
            EXPECT_NEAR((f.position[i] - line(f.ids[i], f.t)).norm(), 0.0, 1e-9);
            EXPECT_NEAR((f.velocity[i] - line_v(f.ids[i], f.t)).norm(), 0.0, 1e-12);
        }
    }
}

TEST(Resample, AlignedGridIsOnMultiplesOfDt) {
    std::vector<StateSample> v;
    for (std::uint32_t id = 0; id < 3; ++id) {
        for (int k = 3; k <= 97; ++k) {  // 50 Hz states from t = 0.06 s to 1.94 s
            const double t = 0.02 * k;
            v.push_back({id, t, line(id, t), line_v(id, t)});
        }
    }
    const auto r = resample(v, 0.1, true);
    ASSERT_EQ(r.frames.size(), 19U);  // t = 0.1 .. 1.9
    for (std::size_t i = 0; i < r.frames.size(); ++i) {
        EXPECT_NEAR(r.frames[i].t, 0.1 * static_cast<double>(i + 1), 1e-12);
        for (std::size_t a = 0; a < 3; ++a) {
            EXPECT_NEAR((r.frames[i].position[a] - line(r.frames[i].ids[a], r.frames[i].t)).norm(),
                        0.0, 1e-9);
        }
    }
    EXPECT_EQ(r.interpolated, 0U) << "grid points coincide with samples";
}

TEST(Resample, PartialFramesHoldTheAgentsPresentAroundEachTime) {
    // Agent 0 flies 0..4 s, agent 1 joins at 1 s, agent 2 is killed at 2 s and agent 0 has a
    // 0.6 s hole (2.5..3.1 s), longer than max_gap: a direct rule decides who is in each frame.
    std::vector<StateSample> v;
    const auto add = [&](std::uint32_t id, int k0, int k1) {
        for (int k = k0; k <= k1; ++k) {
            v.push_back({id, 0.02 * k, line(id, 0.02 * k), line_v(id, 0.0)});
        }
    };
    add(0, 0, 125);
    add(0, 155, 200);
    add(1, 50, 99);  // agent 1's sample at t = 2 s is lost: interpolated
    add(1, 101, 200);
    add(2, 0, 100);
    std::shuffle(v.begin(), v.end(), std::mt19937(3));
    ResampleOptions o;
    o.dt = 0.1;
    o.align = true;
    o.partial = true;
    o.max_gap_s = 0.5;
    const auto r = resample(v, o);
    ASSERT_EQ(r.frames.size(), 41U);  // 0 .. 4 s: some agent everywhere
    EXPECT_EQ(r.samples, v.size());
    const auto present = [](std::uint32_t id, double t) {
        const double k = t / 0.02;
        if (id == 0) return k <= 125 + 1e-6 || k >= 155 - 1e-6;
        if (id == 1) return k >= 50 - 1e-6;
        return k <= 100 + 1e-6;
    };
    for (const auto& f : r.frames) {
        std::vector<std::uint32_t> want;
        for (std::uint32_t id = 0; id < 3; ++id) {
            if (present(id, f.t)) want.push_back(id);
        }
        EXPECT_EQ(f.ids, want) << "t = " << f.t;
        for (std::size_t i = 0; i < f.ids.size(); ++i) {
            EXPECT_NEAR((f.position[i] - line(f.ids[i], f.t)).norm(), 0.0, 1e-9);
        }
    }
    EXPECT_EQ(r.interpolated, 1U) << "every other grid point coincides with a sample";
    // The same data without partial frames: only the common span 1..2 s.
    o.partial = false;
    const auto common = resample(v, o);
    ASSERT_EQ(common.frames.size(), 11U);
    for (const auto& f : common.frames) EXPECT_EQ(f.ids.size(), 3U);
}

TEST(Resample, RejectsEmptyAndDisjointInput) {
    EXPECT_THROW(resample({}), ConfigError);
    std::vector<StateSample> v{
        {0, 0.0, {}, {}}, {0, 1.0, {}, {}}, {1, 2.0, {}, {}}, {1, 3.0, {}, {}}};
    EXPECT_THROW(resample(v), ConfigError);
}

// Probe finding 1: one state at t = 1e7 (or a dt of 1e-6 s) made the grid span / dt frames long:
// std::bad_alloc, or a hang. The grid's size is bounded before anything is allocated.
TEST(Resample, AnAbsurdGridIsAnErrorNotAnAllocation) {
    std::vector<StateSample> v;
    for (int k = 0; k <= 10; ++k) {
        v.push_back({0, 0.1 * k, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
        v.push_back({1, 0.1 * k, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
    }
    v.push_back({1, 1e7, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
    ResampleOptions o;
    o.dt = 0.1;
    o.partial = true;  // the union of the spans: [0, 1e7]
    try {
        (void)resample(v, o);
        FAIL() << "a grid of 1e8 frames was built";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("agent-frames, more than the limit"),
                  std::string::npos)
            << e.what();
    }
    v.pop_back();
    o.dt = 1e-9;
    EXPECT_THROW((void)resample(v, o), ConfigError);
    v.push_back({0, -1e300, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
    o.dt = 0.1;
    o.align = true;
    EXPECT_THROW((void)resample(v, o), ConfigError);  // no integer overflow either
}

// Under real packet loss the recorder loses an agent's final states (issue 19): without a hold the
// full grid ends at that agent's last state; with it the grid reaches the run's end and the lost
// state is the last one advanced by its velocity (exact for these linear trajectories).
TEST(Resample, FullFramesHoldALostFinalStateUpToTheHold) {
    std::vector<StateSample> v;
    for (std::uint32_t id = 0; id < 3; ++id) {
        for (int k = 0; k <= (id == 1 ? 98 : 100); ++k) {
            v.push_back({id, 0.02 * k, line(id, 0.02 * k), line_v(id, 0.0)});
        }
    }
    ResampleOptions o;
    o.dt = 0.1;
    o.align = true;
    const auto before = resample(v, o);
    ASSERT_EQ(before.frames.size(), 20U);  // 0 .. 1.9 s: agent 1's last state is at 1.96 s
    EXPECT_EQ(before.held, 0U);
    o.hold_s = 0.5;
    const auto r = resample(v, o);
    ASSERT_EQ(r.frames.size(), 21U);  // 0 .. 2.0 s
    EXPECT_NEAR(r.frames.back().t, 2.0, 1e-12);
    EXPECT_EQ(r.held, 1U);
    for (const auto& f : r.frames) {
        ASSERT_EQ(f.ids.size(), 3U) << "t = " << f.t;
        for (std::size_t i = 0; i < 3; ++i) {
            EXPECT_NEAR((f.position[i] - line(f.ids[i], f.t)).norm(), 0.0, 1e-9) << f.t;
        }
    }
    // The hold ends the grid at the earliest last state + hold_s: 0.02 s of hold is too short.
    o.hold_s = 0.02;
    EXPECT_EQ(resample(v, o).frames.size(), 20U);
}

// Partial frames with a hold: an agent that flew to the end but lost its last states stays in the
// frames to the end; a killed one (end_at) is held up to its kill time and no further; a late
// joiner is in no frame before its first state.
TEST(Resample, PartialHoldEndsAtTheKillTimeAndNotBeforeAJoin) {
    std::vector<StateSample> v;
    const auto add = [&](std::uint32_t id, int k0, int k1) {
        for (int k = k0; k <= k1; ++k) {
            v.push_back({id, 0.02 * k, line(id, 0.02 * k), line_v(id, 0.0)});
        }
    };
    add(0, 0, 200);   // the whole run, 0 .. 4 s
    add(1, 0, 197);   // the whole run, states after 3.94 s lost
    add(2, 0, 97);    // killed at 2.0 s, states after 1.94 s lost
    add(3, 53, 200);  // joined at 1.0 s, first state recorded at 1.06 s
    ResampleOptions o;
    o.dt = 0.1;
    o.align = true;
    o.partial = true;
    o.hold_s = 0.5;
    const auto last_t = [&](const ResampleResult& r, std::uint32_t id) {
        double t = -1.0;
        for (const auto& f : r.frames) {
            for (std::size_t i = 0; i < f.ids.size(); ++i) {
                if (f.ids[i] != id) continue;
                t = f.t;
                EXPECT_NEAR((f.position[i] - line(id, f.t)).norm(), 0.0, 1e-9) << f.t;
            }
        }
        return t;
    };
    const auto first_t = [](const ResampleResult& r, std::uint32_t id) {
        for (const auto& f : r.frames) {
            if (std::find(f.ids.begin(), f.ids.end(), id) != f.ids.end()) return f.t;
        }
        return -1.0;
    };
    o.end_at = {{2, 2.0}};
    const auto r = resample(v, o);
    ASSERT_EQ(r.frames.size(), 41U);
    EXPECT_EQ(r.frames.back().ids, (std::vector<std::uint32_t>{0, 1, 3}));
    EXPECT_NEAR(last_t(r, 1), 4.0, 1e-9);
    EXPECT_NEAR(last_t(r, 2), 2.0, 1e-9);
    EXPECT_NEAR(first_t(r, 3), 1.1, 1e-9);
    EXPECT_EQ(r.held, 2U);  // agent 1 at 4.0 s, agent 2 at 2.0 s
    // Without its kill time the killed agent is held for the whole hold (to 1.94 + 0.5 s).
    o.end_at.clear();
    EXPECT_NEAR(last_t(resample(v, o), 2), 2.4, 1e-9);
    // Without a hold both lose their last frames (the launcher's partial frames before the fix).
    o.hold_s = 0.0;
    const auto bare = resample(v, o);
    EXPECT_NEAR(last_t(bare, 1), 3.9, 1e-9);
    EXPECT_NEAR(last_t(bare, 2), 1.9, 1e-9);
}

}  // namespace
}  // namespace swarm::recorder
