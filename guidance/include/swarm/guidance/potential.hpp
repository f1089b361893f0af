#pragma once
// Bounded bifurcating steering potential (Eq. 14) and Morse-like pairwise repulsion (Eq. 12),
// their gradients, the velocity field (Eq. 18, corrected: errata item 1) and the swarm energy.
//
// Notation: x_n = x - o is the position relative to the formation origin o (world frame, m);
// rho = |x_n|, d = rho - r, sigma = k . x_n.
//
//   U^S(x_n) = C_h [ sqrt(d^2 + 1) + sqrt(sigma^2 + 1) ] + mu C_e exp(-d^2 / L_e)        (14)
//   U^R_ij   = C_r exp(-|x_i - x_j| / L_r)                                              (12)
//   xdot_i   = -grad U^S(x_n,i) - sum_j grad_i U^R_ij + u_c                             (18)
//   E        = sum_i U^S(x_n,i) + sum_{i<j} U^R_ij          (Lyapunov: dE/dt = -sum |xdot_n|^2)
//
// The paper prints Eq. (18) with x_i in the exponential term; only x_n in every steering term is
// the gradient of U^S in the moving frame (errata item 1), so x_n is used throughout.

#include <Eigen/Core>
#include <span>

#include "swarm/guidance/params.hpp"

namespace swarm::guidance {

/// x / max(|x|, eps): the radial unit vector, defined (as 0) at the cone point (errata item 9).
[[nodiscard]] Eigen::Vector3d safe_unit(const Eigen::Vector3d& x) noexcept;

/// U^S of Eq. (14) at x_n (formation frame) [m^2/s].
[[nodiscard]] double steering_potential(const Eigen::Vector3d& xn, const PhaseParams& p) noexcept;

/// grad U^S at x_n [m/s]. The steering velocity is its negative.
[[nodiscard]] Eigen::Vector3d steering_gradient(const Eigen::Vector3d& xn,
                                                const PhaseParams& p) noexcept;

/// Pair repulsion potential C_r exp(-dist/L_r) at separation dist [m] -> [m^2/s].
[[nodiscard]] double pair_repulsion_potential(double dist, const PhaseParams& p) noexcept;

/// Repulsive velocity on agent i: -sum_j grad_i U^R_ij = sum_j (C_r/L_r) exp(-|x_ij|/L_r) x^_ij
/// over the given neighbour positions (world frame, m). A neighbour at exactly x_i contributes 0.
[[nodiscard]] Eigen::Vector3d repulsion_velocity(const Eigen::Vector3d& xi,
                                                 std::span<const Eigen::Vector3d> neighbours,
                                                 const PhaseParams& p) noexcept;

/// Desired world velocity of agent i (Eq. 18 corrected, including u_c) [m/s].
/// @param xi         own position, world frame [m]
/// @param origin     formation origin, world frame [m] (integral of u_c)
/// @param neighbours positions of the neighbours used for repulsion, world frame [m]
[[nodiscard]] Eigen::Vector3d velocity_field(const Eigen::Vector3d& xi,
                                             const Eigen::Vector3d& origin,
                                             std::span<const Eigen::Vector3d> neighbours,
                                             const PhaseParams& p) noexcept;

/// Total energy E = sum_i U^S(x_i - origin) + sum_{i<j} U^R_ij over all agents [m^2/s].
[[nodiscard]] double swarm_energy(std::span<const Eigen::Vector3d> positions,
                                  const Eigen::Vector3d& origin, const PhaseParams& p) noexcept;

}  // namespace swarm::guidance
