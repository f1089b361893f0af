#pragma once
// Analysis of one phase's potentials: radial equilibria and their stability, the pitchfork's
// critical parameters, velocity bounds (Eqs. 9, 11, 13, 32-34) next to their numerical values,
// and the radius of a uniform N-agent ring. Pure functions of PhaseParams; no printing.
//
// Radial profile in the ring plane (sigma = 0), with d = |x_n| - r:
//   U(d)   = C_h sqrt(d^2 + 1) + mu C_e exp(-d^2 / L_e)                       (Eq. 14 at sigma=0)
//   U'(d)  = d [ C_h / sqrt(d^2 + 1) - 2 mu (C_e / L_e) exp(-d^2 / L_e) ]
//   U''(d) = C_h (d^2 + 1)^(-3/2) - 2 mu (C_e / L_e) exp(-d^2 / L_e) (1 - 2 d^2 / L_e)
// Equilibria: d = 0 and the roots of C_h / sqrt(d^2 + 1) = 2 mu (C_e / L_e) exp(-d^2 / L_e)
// (errata item 2), kept where |x_n| = r + d >= 0; stable where U''(d) > 0.
//
// With s = d^2 the non-zero roots solve F(s) = s / L_e - ln(1 + s) / 2 + ln(mu_c / mu) = 0,
// mu_c = C_h L_e / (2 C_e). F is convex, so there are at most two roots:
// - L_e <= 2 (supercritical pitchfork): F increases; one root iff mu > mu_c.
// - L_e > 2 (subcritical, errata item 3): F has its minimum at s* = L_e / 2 - 1; roots exist for
//   mu >= mu_sn = mu_c sqrt(2 / L_e) exp(1/2 - 1/L_e). For mu_sn < mu < mu_c the d = 0 ring and
//   the double ring are both stable (hysteresis), separated by an unstable pair of rings.

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "swarm/guidance/params.hpp"

