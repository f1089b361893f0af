// The 6-DOF vehicles under the servo controller: step tracking with zero steady-state error,
// saturation and anti-windup, frames (world x forward, y left, z up), factory registration.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "swarm/common/error.hpp"
#include "swarm/plant/factory.hpp"
#include "swarm/plant/six_dof.hpp"

namespace swarm::plant {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kDt = 0.02;

std::shared_ptr<const PlantDesign> design() {
    return cached_design(default_airframe_path(), 11.3);
}

VehicleState start() {
    VehicleState s;
    s.velocity = {11.3, 0.0, 0.0};
    return s;
}

template <class V>
void run(V& v, const GuidanceReferences& r, double seconds) {
    for (int i = 0; i < static_cast<int>(std::lround(seconds / kDt)); ++i) v.step_references(r, kDt);
}

template <class V>
void expect_tracks(const char* what, double du, double dtheta, double dpsi) {
    V v(design(), start());
    GuidanceReferences r{11.3 + du, dpsi, dtheta};
    run(v, r, 40.0);
    const Eigen::Vector4d y = v.outputs();  // u - u0, theta - theta0, v, psi (NED)
    EXPECT_NEAR(y[0], du, 1e-3) << what;
    EXPECT_NEAR(y[1], dtheta, 1e-4) << what;
    EXPECT_NEAR(y[2], 0.0, 1e-3) << what;
    EXPECT_NEAR(-y[3], dpsi, 1e-4) << what;  // world yaw = -psi_ned
    // Steady: one more second changes nothing.
    run(v, r, 1.0);
    EXPECT_NEAR((v.outputs() - y).norm(), 0.0, 1e-4) << what;
}

TEST(SixDof, LinearTracksStepsWithZeroSteadyStateError) {
    expect_tracks<Linear6Dof>("u step", 1.0, 0.0, 0.0);
    expect_tracks<Linear6Dof>("theta step", 0.0, 3 * kDeg, 0.0);
    expect_tracks<Linear6Dof>("psi step", 0.0, 0.0, 20 * kDeg);
}

TEST(SixDof, NonlinearTracksStepsWithZeroSteadyStateError) {
    expect_tracks<Nonlinear6Dof>("u step", 1.0, 0.0, 0.0);
    expect_tracks<Nonlinear6Dof>("theta step", 0.0, 3 * kDeg, 0.0);
    expect_tracks<Nonlinear6Dof>("psi step", 0.0, 0.0, 20 * kDeg);
}

TEST(SixDof, LinearAndNonlinearAgreeOnSmallSteps) {
    Linear6Dof lin(design(), start());
    Nonlinear6Dof non(design(), start());
    const GuidanceReferences r{11.5, 2 * kDeg, 0.5 * kDeg};
    double worst = 0.0;
    for (int i = 0; i < 500; ++i) {
        lin.step_references(r, kDt);
        non.step_references(r, kDt);
        worst = std::max(worst, (lin.state().position - non.state().position).norm());
    }
    EXPECT_LT(worst, 0.05);  // metres after 10 s of flight
}

TEST(SixDof, TrimIsAnEquilibriumOfBothVehicles) {
    for (const char* model : {"linear6dof", "nonlinear6dof"}) {
        auto v = make_vehicle({model, "", 11.3}, start());
        for (int i = 0; i < 250; ++i) {
            v->step([](const Eigen::Vector3d&, double) { return Eigen::Vector3d(11.3, 0, 0); },
                    kDt);
        }
        const VehicleState s = v->state();
        EXPECT_NEAR(s.position.x(), 11.3 * 5.0, 1e-6) << model;
        EXPECT_NEAR(s.position.y(), 0.0, 1e-6) << model;
        EXPECT_NEAR(s.position.z(), 0.0, 1e-6) << model;
        EXPECT_NEAR((s.velocity - Eigen::Vector3d(11.3, 0, 0)).norm(), 0.0, 1e-6) << model;
    }
}

TEST(SixDof, WorldFrameIsXForwardYLeftZUp) {
    // A desired velocity to the left and upwards: both models fly left (+y) and climb (+z),
    // yaw and pitch positive in the world convention.
    const Eigen::Vector3d want(11.0, 2.0, 1.0);
    for (const char* model : {"linear6dof", "nonlinear6dof"}) {
        auto v = make_vehicle({model, "", 11.3}, start());
        for (int i = 0; i < 1500; ++i) {
            v->step([&](const Eigen::Vector3d&, double) { return want; }, kDt);
        }
        const VehicleState s = v->state();
        EXPECT_GT(s.position.y(), 0.0) << model;
        EXPECT_GT(s.position.z(), 0.0) << model;
        EXPECT_NEAR(s.euler.z(), std::atan2(2.0, 11.0), 1e-3) << model;
        // In the steady climb the flight path is the commanded one.
        EXPECT_NEAR(s.velocity.normalized().dot(want.normalized()), 1.0, 2e-3) << model;
        EXPECT_NEAR(s.velocity.norm(), want.norm(), 0.1) << model;
    }
}

// A 20 deg climb for 20 s needs about 5 N more thrust than the +1.5 N available: the thrust
// saturates and the speed cannot be held; then level flight is commanded again for 30 s.
struct WindupRun {
    double max_integrator = 0.0;     // |integral of the u error| [m]
    double recovery_error = 0.0;     // max |u - u_d| over the last 20 s [m/s]
    double final_error = 0.0;        // |u - u_d| at the end [m/s]
    EffectorVector max_deviation = EffectorVector::Zero();
    double sat_frac = 0.0;
};

WindupRun windup_run(bool anti_windup) {
    Linear6Dof v(design(), start());
    v.set_anti_windup(anti_windup);
    WindupRun out;
    const auto& trim = design()->trim;
    for (int i = 0; i < 2500; ++i) {
        const bool climb = i < 1000;
        v.step_references({11.3, 0.0, climb ? 20 * kDeg : 0.0}, kDt);
        out.max_integrator = std::max(out.max_integrator, std::abs(v.integrators()[0]));
        out.max_deviation =
            out.max_deviation.cwiseMax((v.effectors() - trim.command).cwiseAbs());
        if (i >= 1500) out.recovery_error = std::max(out.recovery_error, std::abs(v.outputs()[0]));
    }
    out.final_error = std::abs(v.outputs()[0]);
    for (const auto& [name, value] : v.statistics()) {
        if (name == "sat_frac_thrust [-]") out.sat_frac = value;
    }
    return out;
}

TEST(SixDof, SaturationKeepsEffectorsWithinLimitsAndAntiWindupBoundsTheIntegrator) {
    const auto& af = design()->airframe;
    const auto& trim = design()->trim;
    const WindupRun with = windup_run(true);
    const WindupRun without = windup_run(false);
    std::printf("anti-windup on: max|xi_u| %.3f, recovery err %.4f, final %.2e, sat %.3f\n",
                with.max_integrator, with.recovery_error, with.final_error, with.sat_frac);
    std::printf("anti-windup off: max|xi_u| %.3f, recovery err %.4f, final %.2e, sat %.3f\n",
                without.max_integrator, without.recovery_error, without.final_error,
                without.sat_frac);
    EXPECT_GT(with.sat_frac, 0.2);  // the manoeuvre does saturate the thrust
    for (const auto* r : {&with, &without}) {
        EXPECT_LE(r->max_deviation[kThrust], af.actuators[kThrust].limit + 1e-9);
        EXPECT_LE(std::abs(trim.elevator) + r->max_deviation[kElevator],
                  af.actuators[kElevator].limit + 1e-6);
    }
    // Conditional integration keeps the integral state bounded and recovers faster.
    EXPECT_LT(with.max_integrator, 0.5 * without.max_integrator);
    EXPECT_LT(with.recovery_error, without.recovery_error);
    EXPECT_LT(with.final_error, 1e-2);
}

TEST(SixDof, TelemetryAndStatisticsAreNamedAndSized) {
    auto v = make_vehicle({"nonlinear6dof", "", 11.3}, start());
    v->step([](const Eigen::Vector3d&, double) { return Eigen::Vector3d(12, 1, 0); }, kDt);
    std::vector<double> values;
    v->telemetry(values);
    EXPECT_EQ(values.size(), v->telemetry_names().size());
    for (const auto& n : v->telemetry_names()) EXPECT_NE(n.find('['), std::string::npos) << n;
    const auto stats = v->statistics();
    EXPECT_FALSE(stats.empty());
    auto clone = v->clone();
    EXPECT_EQ(clone->model_name(), "nonlinear6dof");
    EXPECT_EQ(clone->state().position, v->state().position);
}

TEST(SixDof, FactoryRejectsUnknownModelAndBadAirframe) {
    EXPECT_THROW((void)make_vehicle({"glider", "", 11.3}, start()), ConfigError);
    EXPECT_THROW((void)make_vehicle({"linear6dof", "/nonexistent.yaml", 11.3}, start()),
                 ConfigError);
}

TEST(SixDof, WrapAngle) {
    EXPECT_NEAR(wrap_angle(3 * std::numbers::pi / 2), -std::numbers::pi / 2, 1e-12);
    EXPECT_NEAR(wrap_angle(-3 * std::numbers::pi / 2), std::numbers::pi / 2, 1e-12);
    EXPECT_NEAR(wrap_angle(0.3), 0.3, 0.0);
}

}  // namespace
}  // namespace swarm::plant
