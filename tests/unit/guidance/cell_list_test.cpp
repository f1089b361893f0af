#include "swarm/guidance/cell_list.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "swarm/guidance/neighbours.hpp"

namespace {

using Eigen::Vector3d;
using swarm::guidance::brute_force_radius;
using swarm::guidance::CellList;

std::vector<Vector3d> random_cloud(std::mt19937_64& rng, std::size_t n, double half_width) {
    std::uniform_real_distribution<double> u(-half_width, half_width);
    std::vector<Vector3d> pts(n);
    for (auto& p : pts) p = Vector3d(u(rng), u(rng), u(rng));
    return pts;
}

// Every indexed point and random outside points as queries, against the linear scan.
void expect_equal_to_brute_force(const CellList& cells, const std::vector<Vector3d>& pts, double r,
                                 std::mt19937_64& rng, const std::string& what) {
    std::vector<std::size_t> got, want;
    for (std::size_t i = 0; i < pts.size(); ++i) {
        cells.radius_query(pts[i], r, got);
        brute_force_radius(pts, pts[i], r, want);
        ASSERT_EQ(got, want) << what << " query point " << i << " r=" << r;
    }
    for (const auto& q : random_cloud(rng, 30, 15.0)) {
        cells.radius_query(q, r, got);
        brute_force_radius(pts, q, r, want);
        ASSERT_EQ(got, want) << what << " outside query r=" << r;
    }
}

TEST(CellList, EqualsBruteForceOnRandomCloudsAndRadii) {
    std::mt19937_64 rng(20261221);
    std::uniform_real_distribution<double> radius(0.05, 9.0);
    CellList cells;
    for (std::size_t n : {0u, 1u, 2u, 9u, 100u, 1000u, 3000u}) {
        const auto pts = random_cloud(rng, n, 10.0);
        for (int trial = 0; trial < 4; ++trial) {
            const double r = radius(rng);
            cells.rebuild(pts, r);
            ASSERT_EQ(cells.size(), n);
            EXPECT_GE(cells.cell_size(), r);
            expect_equal_to_brute_force(cells, pts, r, rng, "n=" + std::to_string(n));
            // A smaller query radius than the rebuild radius is within the contract too.
            expect_equal_to_brute_force(cells, pts, 0.5 * r, rng, "half radius");
        }
    }
}

TEST(CellList, ClosedBallOnLatticeAtTheRadiusAndOnCellBorders) {
    // Integer lattice with spacing = radius: every point lies exactly on a cell border (cell side
    // = radius up to the 1e-12 margin) and its 6 face neighbours sit exactly at the radius, where
    // squared distances are exact: the closed ball must contain them.
    std::mt19937_64 rng(7);
    for (double spacing : {1.0, 0.25, 4.0, 3.0}) {
        std::vector<Vector3d> pts;
        for (int x = -4; x <= 4; ++x)
            for (int y = -4; y <= 4; ++y)
                for (int z = -4; z <= 4; ++z)
                    pts.emplace_back(x * spacing, y * spacing, z * spacing);
        CellList cells;
        for (double factor : {1.0, std::sqrt(2.0), std::sqrt(3.0), 2.0}) {
            const double r = factor * spacing;
            cells.rebuild(pts, r);
            expect_equal_to_brute_force(cells, pts, r, rng, "lattice " + std::to_string(spacing));
        }
        cells.rebuild(pts, spacing);
        std::vector<std::size_t> got;
        const std::size_t centre = pts.size() / 2;  // (0, 0, 0)
        cells.radius_query(pts[centre], spacing, got);
        EXPECT_EQ(got.size(), 7u) << "the centre and its 6 face neighbours at exactly the radius";
    }
}

TEST(CellList, PairsExactlyAtTheRadiusAcrossRandomOffsets) {
    // Pairs separated by exactly r along an axis (exact in binary: r a power of two times a small
    // integer), shifted by random offsets so the pair straddles cell borders in every way.
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> u(-20.0, 20.0);
    for (double r : {4.0, 0.5, 1.5}) {
        std::vector<Vector3d> pts;
        for (int k = 0; k < 200; ++k) {
            const Vector3d a(std::round(u(rng) * 64.0) / 64.0, std::round(u(rng) * 64.0) / 64.0,
                             std::round(u(rng) * 64.0) / 64.0);
            Vector3d b = a;
            b[k % 3] += (k % 2 == 0) ? r : -r;
            pts.push_back(a);
            pts.push_back(b);
        }
        CellList cells;
        cells.rebuild(pts, r);
        expect_equal_to_brute_force(cells, pts, r, rng, "pairs at r=" + std::to_string(r));
        std::vector<std::size_t> got;
        for (std::size_t i = 0; i < pts.size(); i += 2) {
            cells.radius_query(pts[i], r, got);
            EXPECT_TRUE(std::find(got.begin(), got.end(), i + 1) != got.end()) << i;
        }
    }
}

TEST(CellList, DegenerateInputs) {
    std::mt19937_64 rng(3);
    const auto pts = random_cloud(rng, 50, 5.0);
    CellList cells;
    std::vector<std::size_t> got, want;
    // Infinite radius: one cell, everyone.
    cells.rebuild(pts, std::numeric_limits<double>::infinity());
    cells.radius_query(pts[0], std::numeric_limits<double>::infinity(), got);
    EXPECT_EQ(got.size(), pts.size());
    // Zero radius: the point itself only (the cloud has no duplicates).
    cells.rebuild(pts, 0.0);
    cells.radius_query(pts[3], 0.0, got);
    EXPECT_EQ(got, std::vector<std::size_t>{3});
    // NaN and negative radii: nothing.
    cells.rebuild(pts, 2.0);
    cells.radius_query(pts[0], std::nan(""), got);
    EXPECT_TRUE(got.empty());
    cells.radius_query(pts[0], -1.0, got);
    EXPECT_TRUE(got.empty());
    // A query radius above the rebuild radius is still answered correctly (linear scan).
    cells.radius_query(pts[0], 6.0, got);
    brute_force_radius(pts, pts[0], 6.0, want);
    EXPECT_EQ(got, want);
    // A sparse cloud with a tiny radius does not blow up the grid.
    std::vector<Vector3d> sparse{Vector3d(0, 0, 0), Vector3d(1e4, -1e4, 3e3), Vector3d(1e-3, 0, 0)};
    cells.rebuild(sparse, 1e-3);
    auto d = cells.dims();
    EXPECT_LE(d[0] * d[1] * d[2], 64);
    expect_equal_to_brute_force(cells, sparse, 1e-3, rng, "sparse");
    // Coincident points.
    std::vector<Vector3d> same(5, Vector3d(1, 2, 3));
    cells.rebuild(same, 1.0);
    cells.radius_query(same[0], 0.0, got);
    EXPECT_EQ(got.size(), 5u);
}

TEST(CellList, NoAllocationAfterTheFirstRebuild) {
    std::mt19937_64 rng(11);
    auto pts = random_cloud(rng, 500, 10.0);
    CellList cells;
    cells.rebuild(pts, 4.0);
    std::vector<std::size_t> got;
    got.reserve(pts.size());
    cells.radius_query(pts[0], 4.0, got);
    const std::size_t* before = got.data();
    for (int k = 0; k < 5; ++k) {
        for (auto& p : pts) p += Vector3d(0.01, -0.02, 0.005);
        cells.rebuild(pts, 4.0);
        cells.radius_query(pts[k], 4.0, got);
    }
    EXPECT_EQ(got.data(), before);
}

}  // namespace
