// Pole placement, the rank test of Eq. (30), the servo designs and the saturation/anti-windup law.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "swarm/common/error.hpp"
#include "swarm/plant/six_dof.hpp"

namespace swarm::plant {
namespace {

using Complex = std::complex<double>;

// Max over requested poles of the relative distance to the nearest eigenvalue of m, matching
// each eigenvalue once.
double pole_error(const Eigen::MatrixXd& m, const std::vector<Complex>& poles) {
    Eigen::EigenSolver<Eigen::MatrixXd> es(m, false);
    std::vector<bool> used(static_cast<std::size_t>(es.eigenvalues().size()), false);
    double worst = 0;
    for (const auto& p : poles) {
        double best = 1e300;
        std::size_t bi = 0;
        for (std::size_t i = 0; i < used.size(); ++i) {
            const double d = std::abs(es.eigenvalues()[static_cast<Eigen::Index>(i)] - p);
            if (!used[i] && d < best) {
                best = d;
                bi = i;
            }
        }
        used[bi] = true;
        worst = std::max(worst, best / std::abs(p));
    }
    return worst;
}

TEST(PolePlacement, RandomSystemsGetTheirPoles) {
    std::mt19937_64 rng(7);
    std::normal_distribution<double> nd;
    for (int trial = 0; trial < 10; ++trial) {
        const int n = 4 + trial % 5, m = 1 + trial % 3;
        Eigen::MatrixXd a(n, n), b(n, m);
        for (int i = 0; i < a.size(); ++i) a.data()[i] = nd(rng);
        for (int i = 0; i < b.size(); ++i) b.data()[i] = nd(rng);
        std::vector<Complex> poles;
        for (int i = 0; i < n; ++i) {
            if (i + 1 < n && i % 3 == 0) {
                poles.emplace_back(-1.0 - i, 0.5 + i);
                poles.emplace_back(-1.0 - i, -0.5 - i);
                ++i;
            } else {
                poles.emplace_back(-0.7 - 0.9 * i, 0.0);
            }
        }
        const PolePlacement pp = place_poles(a, b, poles, 3);
        EXPECT_LT(pole_error(a - b * pp.k, poles), 1e-6) << "trial " << trial;
        EXPECT_LT(pp.max_relative_error, 1e-6);
    }
}

TEST(PolePlacement, RejectsBadRequests) {
    Eigen::MatrixXd a(2, 2), b(2, 1);
    a << 0, 1, 0, 0;
    b << 0, 1;
    EXPECT_THROW((void)place_poles(a, b, {{-1, 1}, {-2, 0}}), ConfigError);  // no conjugate
    EXPECT_THROW((void)place_poles(a, b, {{-1, 0}}), ConfigError);           // wrong count
    Eigen::MatrixXd b0(2, 1);
    b0 << 1, 0;  // the double integrator is not controllable from the first state
    EXPECT_THROW((void)place_poles(a, b0, {{-1, 0}, {-2, 0}}), ConfigError);
}

TEST(Servo, RankTestOfEq30FailsWithAClearError) {
    // Two outputs but one input: [A B; C 0] cannot have rank n + p.
    Eigen::MatrixXd a(2, 2), b(2, 1), c = Eigen::MatrixXd::Identity(2, 2);
    a << -1, 0, 0, -2;
    b << 1, 1;
    try {
        (void)design_servo("test", a, b, c, {"y1", "y2"}, {{-1, 0}, {-2, 0}, {-3, 0}, {-4, 0}});
        FAIL() << "no error";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("Eq. (30)"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("test"), std::string::npos) << e.what();
    }
}

TEST(Servo, ClosedLoopEigenvaluesAreTheRequestedPoles) {
    const auto d = cached_design(default_airframe_path(), 11.3);
    for (const ServoDesign* s : {&d->longitudinal, &d->lateral}) {
        const Eigen::Index n = s->a.rows(), p = s->c.rows();
        EXPECT_EQ(s->rank, n + p);
        // Closed loop of Eq. (29) under Eq. (31), assembled independently of the design code.
        Eigen::MatrixXd cl = Eigen::MatrixXd::Zero(n + p, n + p);
        cl.topLeftCorner(n, n) = s->a - s->b * s->k1;
        cl.topRightCorner(n, p) = -s->b * s->k2;
        cl.bottomLeftCorner(p, n) = s->c;
        const auto& req = s->channel == "longitudinal" ? d->airframe.longitudinal_poles
                                                       : d->airframe.lateral_poles;
        EXPECT_LT(pole_error(cl, req), 1e-6) << s->channel;
    }
}

TEST(Servo, SaturationAndConditionalIntegration) {
    const auto d = cached_design(default_airframe_path(), 11.3);
    const ServoDesign& s = d->longitudinal;
    const Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
    // A large integral state drives the elevator into its limit.
    Eigen::VectorXd xi(2);
    xi << 0.0, 10.0;
    const Eigen::VectorXd u_free = -s.k2 * xi;
    const Eigen::VectorXd lo = d->long_lo, hi = d->long_hi;
    ASSERT_TRUE(u_free[0] > hi[0] || u_free[0] < lo[0]);
    const double excess_sign = u_free[0] > hi[0] ? 1.0 : -1.0;
    // An error whose integral pushes further into the limit: integrators frozen.
    Eigen::VectorXd e(2);
    e << 0.0, excess_sign * (-s.k2(0, 1) > 0 ? 1.0 : -1.0);
    ServoOutput out = servo_law(s, x, xi, e, lo, hi);
    EXPECT_TRUE(out.saturated & 1U);
    EXPECT_LE(out.u[0], hi[0]);
    EXPECT_GE(out.u[0], lo[0]);
    EXPECT_EQ(out.xi_dot.norm(), 0.0);
    // Without anti-windup the integrator keeps integrating the error.
    EXPECT_EQ(servo_law(s, x, xi, e, lo, hi, false).xi_dot, e);
    // An error that drives the input back inside its range is integrated.
    out = servo_law(s, x, xi, -e, lo, hi);
    EXPECT_EQ(out.xi_dot, -e);
    // Inside the limits nothing is clipped and u = -K1 x - K2 xi.
    xi.setZero();
    out = servo_law(s, x, xi, e, lo, hi);
    EXPECT_EQ(out.saturated, 0U);
    EXPECT_EQ(out.xi_dot, e);
}

}  // namespace
}  // namespace swarm::plant
