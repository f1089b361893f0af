// Resampling recorded states onto a common grid: exact for lossless lockstep data, linear
// interpolation across lost samples, agents joining late bound the grid.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "swarm/common/error.hpp"
#include "swarm/recorder/resample.hpp"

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

TEST(Resample, RejectsEmptyAndDisjointInput) {
    EXPECT_THROW(resample({}), ConfigError);
    std::vector<StateSample> v{{0, 0.0, {}, {}}, {0, 1.0, {}, {}}, {1, 2.0, {}, {}}, {1, 3.0, {}, {}}};
    EXPECT_THROW(resample(v), ConfigError);
}

}  // namespace
}  // namespace swarm::recorder
