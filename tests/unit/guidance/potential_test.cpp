#include "swarm/guidance/potential.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace {

using Eigen::Vector3d;
using swarm::guidance::PhaseParams;

PhaseParams table1_a() {
    PhaseParams p;
    p.mu = 2.0;
    p.r = 4.0;
    p.c_r = 10.0;
    p.l_r = 1.0;
    p.c_h = 1.0;
    p.c_e = 1.5;
    p.l_e = 1.5;
    p.k = Vector3d(1, 0, 0);
    p.u_x = 1.0;
    return p;
}

PhaseParams table2_a() {
    PhaseParams p;
    p.mu = 1.0;
    p.r = 8.0;
    p.c_r = 10.0;
    p.l_r = 1.8;
    p.c_h = 1.0;
    p.c_e = 5.0;
    p.l_e = 9.0;
    p.k = Vector3d(0, 0, 1);
    p.u_x = 11.3;
    return p;
}

Vector3d fd_gradient(const Vector3d& x, const PhaseParams& p) {
    Vector3d g;
    const double h = 1e-5;
    for (int a = 0; a < 3; ++a) {
        Vector3d xp = x, xm = x;
        xp[a] += h;
        xm[a] -= h;
        g[a] = (swarm::guidance::steering_potential(xp, p) -
                swarm::guidance::steering_potential(xm, p)) /
               (2 * h);
    }
    return g;
}

TEST(SteeringPotential, GradientEqualsCentralDifferences) {
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(-15.0, 15.0);
    for (const auto& p : {table1_a(), table2_a()}) {
        for (int n = 0; n < 500; ++n) {
            const Vector3d x(u(rng), u(rng), u(rng));
            const Vector3d g = swarm::guidance::steering_gradient(x, p);
            const Vector3d fd = fd_gradient(x, p);
            EXPECT_LT((g - fd).norm(), 1e-6 * std::max(1.0, fd.norm())) << x.transpose();
        }
    }
}

TEST(SteeringPotential, UnitVectorIsFiniteAtOrigin) {
    const Vector3d g = swarm::guidance::steering_gradient(Vector3d::Zero(), table2_a());
    EXPECT_TRUE(g.allFinite());
}

TEST(Repulsion, VelocityIsMinusGradientOfPairSum) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-4.0, 4.0);
    const PhaseParams p = table2_a();
    for (int n = 0; n < 200; ++n) {
        const Vector3d xi(u(rng), u(rng), u(rng));
        std::vector<Vector3d> nb = {Vector3d(u(rng), u(rng), u(rng)),
                                    Vector3d(u(rng), u(rng), u(rng))};
        auto urep = [&](const Vector3d& x) {
            double s = 0;
            for (auto& xj : nb) s += swarm::guidance::pair_repulsion_potential((x - xj).norm(), p);
            return s;
        };
        Vector3d fd;
        const double h = 1e-5;
        for (int a = 0; a < 3; ++a) {
            Vector3d xp = xi, xm = xi;
            xp[a] += h;
            xm[a] -= h;
            fd[a] = -(urep(xp) - urep(xm)) / (2 * h);
        }
        const Vector3d v = swarm::guidance::repulsion_velocity(xi, nb, p);
        EXPECT_LT((v - fd).norm(), 1e-6 * std::max(1.0, fd.norm()));
    }
}

TEST(SwarmEnergy, MovingFrameVelocityIsMinusGradientSoEnergyDecreases) {
    // Errata item 1: with x_n in every steering term, xdot_n,i = xdot_i - u_c = -grad_i E, hence
    // dE/dt = -sum_i |xdot_n,i|^2. Checked by a central difference of E along xdot_n.
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> u(-9.0, 9.0);
    for (const auto& p : {table1_a(), table2_a()}) {
        for (int trial = 0; trial < 20; ++trial) {
            std::vector<Vector3d> x(8);
            for (auto& xi : x) xi = Vector3d(u(rng), u(rng), u(rng));
            const Vector3d origin(3.0 * trial, 0.0, 0.0);
            std::vector<Vector3d> vn(x.size());
            double rate = 0.0;
            for (std::size_t i = 0; i < x.size(); ++i) {
                vn[i] =
                    swarm::guidance::velocity_field(x[i], origin, x, p) - Vector3d(p.u_x, 0.0, 0.0);
                rate -= vn[i].squaredNorm();
            }
            const double h = 1e-6;
            std::vector<Vector3d> xp = x, xm = x;
            for (std::size_t i = 0; i < x.size(); ++i) {
                xp[i] += h * vn[i];
                xm[i] -= h * vn[i];
            }
            const double fd = (swarm::guidance::swarm_energy(xp, origin, p) -
                               swarm::guidance::swarm_energy(xm, origin, p)) /
                              (2 * h);
            EXPECT_NEAR(fd, rate, 1e-5 * std::max(1.0, std::abs(rate)));
            EXPECT_LE(rate, 0.0);
        }
    }
}

