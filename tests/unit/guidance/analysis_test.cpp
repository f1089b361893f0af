#include "swarm/guidance/analysis.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "paper_params.hpp"
#include "swarm/guidance/potential.hpp"

namespace {

using Eigen::Vector3d;
using namespace swarm::guidance;
using swarm::guidance::testing::table1;
using swarm::guidance::testing::table2;

// Independent reference: sign changes of U'(d)/d on a fine grid, refined by bisection.
std::vector<double> bracket_nonzero_roots(const PhaseParams& p) {
    auto g = [&](double d) {
        return p.c_h / std::sqrt(d * d + 1.0) -
               2.0 * p.mu * p.c_e / p.l_e * std::exp(-d * d / p.l_e);
    };
    std::vector<double> roots;
    const double h = 1e-3;
    for (double a = -p.r; a < p.r + 60.0; a += h) {
        const double b = a + h;
        if (a <= 0.0 && b >= 0.0) continue;  // d = 0 is handled separately
        double lo = a, hi = b;
        if ((g(lo) < 0.0) == (g(hi) < 0.0)) continue;
        for (int it = 0; it < 100; ++it) {
            const double m = 0.5 * (lo + hi);
            ((g(m) < 0.0) == (g(lo) < 0.0) ? lo : hi) = m;
        }
        roots.push_back(0.5 * (lo + hi));
    }
    return roots;
}

TEST(RadialEquilibria, AgreeWithIndependentGridBracket) {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> mu(-1.0, 3.0), le(0.5, 12.0), ce(0.5, 6.0), r(1.0, 10.0);
    std::vector<PhaseParams> cases = {
        table1(2, 4, Vector3d::UnitX()), table1(-1, 6, Vector3d::UnitX()),
        table2(1, Vector3d::UnitZ()), table2(0, Vector3d::UnitZ()), table2(0.7, Vector3d::UnitZ())};
    for (int n = 0; n < 40; ++n) {
        PhaseParams p = table2(mu(rng), Vector3d::UnitZ());
        p.l_e = le(rng);
        p.c_e = ce(rng);
        p.r = r(rng);
        cases.push_back(p);
    }
    int nontrivial = 0;
    for (const auto& p : cases) {
        const auto eq = radial_equilibria(p);
        std::vector<double> solver;
        for (const auto& e : eq) {
            EXPECT_GE(e.radius, 0.0);
            EXPECT_NEAR(radial_gradient(e.d, p), 0.0, 1e-9);
            if (e.d != 0.0) solver.push_back(e.d);
        }
        const auto ref = bracket_nonzero_roots(p);
        ASSERT_EQ(solver.size(), ref.size()) << "mu=" << p.mu << " L_e=" << p.l_e;
        for (std::size_t i = 0; i < ref.size(); ++i) EXPECT_NEAR(solver[i], ref[i], 1e-7);
        nontrivial += !ref.empty();
    }
    EXPECT_GT(nontrivial, 10);  // the random cases do exercise the non-zero roots
}

TEST(RadialEquilibria, StabilityMatchesFiniteDifferenceOfPotential) {
    for (const auto& p : {table1(2, 4, Vector3d::UnitX()), table2(1, Vector3d::UnitZ()),
                          table2(0.7, Vector3d::UnitZ())}) {
        // U along a ray in the ring plane (sigma = 0): perpendicular to k.
        const Vector3d e = p.k.cross(Vector3d(0.3, 0.5, 0.7)).normalized();
        auto u = [&](double rho) { return steering_potential(rho * e, p); };
        for (const auto& eq : radial_equilibria(p)) {
            const double h = 1e-4, rho = eq.radius;
            const double fd2 = (u(rho + h) - 2 * u(rho) + u(rho - h)) / (h * h);
            EXPECT_NEAR(eq.curvature, fd2, 1e-4 * std::max(1.0, std::abs(fd2)));
            const double fd1 = (u(rho + h) - u(rho - h)) / (2 * h);
            EXPECT_NEAR(radial_gradient(eq.d, p), fd1, 1e-6);
        }
    }
}

TEST(Bifurcation, Table1IsSupercriticalAndTable2Subcritical) {
    const auto b1 = classify_bifurcation(table1(2, 4, Vector3d::UnitX()));
    EXPECT_DOUBLE_EQ(b1.mu_c, 1.0 * 1.5 / (2 * 1.5));
    EXPECT_FALSE(b1.subcritical);
    EXPECT_TRUE(std::isnan(b1.mu_sn));
    EXPECT_EQ(b1.regime, Regime::kDoubleRing);
    EXPECT_EQ(classify_bifurcation(table1(-1, 6, Vector3d::UnitX())).regime, Regime::kSingleRing);

    const auto b2 = classify_bifurcation(table2(1, Vector3d::UnitZ()));
    EXPECT_DOUBLE_EQ(b2.mu_c, 1.0 * 9.0 / (2 * 5.0));
    EXPECT_TRUE(b2.subcritical);
    EXPECT_LT(b2.mu_sn, b2.mu_c);
    EXPECT_EQ(b2.regime, Regime::kDoubleRing);
    EXPECT_EQ(classify_bifurcation(table2(0, Vector3d::UnitZ())).regime, Regime::kSingleRing);
}

TEST(Bifurcation, SaddleNodeAndHysteresisFromTheRootCount) {
    const PhaseParams base = table2(1, Vector3d::UnitZ());
    const auto b = classify_bifurcation(base);
    auto count_positive = [&](double mu) {
        PhaseParams p = base;
        p.mu = mu;
        return bracket_nonzero_roots(p).size() / 2;  // +-d pairs
    };
    EXPECT_EQ(count_positive(b.mu_sn * 0.99), 0u);
    EXPECT_EQ(count_positive(b.mu_sn * 1.01), 2u);
    EXPECT_EQ(count_positive(0.5 * (b.mu_sn + b.mu_c)), 2u);
    EXPECT_EQ(count_positive(b.mu_c * 1.05), 1u);
    PhaseParams p = base;
    p.mu = 0.5 * (b.mu_sn + b.mu_c);
    const auto bh = classify_bifurcation(p);
    EXPECT_EQ(bh.regime, Regime::kHysteresis);
    EXPECT_EQ(stable_radii(p).size(), 3u);  // inner ring, r, outer ring
    // Supercritical: one pair appears exactly at mu_c.
    PhaseParams q = table1(0.5, 4, Vector3d::UnitX());
    q.mu = 0.5 * 0.99;
    EXPECT_EQ(bracket_nonzero_roots(q).size(), 0u);
    q.mu = 0.5 * 1.01;
    EXPECT_EQ(bracket_nonzero_roots(q).size(), 2u);
}

TEST(Bounds, Eq32NumericSupremumVersusAnalytic) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-25.0, 25.0);
    const BoundLimits l1{4.0, 1.0}, l2{3.8, 2.0};
    for (const auto& [p, lim, holds] : {std::tuple{table1(2, 4, Vector3d::UnitX()), l1, false},
                                        std::tuple{table1(-1, 6, Vector3d::UnitX()), l1, false},
                                        std::tuple{table1(-1, 6, Vector3d::UnitZ()), l1, false},
                                        std::tuple{table2(1, Vector3d::UnitZ()), l2, true},
                                        std::tuple{table2(0, Vector3d::UnitZ()), l2, true},
                                        std::tuple{table2(0, Vector3d::UnitX()), l2, true}}) {
        const Bounds b = compute_bounds(p, lim);
        EXPECT_EQ(b.eq32_holds, holds);
        EXPECT_GE(b.eq32_numeric, b.eq32_analytic - 1e-12);  // the limit is always approached
        if (!holds) {
            EXPECT_GT(b.eq32_numeric, 2.0 * p.c_h + 0.1);
        }
        // The grid supremum is attained (to grid accuracy) and bounds random samples.
        EXPECT_NEAR(steering_gradient(b.eq32_argmax, p).norm(), std::max(b.eq32_numeric, 0.0),
                    b.eq32_holds ? 1e-2 : 1e-6);
        for (int n = 0; n < 2000; ++n) {
            const Vector3d x(u(rng), u(rng), u(rng));
            EXPECT_LE(steering_gradient(x, p).norm(), b.eq32_numeric + 1e-6);
        }
        // Eq. (11) with |mu| is the sup of the exponential term alone.
        double sup_e = 0.0;
        for (double d = -20; d < 20; d += 1e-4)
            sup_e =
                std::max(sup_e, std::abs(2 * p.mu * p.c_e / p.l_e * d * std::exp(-d * d / p.l_e)));
        EXPECT_NEAR(b.eq11_exponential, sup_e, 1e-6);
    }
}

