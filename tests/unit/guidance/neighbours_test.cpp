#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "swarm/guidance/neighbours.hpp"

namespace {

using Eigen::Vector3d;
using swarm::guidance::brute_force_radius;
using swarm::guidance::NeighbourIndex;

std::vector<Vector3d> random_cloud(std::mt19937_64& rng, std::size_t n, double half_width) {
    std::uniform_real_distribution<double> u(-half_width, half_width);
    std::vector<Vector3d> pts(n);
    for (auto& p : pts) p = Vector3d(u(rng), u(rng), u(rng));
    return pts;
}

TEST(NeighbourIndex, EqualsBruteForceOnRandomClouds) {
    std::mt19937_64 rng(20261214);
    std::uniform_real_distribution<double> radius(0.0, 8.0);
    NeighbourIndex index;
    std::vector<std::size_t> got, want;
    for (std::size_t n : {1u, 2u, 7u, 50u, 400u, 2000u}) {
        const auto pts = random_cloud(rng, n, 10.0);
        index.rebuild(pts);
        ASSERT_EQ(index.size(), n);
        const auto queries = random_cloud(rng, 40, 12.0);
        for (const auto& q : queries) {
            const double r = radius(rng);
            index.radius_query(q, r, got);
            brute_force_radius(pts, q, r, want);
            EXPECT_EQ(got, want) << "n=" << n << " r=" << r;
        }
        // Queries at the indexed points themselves include the point (distance 0).
        for (std::size_t i = 0; i < n; i += std::max<std::size_t>(1, n / 10)) {
            index.radius_query(pts[i], 1.5, got);
            brute_force_radius(pts, pts[i], 1.5, want);
            EXPECT_EQ(got, want);
            EXPECT_TRUE(std::find(got.begin(), got.end(), i) != got.end());
        }
    }
}

TEST(NeighbourIndex, ClosedBallOnExactBoundary) {
    // Integer lattice: squared distances are exact, so radius 2 must include the points at 2.
    std::vector<Vector3d> pts;
    for (int x = -3; x <= 3; ++x)
        for (int y = -3; y <= 3; ++y)
            for (int z = -3; z <= 3; ++z) pts.emplace_back(x, y, z);
    NeighbourIndex index;
    index.rebuild(pts);
    std::vector<std::size_t> got, want;
    for (double r : {0.0, 1.0, 2.0, 3.0, std::sqrt(2.0), std::sqrt(3.0)}) {
        for (const Vector3d& q : {Vector3d(0, 0, 0), Vector3d(1, -2, 3), Vector3d(3, 3, 3)}) {
            index.radius_query(q, r, got);
            brute_force_radius(pts, q, r, want);
            EXPECT_EQ(got, want) << "r=" << r;
        }
    }
    index.radius_query(Vector3d::Zero(), 1.0, got);
    EXPECT_EQ(got.size(), 7u);  // centre and its six axis neighbours at exactly 1 m
    index.radius_query(Vector3d::Zero(), 0.0, got);
    EXPECT_EQ(got.size(), 1u);
}

TEST(NeighbourIndex, BoundaryAtRandomPointDistance) {
    // The radius equals the distance of one point: tree and brute force must agree exactly.
    std::mt19937_64 rng(5);
    const auto pts = random_cloud(rng, 300, 5.0);
    NeighbourIndex index;
    index.rebuild(pts);
    std::vector<std::size_t> got, want;
    for (std::size_t i = 0; i < pts.size(); i += 7) {
        const Vector3d q = pts[(i * 13 + 1) % pts.size()];
        const double r = std::sqrt(swarm::guidance::squared_distance(pts[i], q));
        index.radius_query(q, r, got);
        brute_force_radius(pts, q, r, want);
        EXPECT_EQ(got, want);
    }
}

TEST(NeighbourIndex, InfiniteRadiusReturnsAllAndBadRadiusNone) {
    std::mt19937_64 rng(9);
    const auto pts = random_cloud(rng, 123, 1e4);
    NeighbourIndex index;
    index.rebuild(pts);
    std::vector<std::size_t> got, want;
    index.radius_query(Vector3d(1e6, 0, 0), std::numeric_limits<double>::infinity(), got);
    brute_force_radius(pts, Vector3d(1e6, 0, 0), std::numeric_limits<double>::infinity(), want);
    ASSERT_EQ(got.size(), pts.size());
    EXPECT_EQ(got, want);
    index.radius_query(Vector3d::Zero(), -1.0, got);
    EXPECT_TRUE(got.empty());
    index.radius_query(Vector3d::Zero(), std::numeric_limits<double>::quiet_NaN(), got);
    EXPECT_TRUE(got.empty());
}

TEST(NeighbourIndex, NearestOtherDistanceEqualsBruteForce) {
    std::mt19937_64 rng(17);
    NeighbourIndex index;
    for (std::size_t n : {2u, 3u, 60u, 1000u}) {
        auto pts = random_cloud(rng, n, 6.0);
        pts.push_back(pts.front());  // a coincident pair: distance 0 for both
        index.rebuild(pts);
        for (std::size_t i = 0; i < pts.size(); ++i) {
            double best = std::numeric_limits<double>::infinity();
            for (std::size_t j = 0; j < pts.size(); ++j)
                if (j != i) best = std::min(best, (pts[i] - pts[j]).norm());
            EXPECT_NEAR(index.nearest_other_distance(i), best, 1e-12);
        }
    }
    index.rebuild(std::vector<Vector3d>{Vector3d::Zero()});
    EXPECT_TRUE(std::isinf(index.nearest_other_distance(0)));
}

TEST(NeighbourIndex, RebuildReplacesPointsAndSurvivesMove) {
    NeighbourIndex index;
    std::vector<std::size_t> got;
    index.radius_query(Vector3d::Zero(), 1.0, got);  // empty index
    EXPECT_TRUE(got.empty());
    std::vector<Vector3d> a = {Vector3d(0, 0, 0), Vector3d(5, 0, 0)};
    index.rebuild(a);
    std::vector<Vector3d> b = {Vector3d(10, 0, 0), Vector3d(0.5, 0, 0), Vector3d(0, 0.2, 0)};
    index.rebuild(b);
    a.clear();  // the index holds its own copy
    NeighbourIndex moved = std::move(index);
    moved.radius_query(Vector3d::Zero(), 1.0, got);
    EXPECT_EQ(got, (std::vector<std::size_t>{1, 2}));
}

}  // namespace