TEST(ExpNeg, WithinTwoUlpOfStdExpOverTheRepulsionRange) {
    // The documented bound of the vectorised exp: relative error <= 2 ulp (4.5e-16) against
    // glibc's exp (itself < 1 ulp) for 0 <= t <= 708, 0 above 708.39, NaN for NaN.
    std::mt19937_64 rng(20261221);
    std::uniform_real_distribution<double> small(0.0, 10.0), large(0.0, 708.0);
    double worst = 0.0;
    for (int i = 0; i < 400000; ++i) {
        const double t = (i % 4 == 0) ? large(rng) : small(rng);
        const double want = std::exp(-t);
        const double got = swarm::guidance::exp_neg(t);
        worst = std::max(worst, std::abs(got - want) / want);
    }
    for (double t : {0.0, 1e-300, 0.5 * std::log(2.0), std::log(2.0), 1.0, 100.0, 707.9}) {
        worst =
            std::max(worst, std::abs(swarm::guidance::exp_neg(t) - std::exp(-t)) / std::exp(-t));
    }
    EXPECT_LE(worst, 4.5e-16);
    EXPECT_EQ(swarm::guidance::exp_neg(0.0), 1.0);
    EXPECT_EQ(swarm::guidance::exp_neg(708.4), 0.0);
    EXPECT_EQ(swarm::guidance::exp_neg(std::numeric_limits<double>::infinity()), 0.0);
    EXPECT_TRUE(std::isnan(swarm::guidance::exp_neg(std::nan(""))));
    RecordProperty("max_relative_error", std::to_string(worst));
}

TEST(RepulsionKernel, AgreesWithTheScalarFormulaAndIgnoresCoincidentNeighbours) {
    // The kernel against the textbook sum with std::exp in plain order: equal up to rounding
    // (the kernel sums in four lanes), for every tail length 0..3.
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-6.0, 6.0);
    const auto p = table2_a();
    for (std::size_t n = 0; n < 40; ++n) {
        std::vector<Vector3d> nb(n);
        for (auto& x : nb) x = Vector3d(u(rng), u(rng), u(rng));
        const Vector3d xi(u(rng), u(rng), u(rng));
        if (n > 3) nb[2] = xi;  // coincident: contributes 0
        Vector3d want = Vector3d::Zero();
        for (const auto& xj : nb) {
            const Vector3d d = xi - xj;
            const double dist = d.norm();
            if (dist > 0.0) want += p.c_r / p.l_r * std::exp(-dist / p.l_r) / dist * d;
        }
        const Vector3d got = swarm::guidance::repulsion_velocity(xi, nb, p);
        EXPECT_LE((got - want).norm(), 1e-14 * std::max(1.0, want.norm())) << n;
        EXPECT_TRUE(got.allFinite());
    }
}

TEST(RepulsionKernel, SimdEqualsTheOneAtATimeFormBitForBit) {
    // Every SIMD form this CPU has (AVX2: 4 lanes, AVX-512: 8 lanes with masked tails) performs
    // the reference form's operations lane by lane and adds the terms in the same order:
    // identical bits for every neighbour count (every tail length of both widths), coincident,
    // far (exp underflows to 0) and NaN neighbours included.
    using swarm::guidance::RepulsionSimd;
    const auto p = table2_a();
    swarm::guidance::NeighbourBuffer buf;
    const RepulsionSimd best = swarm::guidance::repulsion_simd_supported();
    int forms = 0;
    for (const RepulsionSimd simd : {RepulsionSimd::kAvx2, RepulsionSimd::kAvx512}) {
        if (static_cast<int>(simd) > static_cast<int>(best)) continue;
        ++forms;
        swarm::guidance::limit_repulsion_simd(simd);
        ASSERT_EQ(swarm::guidance::repulsion_simd(), simd);
        std::mt19937_64 rng(17);
        std::uniform_real_distribution<double> u(-40.0, 40.0);
        for (std::size_t n = 0; n < 70; ++n) {
            std::vector<Vector3d> nb(n);
            for (auto& x : nb) x = Vector3d(u(rng), u(rng), u(rng));
            const Vector3d xi(u(rng), u(rng), u(rng));
            if (n > 5) nb[5] = xi;
            if (n > 6) nb[6] = xi + Vector3d(2000.0, 0.0, 0.0);  // exp underflows to 0
            if (n > 9) nb[9] = xi + Vector3d(1e-300, 0.0, 0.0);  // tiny, not coincident
            buf.assign(nb);
            const Vector3d got = swarm::guidance::repulsion_velocity(xi, buf.view(), p);
            const Vector3d ref = swarm::guidance::repulsion_velocity_reference(xi, buf.view(), p);
            for (int a = 0; a < 3; ++a) {
                EXPECT_EQ(std::bit_cast<std::uint64_t>(got[a]),
                          std::bit_cast<std::uint64_t>(ref[a]))
                    << to_string(simd) << " n=" << n << " axis " << a;
            }
        }
        // A NaN neighbour makes the sum NaN in every form (never silently dropped).
        std::vector<Vector3d> bad(11, Vector3d(1.0, 2.0, 3.0));
        bad[10] = Vector3d(std::nan(""), 0.0, 0.0);
        buf.assign(bad);
        EXPECT_TRUE(
            std::isnan(swarm::guidance::repulsion_velocity(Vector3d::Zero(), buf.view(), p).x()))
            << to_string(simd);
    }
    swarm::guidance::limit_repulsion_simd(RepulsionSimd::kAvx512);
    EXPECT_EQ(swarm::guidance::repulsion_simd(), best);
    RecordProperty("simd", to_string(best));
    RecordProperty("forms_compared", forms);
}

}  // namespace
