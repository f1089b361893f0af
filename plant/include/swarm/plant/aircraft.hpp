#pragma once
// Nonlinear 6-DOF rigid-body model of a fixed-wing UAV in body FRD / NED axes (flat Earth,
// constant density, no wind). World-frame conversion lives in frames.hpp only.
//
// State x (16):  p_ned (3) [m], (u, v, w) body [m/s], (phi, theta, psi) [rad], (p, q, r) [rad/s],
//                actuator states (delta_e, delta_a, delta_r) [rad] absolute, T [N] absolute.
// Input  (4):    commanded (delta_e, delta_a, delta_r) [rad] and thrust T_cmd [N], absolute.
//
//   m (udot + q w - r v) = X - m g sin(theta)                         (force equations)
//   m (vdot + r u - p w) = Y + m g cos(theta) sin(phi)
//   m (wdot + p v - q u) = Z + m g cos(theta) cos(phi)
//   J omegadot = M_aero + r_T x F_T - omega x J omega                  (moment equations)
//   Euler kinematics (ZYX), p_ned_dot = C_nb(phi, theta, psi) (u, v, w)  (navigation)
//   delta_dot = bandwidth (delta_cmd - delta)                         (actuator lags)
//
// Aerodynamics (coefficient table of the airframe file), with V = |(u,v,w)|,
// alpha = atan2(w, u), beta = asin(v / V), qbar = rho V^2 / 2:
//   CL = CL0 + CLa alpha + CLad alphadot c/2V + CLq q c/2V + CLde de,  CD = CD0 + k (CL - CLm)^2
//   CY, Cl, Cm, Cn linear in beta, alpha, rates and surfaces.
// Lift acts perpendicular to the velocity in the body x-z plane, drag against the velocity, side
// force along body y; thrust along body x, its line thrust_offset_z below the CG. The implicit
// alpha-dot term is solved exactly (the accelerations are affine in alpha-dot).

#include <Eigen/Core>

#include "swarm/plant/airframe.hpp"

namespace swarm::plant {

inline constexpr int kNumAircraftStates = 16;
using AircraftState = Eigen::Matrix<double, kNumAircraftStates, 1>;
using EffectorVector = Eigen::Matrix<double, kNumEffectors, 1>;

/// Indices into AircraftState.
enum AircraftIndex : int {
    kPn = 0, kPe = 1, kPd = 2,
    kU = 3, kV = 4, kW = 5,
    kPhi = 6, kTheta = 7, kPsi = 8,
    kP = 9, kQ = 10, kR = 11,
    kDe = 12, kDa = 13, kDr = 14, kT = 15,
};

/// Aerodynamic angles and loads at a state (for telemetry and tests).
struct AirData {
    double airspeed = 0.0;   ///< V [m/s]
    double alpha = 0.0;      ///< angle of attack [rad]
    double beta = 0.0;       ///< sideslip [rad]
    double alphadot = 0.0;   ///< [rad/s]
    double cl = 0.0;         ///< lift coefficient [-]
    double cd = 0.0;         ///< drag coefficient [-]
};

/// Direction cosine matrix body FRD -> NED, Rz(psi) Ry(theta) Rx(phi), from (phi, theta, psi).
[[nodiscard]] Eigen::Matrix3d body_to_ned(const Eigen::Vector3d& euler) noexcept;

/// xdot = f(x, command). No saturation here (see saturate_command); never throws.
[[nodiscard]] AircraftState aircraft_derivatives(const Airframe& af, const AircraftState& x,
                                                 const EffectorVector& command,
                                                 AirData* air = nullptr) noexcept;

/// Clips absolute commands to the actuator limits (surfaces |delta| <= limit, thrust within
/// T_trim +/- limit and >= 0). Returns a bit mask of the effectors that were clipped.
unsigned saturate_command(const Airframe& af, double thrust_trim, EffectorVector& command) noexcept;

}  // namespace swarm::plant
