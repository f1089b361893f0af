#pragma once
// Numerical trim for straight and level flight, numerical linearisation about it, and the
// longitudinal / lateral state-space models in the structure of the paper's Eqs. (22)-(23)
// (deviation states from trim, first-order actuator lag states appended), with their modes.

#include <Eigen/Core>
#include <complex>
#include <string>
#include <vector>

#include "swarm/plant/aircraft.hpp"

namespace swarm::plant {

/// Straight and level trim at airspeed V (wings level, beta = 0, heading psi = 0 NED).
struct Trim {
    double speed = 0.0;       ///< V [m/s]
    double alpha = 0.0;       ///< angle of attack = pitch theta_0 [rad]
    double elevator = 0.0;    ///< delta_e0 [rad]
    double thrust = 0.0;      ///< T_0 [N]
    double u0 = 0.0;          ///< body forward velocity V cos(alpha) [m/s]
    double w0 = 0.0;          ///< body vertical velocity V sin(alpha) [m/s]
    double cl = 0.0;          ///< lift coefficient [-]
    double cd = 0.0;          ///< drag coefficient [-]
    double residual = 0.0;    ///< |xdot| over the dynamic states at the solution [SI]
    int iterations = 0;       ///< Newton iterations used
    AircraftState state;      ///< full trimmed state (position 0, psi 0)
    EffectorVector command;   ///< trimmed commands (= actuator states)
};

/// Solves udot = wdot = qdot = 0 for (alpha, delta_e, T) by Newton's method with a numerical
/// Jacobian. Throws swarm::ConfigError if no trim exists within the limits (names the reason).
[[nodiscard]] Trim trim_level_flight(const Airframe& af, double speed);

/// A continuous linear time-invariant model xdot = A x + B u (deviations from trim).
struct LinearModel {
    Eigen::MatrixXd a;
    Eigen::MatrixXd b;
    std::vector<std::string> states;  ///< names
    std::vector<std::string> state_units;
    std::vector<std::string> inputs;
    std::vector<std::string> input_units;
};

/// A mode of a linear model (one entry per eigenvalue; complex pairs appear twice).
struct Mode {
    std::string name;                 ///< "short period", "phugoid", "roll subsidence", ...
    std::complex<double> eigenvalue;  ///< [1/s]
    double damping = 0.0;             ///< zeta = -re / |lambda| [-] (1 for real stable poles)
    double frequency = 0.0;           ///< natural frequency |lambda| [rad/s]
};

struct Linearisation {
    Eigen::MatrixXd a_full;           ///< d f / d x at trim, 16 x 16
    Eigen::MatrixXd b_full;           ///< d f / d command at trim, 16 x 4
    double step = 0.0;                ///< relative central-difference step used
    double step_check = 0.0;          ///< max |J(h) - J(h/4)| / (1 + |J|) over entries [-]
    double coupling = 0.0;            ///< max |entry| of the long/lat cross blocks [SI]
    LinearModel longitudinal;         ///< Eq. (22): u, w, q, theta, delta_e, delta_t
    LinearModel lateral;              ///< Eq. (23): v, p, r, phi, psi, delta_a, delta_r
    std::vector<Mode> longitudinal_modes;
    std::vector<Mode> lateral_modes;
};

/// Central-difference Jacobians about the trim with relative step `step` (checked against
/// step/4), split into the longitudinal and lateral models, and the modes identified.
[[nodiscard]] Linearisation linearise(const Airframe& af, const Trim& trim, double step = 1e-5);

/// Indices of the longitudinal states in AircraftState and of its inputs in EffectorVector.
inline constexpr int kLongStates[6] = {kU, kW, kQ, kTheta, kDe, kT};
inline constexpr int kLongInputs[2] = {kElevator, kThrust};
inline constexpr int kLatStates[7] = {kV, kP, kR, kPhi, kPsi, kDa, kDr};
inline constexpr int kLatInputs[2] = {kAileron, kRudder};

/// Modes of a longitudinal model (short period, phugoid, actuator lags) or of a lateral model
/// (roll subsidence, Dutch roll, spiral, heading, actuator lags).
[[nodiscard]] std::vector<Mode> identify_longitudinal_modes(const LinearModel& m);
[[nodiscard]] std::vector<Mode> identify_lateral_modes(const LinearModel& m);

}  // namespace swarm::plant
