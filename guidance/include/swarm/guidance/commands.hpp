#pragma once
// Guidance commands from a desired velocity (Eqs. 19-21).
//
// Input: the desired velocity v in the world frame (x forward along the formation's travel,
// y left, z up) [m/s], e.g. the output of velocity_field (Eq. 18, including u_c).
//   u_d     = |v|                                  (Eq. 19)
//   psi_d   = atan2(v_y, v_x)                      (Eq. 20, four-quadrant)
//   theta_d = atan2(v_z, hypot(v_x, v_y))          (flight-path form of Eq. 21)
// The paper prints theta_d = arctan(v_z / v_x). That is singular at v_x = 0, takes the wrong
// branch for v_x < 0, and overstates the climb angle whenever the velocity has a lateral
// component; with v_z measured against the horizontal speed, theta_d is the flight-path angle of
// v, in [-pi/2, pi/2], and equals the printed form when v_y = 0 and v_x > 0.
// Signs in the z-up world frame: theta_d > 0 climbs (v_z > 0); psi_d > 0 turns left (towards +y)
// from the x axis, counter-clockwise seen from above. Aircraft models with z-down body axes
// (NED: psi clockwise from north, theta nose-up positive) convert at their own boundary:
// psi_NED = -psi_d measured from the world x axis, theta_NED = theta_d.
// For v = 0 both angles are 0 (atan2(0, 0) = 0).

#include <Eigen/Core>

namespace swarm::guidance {

struct GuidanceCommand {
    double u_d = 0;      ///< desired speed [m/s] (Eq. 19)
    double psi_d = 0;    ///< desired heading, world frame, +z rotation from +x [rad] in (-pi, pi]
    double theta_d = 0;  ///< desired flight-path (pitch) angle, > 0 climbs [rad] in [-pi/2, pi/2]
};

/// Commands from a desired world-frame velocity [m/s].
[[nodiscard]] GuidanceCommand guidance_command(const Eigen::Vector3d& v_world) noexcept;

/// Inverse: the world-frame velocity [m/s] of a command (for tests and plant set-points).
[[nodiscard]] Eigen::Vector3d command_velocity(const GuidanceCommand& c) noexcept;

}  // namespace swarm::guidance
