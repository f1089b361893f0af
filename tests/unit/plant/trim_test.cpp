// Trim, numerical linearisation and modes of the nonlinear 6-DOF model.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

#include "swarm/common/error.hpp"
#include "swarm/plant/trim.hpp"

namespace swarm::plant {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Fixture : ::testing::Test {
    static void SetUpTestSuite() {
        af = new Airframe(load_airframe(default_airframe_path()));
        trim = new Trim(trim_level_flight(*af, 11.3));
        lin = new Linearisation(linearise(*af, *trim));
    }
    static void TearDownTestSuite() {
        delete lin;
        delete trim;
        delete af;
    }
    static Airframe* af;
    static Trim* trim;
    static Linearisation* lin;
};
Airframe* Fixture::af = nullptr;
Trim* Fixture::trim = nullptr;
Linearisation* Fixture::lin = nullptr;

// Classical RK4 of the open-loop nonlinear model with constant commands.
AircraftState simulate_nonlinear(const Airframe& af, AircraftState x, const EffectorVector& u,
                                 double t_end, double h) {
    for (double t = 0; t < t_end - 1e-12; t += h) {
        const AircraftState k1 = aircraft_derivatives(af, x, u);
        const AircraftState k2 = aircraft_derivatives(af, x + 0.5 * h * k1, u);
        const AircraftState k3 = aircraft_derivatives(af, x + 0.5 * h * k2, u);
        const AircraftState k4 = aircraft_derivatives(af, x + h * k3, u);
        x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return x;
}

Eigen::VectorXd simulate_linear(const LinearModel& m, Eigen::VectorXd x, double t_end, double h) {
    for (double t = 0; t < t_end - 1e-12; t += h) {
        auto f = [&](const Eigen::VectorXd& y) -> Eigen::VectorXd { return m.a * y; };
        const Eigen::VectorXd k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2),
                              k4 = f(x + h * k3);
        x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return x;
}

TEST_F(Fixture, TrimResidualVanishesAndMatchesTheNote) {
    EXPECT_LT(trim->residual, 1e-10);
    const AircraftState xd = aircraft_derivatives(*af, trim->state, trim->command);
    EXPECT_LT(xd.segment<13>(kU).cwiseAbs().maxCoeff(), 1e-10);  // all but position
    // The note: CL ~ 0.79 and alpha of order 8-9 deg at 11.3 m/s.
    EXPECT_NEAR(trim->cl, 0.79, 0.02);
    EXPECT_GT(trim->alpha, 8 * kDeg);
    EXPECT_LT(trim->alpha, 9 * kDeg);
    EXPECT_NEAR(std::hypot(trim->u0, trim->w0), 11.3, 1e-12);
    // Level flight: the climb rate is zero.
    EXPECT_NEAR(xd[kPd], 0.0, 1e-10);
    // Vertical balance in the earth frame: lift + thrust sin(alpha) = weight.
    const double qbar_s = 0.5 * af->air_density * 11.3 * 11.3 * af->wing_area;
    const double lift = qbar_s * trim->cl;
    const double drag = qbar_s * trim->cd;
    EXPECT_NEAR(lift + trim->thrust * std::sin(trim->alpha), af->mass * af->gravity, 1e-8);
    EXPECT_NEAR(trim->thrust * std::cos(trim->alpha), drag, 1e-8);
}

TEST_F(Fixture, NoTrimBeyondTheLiftRangeIsAConfigError) {
    EXPECT_THROW((void)trim_level_flight(*af, 3.0), ConfigError);
}

TEST_F(Fixture, JacobiansAgreeBetweenStepSizes) {
    EXPECT_LT(lin->step_check, 1e-6);
    const Linearisation coarse = linearise(*af, *trim, 1e-4);
    const auto rel = [](const Eigen::MatrixXd& p, const Eigen::MatrixXd& q) {
        return ((p - q).array().abs() / (1.0 + p.array().abs())).maxCoeff();
    };
    EXPECT_LT(rel(lin->a_full, coarse.a_full), 1e-6);
    EXPECT_LT(rel(lin->b_full, coarse.b_full), 1e-6);
}

TEST_F(Fixture, JacobianHasTheStructureOfEqs22And23) {
    const auto& lo = lin->longitudinal.a;
    const auto& la = lin->lateral.a;
    const double g = af->gravity, th = trim->alpha;
    EXPECT_NEAR(lo(0, 3), -g * std::cos(th), 1e-6);  // X_theta
    EXPECT_NEAR(lo(1, 3), -g * std::sin(th), 1e-6);  // Z_theta
    EXPECT_NEAR(lo(3, 2), 1.0, 1e-8);                 // theta-dot = q
    EXPECT_NEAR(lo(4, 4), -33.0, 1e-6);               // actuator lags
    EXPECT_NEAR(lo(5, 5), -33.0, 1e-6);
    EXPECT_NEAR(la(0, 3), g * std::cos(th), 1e-6);    // Y_phi
    EXPECT_NEAR(la(3, 1), 1.0, 1e-8);                 // phi-dot = p + tan(theta0) r
    EXPECT_NEAR(la(3, 2), std::tan(th), 1e-8);
    EXPECT_NEAR(la(4, 2), 1.0 / std::cos(th), 1e-8);  // psi-dot = r / cos(theta0)
    EXPECT_NEAR(la.col(4).norm(), 0.0, 1e-9);         // nothing depends on heading
    EXPECT_LT(lin->coupling, 1e-8);                   // symmetric trim decouples the axes
}

TEST_F(Fixture, LinearModelReproducesSmallPerturbationsOfTheNonlinearModel) {
    const double t_end = 3.0, h = 0.002;
    {
        Eigen::VectorXd dx0(6);
        dx0 << 0.1, 0.1, 0.02, 0.0, 0.0, 0.0;  // du, dw, dq
        AircraftState x0 = trim->state;
        for (int i = 0; i < 6; ++i) x0[kLongStates[i]] += dx0[i];
        const AircraftState xn = simulate_nonlinear(*af, x0, trim->command, t_end, h);
        const Eigen::VectorXd xl = simulate_linear(lin->longitudinal, dx0, t_end, h);
        Eigen::VectorXd dn(6);
        for (int i = 0; i < 6; ++i) dn[i] = xn[kLongStates[i]] - trim->state[kLongStates[i]];
        EXPECT_LT((dn - xl).norm(), 0.02 * xl.norm()) << dn.transpose() << "\n" << xl.transpose();
    }
    {
        Eigen::VectorXd dx0(7);
        dx0 << 0.1, 0.05, 0.02, 0.01, 0.0, 0.0, 0.0;  // dv, dp, dr, dphi
        AircraftState x0 = trim->state;
        for (int i = 0; i < 7; ++i) x0[kLatStates[i]] += dx0[i];
        const AircraftState xn = simulate_nonlinear(*af, x0, trim->command, t_end, h);
        const Eigen::VectorXd xl = simulate_linear(lin->lateral, dx0, t_end, h);
        Eigen::VectorXd dn(7);
        for (int i = 0; i < 7; ++i) dn[i] = xn[kLatStates[i]] - trim->state[kLatStates[i]];
        EXPECT_LT((dn - xl).norm(), 0.02 * xl.norm()) << dn.transpose() << "\n" << xl.transpose();
    }
}

TEST_F(Fixture, ModesHaveTheExpectedCharacter) {
    const auto find = [](const std::vector<Mode>& modes, const std::string& name) {
        for (const auto& m : modes) {
            if (m.name == name && m.eigenvalue.imag() >= 0) return m;
        }
        ADD_FAILURE() << "no mode " << name;
        return Mode{};
    };
    const Mode sp = find(lin->longitudinal_modes, "short period");
    const Mode ph = find(lin->longitudinal_modes, "phugoid");
    EXPECT_LT(sp.eigenvalue.real(), 0.0);
    EXPECT_GT(sp.damping, 0.3);
    EXPECT_GT(ph.eigenvalue.imag(), 0.0);  // oscillatory
    EXPECT_LT(ph.damping, 0.2);            // lightly damped
    EXPECT_LT(ph.frequency, 0.3 * sp.frequency);
    const Mode roll = find(lin->lateral_modes, "roll subsidence");
    const Mode dutch = find(lin->lateral_modes, "Dutch roll");
    const Mode spiral = find(lin->lateral_modes, "spiral");
    EXPECT_EQ(roll.eigenvalue.imag(), 0.0);
    EXPECT_LT(roll.eigenvalue.real(), -1.0);
    EXPECT_GT(dutch.eigenvalue.imag(), 0.0);
    EXPECT_LT(dutch.eigenvalue.real(), 0.0);
    EXPECT_LT(std::abs(spiral.eigenvalue), 0.1);   // near neutral
    EXPECT_LT(std::abs(spiral.eigenvalue), 0.05 * roll.frequency);

    // The structural identification lists exactly the eigenvalues of A.
    for (const auto* pair : {&lin->longitudinal, &lin->lateral}) {
        const auto& modes = pair == &lin->longitudinal ? lin->longitudinal_modes
                                                       : lin->lateral_modes;
        Eigen::EigenSolver<Eigen::MatrixXd> es(pair->a, false);
        ASSERT_EQ(static_cast<Eigen::Index>(modes.size()), es.eigenvalues().size());
        for (const auto& m : modes) {
            double best = 1e9;
            for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
                best = std::min(best, std::abs(es.eigenvalues()[i] - m.eigenvalue));
            }
            EXPECT_LT(best, 1e-6) << m.name;
        }
    }
}

}  // namespace
}  // namespace swarm::plant