TEST(Bounds, RepulsionPairBoundAndClusters) {
    const PhaseParams p = table2(1, Vector3d::UnitZ());
    const Bounds b = compute_bounds(p, BoundLimits{3.8, 2.0});
    // Eq. (34) inverts Eq. (13) = Eq. (33).
    PhaseParams q = p;
    q.c_r = b.eq34_c_r;
    EXPECT_NEAR(compute_bounds(q, BoundLimits{3.8, 2.0}).eq13_pair, b.eq33_allowed, 1e-12);
    EXPECT_LT(b.eq34_c_r, p.c_r);      // Table 2 rounds C_r up ...
    EXPECT_GT(b.total_analytic, 3.8);  // ... so the analytic total is marginally above 3.8
    EXPECT_LT(b.total_analytic, 3.9);
    // A single pair at the minimum separation gives exactly Eq. (13).
    const std::vector<Vector3d> one = {Vector3d(2.0, 0, 0)};
    EXPECT_NEAR(repulsion_velocity(Vector3d::Zero(), one, p).norm(), b.eq13_pair, 1e-12);
    // Several neighbours exceed it (errata item 6).
    EXPECT_NEAR(b.repulsion_planar3, 2.0 * b.eq13_pair, 1e-9);
    EXPECT_NEAR(b.repulsion_cap6, 3.5 * b.eq13_pair, 1e-9);
}

