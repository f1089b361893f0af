#pragma once
// The ONE place where the project's world frame meets the aircraft's axes.
//
// World frame W (every topic, file and guidance quantity): x forward along the formation's
// travel, y left, z up; Euler angles roll, pitch (nose up +), yaw (from +x towards +y).
// Aircraft frames: NED earth axes N (north = world x, east = -world y, down = -world z) and
// body FRD axes, with ZYX Euler angles (phi, theta, psi) from NED to body.
//
// The map is the rotation by pi about world x, T = diag(1, -1, -1) (T = T^-1):
//   vector:  v_ned = T v_world
//   Euler:   (roll, pitch, yaw)_world = (phi, theta, -psi)_ned
// (T Rz(psi) Ry(theta) Rx(phi) T = Rz(-psi) Ry(-theta) Rx(phi) on FLU body axes, and a nose-up
// pitch is a negative rotation about the left-pointing y axis.) Body rates stay in FRD.

#include <Eigen/Core>

namespace swarm::plant::frames {

/// World vector (position, velocity) -> NED components.
[[nodiscard]] inline Eigen::Vector3d world_to_ned(const Eigen::Vector3d& w) noexcept {
    return {w.x(), -w.y(), -w.z()};
}

/// NED vector -> world components.
[[nodiscard]] inline Eigen::Vector3d ned_to_world(const Eigen::Vector3d& n) noexcept {
    return {n.x(), -n.y(), -n.z()};
}

/// NED Euler (phi, theta, psi) [rad] -> world (roll, pitch, yaw) [rad].
[[nodiscard]] inline Eigen::Vector3d euler_ned_to_world(const Eigen::Vector3d& e) noexcept {
    return {e.x(), e.y(), -e.z()};
}

/// World heading [rad] (from +x towards +y) -> NED psi [rad] (from north towards east).
[[nodiscard]] inline double heading_world_to_ned(double yaw_world) noexcept { return -yaw_world; }

}  // namespace swarm::plant::frames
