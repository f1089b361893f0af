// Checks the expected-radius rule of metrics.hpp against real point-mass simulations of the
// paper's Table 1 (Section III) and Table 2 (as point masses), integrated here with a small
// fixed-step RK4 of the corrected Eq. (18), with the errata-item-8 perturbation at each switch.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "paper_params.hpp"
#include "swarm/guidance/analysis.hpp"
#include "swarm/guidance/metrics.hpp"
#include "swarm/guidance/potential.hpp"

namespace {

using Eigen::Vector3d;
using namespace swarm::guidance;
using swarm::guidance::testing::table1;
using swarm::guidance::testing::table2;

struct Trajectory {
    std::vector<Frame> frames;
};

// Agents uniform in the cube [-box, box]^3 with a minimum separation; RK4 with step dt; frames
// every 0.1 s; at each phase switch every agent is displaced by N(0, (1e-3 m)^2) per axis.
Trajectory simulate(std::span<const PhaseWindow> phases, std::size_t n, double box, double min_sep,
                    std::uint64_t seed, double dt = 0.02) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-box, box);
    std::normal_distribution<double> kick(0.0, 1e-3);
    std::vector<Vector3d> x;
    while (x.size() < n) {
        const Vector3d c(u(rng), u(rng), u(rng));
        bool ok = true;
        for (const auto& y : x) ok = ok && (c - y).norm() >= min_sep;
        if (ok) x.push_back(c);
    }
    auto field = [](const std::vector<Vector3d>& xs, const Vector3d& o, const PhaseParams& p) {
        std::vector<Vector3d> v(xs.size());
        for (std::size_t i = 0; i < xs.size(); ++i) v[i] = velocity_field(xs[i], o, xs, p);
        return v;
    };
    auto axpy = [](const std::vector<Vector3d>& a, const std::vector<Vector3d>& b, double h) {
        std::vector<Vector3d> r(a.size());
        for (std::size_t i = 0; i < a.size(); ++i) r[i] = a[i] + h * b[i];
        return r;
    };
    Trajectory run;
    std::size_t ph = 0;
    const auto steps = static_cast<long>(std::lround(phases.back().t_end / dt));
    const auto every = static_cast<long>(std::lround(0.1 / dt));
    for (long s = 0; s <= steps; ++s) {
        const double t = static_cast<double>(s) * dt;
        while (ph + 1 < phases.size() && t >= phases[ph + 1].t_start - 1e-9) {
            ++ph;
            for (auto& xi : x) xi += Vector3d(kick(rng), kick(rng), kick(rng));
        }
        const PhaseParams& p = phases[ph].params;
        const Vector3d o(p.u_x * t, 0, 0), e(p.u_x, 0, 0);
        const auto k1 = field(x, o, p);
        if (s % every == 0) {
            Frame f;
            f.t = t;
            f.origin = o;
            f.position = x;
            f.velocity = k1;
            run.frames.push_back(std::move(f));
        }
        if (s == steps) break;
        const auto k2 = field(axpy(x, k1, dt / 2), o + dt / 2 * e, p);
        const auto k3 = field(axpy(x, k2, dt / 2), o + dt / 2 * e, p);
        const auto k4 = field(axpy(x, k3, dt), o + dt * e, p);
        for (std::size_t i = 0; i < x.size(); ++i)
            x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    return run;
}

double nearest(const std::vector<double>& v, double x) {
    double best = std::numeric_limits<double>::infinity();
    for (double y : v) best = std::min(best, std::abs(x - y));
    return best;
}

void expect_single_ring(const PhaseMetrics& pm, const Vector3d& normal, std::size_t n) {
    EXPECT_TRUE(pm.converged) << pm.name;
    ASSERT_EQ(pm.rings.size(), 1u) << pm.name;
    EXPECT_EQ(pm.rings[0].count, static_cast<int>(n));
    ASSERT_EQ(pm.expected_radii.size(), 1u);
    EXPECT_NEAR(pm.rings[0].radius, pm.expected_radii[0], 1e-2) << pm.name;
    EXPECT_NEAR(pm.rings[0].normal.dot(normal), 1.0, 1e-3) << pm.name;
}