// Relaxes a uniform ring under the full velocity field (u_x = 0) to its stationary radius.
double relax_uniform_ring(const PhaseParams& p, std::size_t n, double start_radius) {
    const Vector3d k = p.k.normalized();
    const Vector3d e1 = k.unitOrthogonal(), e2 = k.cross(e1);
    std::vector<Vector3d> x(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double a = 2.0 * std::numbers::pi * static_cast<double>(i) / n;
        x[i] = start_radius * (std::cos(a) * e1 + std::sin(a) * e2);
    }
    PhaseParams q = p;
    q.u_x = 0.0;
    const double dt = 0.02;
    std::vector<Vector3d> v(n);
    for (int step = 0; step < 200000; ++step) {
        double vmax = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            v[i] = velocity_field(x[i], Vector3d::Zero(), x, q);
            vmax = std::max(vmax, v[i].norm());
        }
        for (std::size_t i = 0; i < n; ++i) x[i] += dt * v[i];
        if (vmax < 1e-12) break;
    }
    double mean = 0.0;
    for (const auto& xi : x) mean += xi.norm() / static_cast<double>(n);
    return mean;
}

TEST(UniformRing, ForceBalanceAgreesWithRelaxation) {
    for (const auto& [p, n] : {std::pair{table1(-1, 6, Vector3d::UnitX()), std::size_t{10}},
                               std::pair{table2(0, Vector3d::UnitZ()), std::size_t{9}},
                               std::pair{table2(0, Vector3d::UnitX()), std::size_t{12}}}) {
        const double balance = uniform_ring_radius(p, n);
        ASSERT_TRUE(std::isfinite(balance));
        EXPECT_GT(balance, p.r);  // errata item 7: repulsion pushes the ring outwards
        EXPECT_NEAR(relax_uniform_ring(p, n, p.r), balance, 1e-6);
    }
    // Outer ring of the double-ring field, from its single-agent equilibrium.
    const PhaseParams p = table2(1, Vector3d::UnitZ());
    const auto eq = radial_equilibria(p);
    const double balance = uniform_ring_radius(p, 5, eq.back().d);
    EXPECT_NEAR(relax_uniform_ring(p, 5, eq.back().radius), balance, 1e-6);
    EXPECT_EQ(uniform_ring_radius(p, 1), p.r);
}

}  // namespace