namespace swarm::guidance {

/// One radial equilibrium of the single-agent profile in the ring plane.
struct RadialEquilibrium {
    double d = 0;          ///< offset from r [m]
    double radius = 0;     ///< |x_n| = r + d [m]
    double curvature = 0;  ///< U''(d) [1/s]
    bool stable = false;   ///< curvature > 0
};

/// dU/d(rho) along the ring plane at offset d [m/s] (positive pulls inward).
[[nodiscard]] double radial_gradient(double d, const PhaseParams& p) noexcept;

/// d^2U/d(rho)^2 at offset d [1/s].
[[nodiscard]] double radial_curvature(double d, const PhaseParams& p) noexcept;

/// All radial equilibria with |x_n| >= 0, sorted by radius (d = 0 always included).
[[nodiscard]] std::vector<RadialEquilibrium> radial_equilibria(const PhaseParams& p);

/// Radii of the stable equilibria, ascending [m].
[[nodiscard]] std::vector<double> stable_radii(const PhaseParams& p);

enum class Regime {
    kSingleRing,  ///< only d = 0 is stable
    kHysteresis,  ///< d = 0 and a non-zero pair are stable (subcritical, mu_sn < mu < mu_c)
    kDoubleRing,  ///< d = 0 unstable, a non-zero pair stable
};

/// Pitchfork classification of the phase (errata item 3).
struct Bifurcation {
    double mu_c = 0;      ///< C_h L_e / (2 C_e): d = 0 loses stability for mu > mu_c [-]
    bool subcritical = false;  ///< L_e > 2 [m^2]
    double mu_sn = std::numeric_limits<double>::quiet_NaN();  ///< saddle-node (subcritical)
    double d_sn = std::numeric_limits<double>::quiet_NaN();   ///< |d| at the saddle-node [m]
    Regime regime = Regime::kSingleRing;  ///< at the phase's mu
};

[[nodiscard]] Bifurcation classify_bifurcation(const PhaseParams& p);

/// Operating limits the bounds of Section IV-C are checked against.
struct BoundLimits {
    double max_speed_dev = 3.8;  ///< |xdot_d|max = V_max - V_trim [m/s] (Table 2: 15.1 - 11.3)
    double min_separation = 2.0; ///< |x_ij|min [m]
};

/// Analytic bounds next to their numerical counterparts.
struct Bounds {
    double eq9_hyperbolic = 0;      ///< Eq. (9): C_h [m/s]
    double eq11_exponential = 0;    ///< Eq. (11) with |mu|: sqrt(2)|mu|exp(-1/2)C_e/sqrt(L_e)
    double radial_numeric = 0;      ///< sup_d |U'(d)| over |x_n| >= 0 (in-plane profile) [m/s]
    double eq32_analytic = 0;       ///< Eq. (32): 2 C_h [m/s] (assumes |k| = 1)
    double eq32_limit = 0;          ///< limit along the k axis: C_h (1 + |k|) [m/s]
    double eq32_numeric = 0;        ///< sup_x |grad U^S| (grid search, >= eq32_limit) [m/s]
    Eigen::Vector3d eq32_argmax = Eigen::Vector3d::Zero();  ///< where the grid max is [m]
    bool eq32_holds = true;         ///< eq32_numeric <= eq32_analytic (+1e-9)
    double eq13_pair = 0;           ///< Eq. (13): C_r/L_r exp(-|x_ij|min/L_r) [m/s]
    double eq33_allowed = 0;        ///< Eq. (33): |xdot_d|max - 2 C_h [m/s]
    double eq34_c_r = 0;            ///< Eq. (34): C_r that meets Eq. (33) [m^2/s]
    double total_analytic = 0;      ///< 2 C_h + eq13_pair [m/s]
    double total_numeric = 0;       ///< eq32_numeric + eq13_pair [m/s]
    double repulsion_planar3 = 0;   ///< 3 neighbours at |x_ij|min, 60 deg apart in a plane [m/s]
    double repulsion_cap6 = 0;      ///< 6 neighbours at |x_ij|min, pole + 5 at 60 deg [m/s]
};

[[nodiscard]] Bounds compute_bounds(const PhaseParams& p, const BoundLimits& limits);

/// Outward radial repulsion speed on each agent of a uniform ring of n agents at radius R [m/s]:
/// sum_{j=1}^{n-1} (C_r/L_r) exp(-2R sin(pi j/n)/L_r) sin(pi j/n).
[[nodiscard]] double ring_repulsion(double radius, std::size_t n, const PhaseParams& p) noexcept;

/// Radius of a uniform ring of n agents in the plane sigma = 0 where the steering pull balances
/// the repulsion (errata item 7): U'(R - r) = ring_repulsion(R). Searches outward from the
/// stable equilibrium at offset d0 (default the d = 0 ring) [m]. NaN if no balance exists
/// (repulsion stronger than the steering can hold).
[[nodiscard]] double uniform_ring_radius(const PhaseParams& p, std::size_t n, double d0 = 0.0);

/// Mean radial repulsion speed on an agent at radius ra from n_b agents spread uniformly over a
/// coplanar concentric circle of radius rb (phase-averaged; positive = outward) [m/s].
[[nodiscard]] double ring_on_ring_repulsion(double ra, double rb, std::size_t n_b,
                                            const PhaseParams& p) noexcept;

/// Radii of several coplanar concentric uniform rings (a double ring): ring m holds counts[m]
/// agents and starts from the stable equilibrium at offset d0[m]. Each ring balances U'(R - r)
/// against its own ring_repulsion plus the phase-averaged repulsion of the other rings; solved by
/// fixed-point iteration over the rings [m]. NaN entries where no balance exists.
[[nodiscard]] std::vector<double> concentric_ring_radii(const PhaseParams& p,
                                                        std::span<const std::size_t> counts,
                                                        std::span<const double> d0);

/// Everything `swarm check` reports for one phase, plus human-readable warnings (no printing).
struct PhaseAnalysis {
    std::vector<RadialEquilibrium> equilibria;  ///< radial equilibria, ascending radius
    Bifurcation bifurcation;
    Bounds bounds;
    double ring_radius = 0;  ///< uniform n-agent ring at the d = 0 equilibrium [m] (NaN: none)
    std::vector<std::string> warnings;  ///< violated bounds and regime notes, one line each
};

/// Runs the whole analysis of one phase for n_agents agents against the given limits.
[[nodiscard]] PhaseAnalysis analyse_phase(const PhaseParams& p, std::size_t n_agents,
                                          const BoundLimits& limits);

}  // namespace swarm::guidance
