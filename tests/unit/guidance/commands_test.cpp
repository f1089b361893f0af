#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "swarm/guidance/commands.hpp"

namespace {

using Eigen::Vector3d;
using swarm::guidance::command_velocity;
using swarm::guidance::guidance_command;
constexpr double kPi = std::numbers::pi;

TEST(GuidanceCommand, ReducesToPrintedEquationsInForwardFlight) {
    // v_y = 0, v_x > 0: Eq. (21) arctan(v_z / v_x); v_z = 0: Eq. (20) arctan(v_y / v_x).
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> fwd(0.1, 20.0), side(-10.0, 10.0);
    for (int n = 0; n < 200; ++n) {
        const double vx = fwd(rng), vy = side(rng), vz = side(rng);
        EXPECT_NEAR(guidance_command({vx, 0.0, vz}).theta_d, std::atan(vz / vx), 1e-12);
        EXPECT_NEAR(guidance_command({vx, vy, 0.0}).psi_d, std::atan(vy / vx), 1e-12);
        EXPECT_NEAR(guidance_command({vx, vy, vz}).u_d, std::sqrt(vx * vx + vy * vy + vz * vz),
                    1e-12);
    }
}

TEST(GuidanceCommand, FrameSignsAndQuadrants) {
    EXPECT_GT(guidance_command({11.3, 0, 1}).theta_d, 0.0);   // z up: climbing
    EXPECT_LT(guidance_command({11.3, 0, -1}).theta_d, 0.0);  // descending
    EXPECT_NEAR(guidance_command({0, 1, 0}).psi_d, kPi / 2, 1e-15);   // +y is left
    EXPECT_NEAR(guidance_command({0, -1, 0}).psi_d, -kPi / 2, 1e-15);
    EXPECT_NEAR(guidance_command({-1, 0, 0}).psi_d, kPi, 1e-15);      // flying backwards
    EXPECT_NEAR(guidance_command({-1, 0, 1}).theta_d, kPi / 4, 1e-15); // not -pi/4 (printed)
    EXPECT_NEAR(guidance_command({0, 0, 2}).theta_d, kPi / 2, 1e-15);  // v_x = 0: no singularity
    const auto zero = guidance_command(Vector3d::Zero());
    EXPECT_EQ(zero.u_d, 0.0);
    EXPECT_EQ(zero.psi_d, 0.0);
    EXPECT_EQ(zero.theta_d, 0.0);
}

TEST(GuidanceCommand, RoundTripsThroughCommandVelocity) {
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<double> u(-15.0, 15.0);
    for (int n = 0; n < 1000; ++n) {
        const Vector3d v(u(rng), u(rng), u(rng));
        const auto c = guidance_command(v);
        EXPECT_GE(c.theta_d, -kPi / 2);
        EXPECT_LE(c.theta_d, kPi / 2);
        EXPECT_LT((command_velocity(c) - v).norm(), 1e-12 * std::max(1.0, v.norm()));
    }
}

}  // namespace