namespace {

bool has_warning(const swarm::guidance::PhaseAnalysis& a, const std::string& needle) {
    for (const auto& w : a.warnings)
        if (w.find(needle) != std::string::npos) return true;
    return false;
}

TEST(AnalysePhase, WarnsWhereThePaperTablesBreakTheirBounds) {
    using namespace swarm::guidance;
    const auto t1a = analyse_phase(table1(2, 4, Eigen::Vector3d::UnitX()), 10, {4.0, 1.0});
    EXPECT_TRUE(has_warning(t1a, "Eq. (32) violated"));
    EXPECT_FALSE(has_warning(t1a, "subcritical"));
    EXPECT_TRUE(std::isnan(t1a.ring_radius));  // d = 0 is unstable in phase A
    EXPECT_TRUE(has_warning(t1a, "C_r = 10 exceeds Eq. (34)"));

    const auto t2a = analyse_phase(table2(1, Eigen::Vector3d::UnitZ()), 9, {3.8, 2.0});
    EXPECT_TRUE(has_warning(t2a, "subcritical"));
    EXPECT_FALSE(has_warning(t2a, "Eq. (32) violated"));
    EXPECT_TRUE(has_warning(t2a, "C_r = 10 exceeds Eq. (34)"));  // rounded up (errata item 6)
    EXPECT_TRUE(has_warning(t2a, "three neighbours"));

    const auto t2b = analyse_phase(table2(0, Eigen::Vector3d::UnitZ()), 9, {3.8, 2.0});
    EXPECT_NEAR(t2b.ring_radius, uniform_ring_radius(table2(0, Eigen::Vector3d::UnitZ()), 9), 0.0);
    EXPECT_FALSE(has_warning(t2b, "subcritical"));  // mu = 0: no pitchfork to warn about

    const auto hyst = analyse_phase(table2(0.75, Eigen::Vector3d::UnitZ()), 9, {3.8, 2.0});
    EXPECT_TRUE(has_warning(hyst, "hysteresis"));
    const auto below = analyse_phase(table2(0.5, Eigen::Vector3d::UnitZ()), 9, {3.8, 2.0});
    EXPECT_TRUE(has_warning(below, "no double ring"));
}

}  // namespace

namespace {

// Relaxes a slightly perturbed uniform ring; returns the radial spread at the end.
double relaxed_spread(const swarm::guidance::PhaseParams& p, std::size_t n) {
    using namespace swarm::guidance;
    const double radius = uniform_ring_radius(p, n);
    const Eigen::Vector3d k = p.k.normalized();
    const Eigen::Vector3d e1 = k.unitOrthogonal(), e2 = k.cross(e1);
    std::mt19937_64 rng(4);
    std::normal_distribution<double> kick(0.0, 1e-3);
    std::vector<Eigen::Vector3d> x(n), v(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double a = 2.0 * std::numbers::pi * static_cast<double>(i) / n;
        x[i] = radius * (std::cos(a) * e1 + std::sin(a) * e2) +
               Eigen::Vector3d(kick(rng), kick(rng), kick(rng));
    }
    PhaseParams q = p;
    q.u_x = 0.0;
    for (int step = 0; step < 20000; ++step) {
        for (std::size_t i = 0; i < n; ++i)
            v[i] = velocity_field(x[i], Eigen::Vector3d::Zero(), x, q);
        for (std::size_t i = 0; i < n; ++i) x[i] += 0.02 * v[i];
    }
    double lo = 1e9, hi = 0.0;
    for (const auto& xi : x) {
        lo = std::min(lo, xi.norm());
        hi = std::max(hi, xi.norm());
    }
    return hi - lo;
}

TEST(UniformRing, LinearStabilityPredictsBuckling) {
    using namespace swarm::guidance;
    const PhaseParams p = table2(0, Eigen::Vector3d::UnitZ());
    const auto small = uniform_ring_stability(p, 9);
    EXPECT_TRUE(small.stable);
    EXPECT_LT(relaxed_spread(p, 9), 1e-3);
    const auto big = uniform_ring_stability(p, 16);
    EXPECT_FALSE(big.stable);
    EXPECT_GT(relaxed_spread(p, 16), 1.0);  // the perturbation grew into two rings
    EXPECT_TRUE(has_warning(analyse_phase(p, 16, {3.8, 2.0}), "unstable"));
    EXPECT_FALSE(has_warning(analyse_phase(p, 9, {3.8, 2.0}), "unstable"));
}

}  // namespace