TEST(FormationSim, Table1DoubleRingThenRingYZThenRingXY) {
    const std::vector<PhaseWindow> phases = {{"A", 0, 50, table1(2, 4, Vector3d::UnitX())},
                                             {"B", 50, 100, table1(-1, 6, Vector3d::UnitX())},
                                             {"C", 100, 150, table1(-1, 6, Vector3d::UnitZ())}};
    MetricsOptions o;
    o.safety_distance = 1.0;  // Section III: minimum separation 1
    double worst_single_agent_error = 0.0;
    for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
        const Trajectory run = simulate(phases, 10, 4.0, 1.0, seed);
        const RunMetrics m = compute_metrics(run.frames, phases, o);
        const auto& a = m.phases[0];
        EXPECT_TRUE(a.converged) << "seed " << seed;
        ASSERT_EQ(a.rings.size(), 2u) << "seed " << seed;  // double ring in the y-z plane
        ASSERT_EQ(a.expected_radii.size(), 2u);
        for (std::size_t q = 0; q < 2; ++q) {
            EXPECT_NEAR(a.rings[q].radius, a.expected_radii[q], 0.2) << "seed " << seed;
            EXPECT_NEAR(std::abs(a.rings[q].normal.x()), 1.0, 1e-3);
            worst_single_agent_error =
                std::max(worst_single_agent_error, nearest(a.equilibrium_radii, a.rings[q].radius));
        }
        expect_single_ring(m.phases[1], Vector3d::UnitX(), 10);  // ring in the y-z plane
        expect_single_ring(m.phases[2], Vector3d::UnitZ(), 10);  // ring in the x-y plane
        EXPECT_GE(m.global.min_separation_after_1s, 1.0);
        EXPECT_LE(m.global.max_speed, 5.0);  // Section III: maximum speed 5
        for (const auto& pm : m.phases) EXPECT_LE(pm.energy_end, pm.energy_start);
    }
    // Errata item 7: the bare single-agent radii would miss the double ring by more than this.
    EXPECT_GT(worst_single_agent_error, 0.2);
}

TEST(FormationSim, Table2PointMassDoubleRingXYThenRingXYThenRingYZ) {
    const std::vector<PhaseWindow> phases = {{"A", 0, 100, table2(1, Vector3d::UnitZ())},
                                             {"B", 100, 200, table2(0, Vector3d::UnitZ())},
                                             {"C", 200, 300, table2(0, Vector3d::UnitX())}};
    MetricsOptions o;
    o.safety_distance = 2.0;  // Section IV-C: |x_ij|min = 2 m
    for (std::uint64_t seed : {1u, 2u, 3u}) {
        const Trajectory run = simulate(phases, 9, 15.0, 2.0, seed);
        const RunMetrics m = compute_metrics(run.frames, phases, o);
        const auto& a = m.phases[0];
        ASSERT_EQ(a.rings.size(), 2u) << "seed " << seed;  // double ring in the x-y plane
        ASSERT_EQ(a.expected_radii.size(), 2u);
        for (std::size_t q = 0; q < 2; ++q) {
            EXPECT_NEAR(a.rings[q].radius, a.expected_radii[q], 0.25) << "seed " << seed;
            // One agent spans no plane (its scatter matrix has rank 1, so the fitted normal is
            // any vector orthogonal to it): the 1 + 8 split that seed 1 reaches since the
            // vectorised exp (issue 15) is checked by max_abs_sigma below instead.
            if (a.rings[q].count >= 2) {
                EXPECT_NEAR(std::abs(a.rings[q].normal.z()), 1.0, 1e-3)
                    << "seed " << seed << " ring " << q << " of " << a.rings[q].count << " agents";
            }
        }
        EXPECT_LT(a.max_abs_sigma, o.sigma_tol);
        EXPECT_LT(a.max_radius_error, o.radius_tol);
        expect_single_ring(m.phases[1], Vector3d::UnitZ(), 9);  // ring in the x-y plane
        expect_single_ring(m.phases[2], Vector3d::UnitX(), 9);  // ring in the y-z plane
        EXPECT_LE(m.global.max_speed_dev, 3.8);
        EXPECT_GE(m.global.min_separation_after_1s, 2.0);
    }
}

}  // namespace
