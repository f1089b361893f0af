#pragma once
// Parameters of one formation phase (paper Tables 1 and 2).

#include <Eigen/Core>

namespace swarm::guidance {

/// Free parameters of the steering and repulsive potentials for one phase.
///
/// Frames: the formation frame has the world axes (x forward along the formation's travel, y left,
/// z up) and its origin moves with the formation centre at u_c = (u_x, 0, 0). Potentials are
/// written in units where velocity = -grad U has m/s; so U has m^2/s.
struct PhaseParams {
    double mu = 0.0;    ///< bifurcation parameter [-]
    double r = 8.0;     ///< ring/sphere radius [m]
    double c_r = 10.0;  ///< repulsion amplitude C_r [m^2/s] (Eq. 12)
    double l_r = 1.8;   ///< repulsion length scale L_r [m] (Eq. 12)
    double c_h = 1.0;   ///< hyperbolic steering amplitude C_h [m/s] (Eq. 14)
    double c_e = 5.0;   ///< exponential steering amplitude C_e [m^2/s] (Eq. 14)
    double l_e = 9.0;   ///< exponential length scale L_e [m^2] (Eq. 14: exp(-(|x|-r)^2/L_e))
    Eigen::Vector3d k{0.0, 0.0, 1.0};  ///< formation vector k = (a, b, c) [-] (Eq. 17)
    double u_x = 0.0;                  ///< formation speed along world x [m/s] (u_c = (u_x, 0, 0))
};

/// Numerical guard for unit vectors at the cone point |x| -> 0 (errata item 9) [m].
inline constexpr double kUnitVectorEps = 1e-9;

}  // namespace swarm::guidance
