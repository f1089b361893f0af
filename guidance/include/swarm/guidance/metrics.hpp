#pragma once
// Run metrics computed from recorded trajectories (in-process or distributed runs alike).
//
// Conventions
// - Frames are in the world frame (x forward along the formation's travel, y left, z up). The
//   formation frame is the world frame shifted by Frame::origin: x_n = x - origin.
// - A frame belongs to the phase window [t_start, t_end); the last window also takes frames at
//   t == t_end. "At phase end" means the last frame of the window.
// - u_c = (u_x, 0, 0) of the phase; speed deviation is |v - u_c| (velocity in the moving frame).
// - sigma_i = k . x_n,i (Eq. 16, k as given, not normalised); rho_i = |x_n,i|.
//
// Expected radii (the pattern an analysis predicts for a phase, see analysis.hpp)
// - E = the stable single-agent radial equilibria of Eq. (14) (analysis.hpp, radial_equilibria):
//   rho = r + d with d = 0 and/or the non-zero roots of
//   C_h / sqrt(d^2 + 1) = 2 mu (C_e / L_e) exp(-d^2 / L_e).
// - k = 0 (a sphere): the expected radii are E; the outward repulsion shift on a sphere is not
//   modelled, so radius_tol must absorb it.
// - k != 0: repulsion moves every ring outward of (and a double ring's rings apart from) the
//   single-agent radii (errata item 7), by up to ~0.4 m for Table 1. Each agent at phase end is
//   assigned to the nearest radius of E; the occupied radii with their counts n_m are turned into
//   uniform coplanar concentric rings whose radii balance the steering pull against the
//   repulsion of their own ring and the phase-averaged repulsion of the other rings
//   (analysis.hpp, concentric_ring_radii; for one occupied radius, uniform_ring_radius).
//   These balanced radii are the expected radii. A single ring (E = {r}) thus expects the N-ring
//   force-balance radius; a double ring expects the two balanced radii for the counts it formed.
//
// Convergence (errata item 8: check the pattern, not only the velocity). A frame "holds" when
//   (a) every agent has |sigma_i| <= sigma_tol (skipped when k = 0),
//   (b) every agent's rho_i lies within radius_tol of one of the expected radii, and
//   (c) every agent has |v_i - u_c| <= speed_tol.
// t_converge is the time of the first frame of the phase from which every later frame of the
// phase holds; converged = (the last frame holds). NaN when not converged.
//
// Default tolerances and why (override per run; report them with the results):
// - radius_tol 0.5 m: the concentric-ring balance predicts the rings of RK4 point-mass runs of
//   Tables 1 and 2 to within 0.2 m (tests/unit/guidance/formation_sim_test.cpp); 0.5 m leaves room
//   for non-uniform rings and is still far below the ring spacing (>= 3.4 m for both tables).
// - sigma_tol 0.25 m: a ring that left its plane (or has not yet switched planes) has |sigma| of
//   metres; a settled ring has |sigma| << 1 mm.
// - speed_tol 0.1 m/s: the slowest settling mode (tangential spacing of a ring, driven by the
//   weak repulsion between agents several L_r apart) still moves at ~0.05-0.1 m/s 100 s into
//   Table 2's phase A; 0.1 m/s is 1 % of Table 2's u_x and 10 % of Table 1's.
// - ring_gap 0.75 m: larger than the radial spread of a settled ring (< 0.2 m in those runs) and
//   smaller than the gap between the two rings of a double ring.
//
// Rings: the radii rho_i at phase end are sorted and split into clusters wherever two successive
// radii differ by more than ring_gap. Each cluster is a ring with its mean radius, its count and
// the normal of the best-fit plane through the formation origin (smallest eigenvector of
// sum x_n x_n^T over the cluster), signed so that normal . k >= 0 (or, for k = 0, its largest
// component is positive).
//
// SwarmLab-style metrics (Soria, Schiano, Floreano 2020), at phase end, N agents:
// - order        = 1/(N(N-1)) sum_{i != j} v_i . v_j / (|v_i| |v_j|)   (world velocities; agents
//                  with |v| == 0 are skipped), in [-1, 1];
// - safety       = 1 - (#ordered pairs i != j with |x_ij| < safety_distance) / (N(N-1)), in [0,1];
// - union_       = 1 - (N_cc - 1)/(N - 1), N_cc = connected components of the sensing graph;
// - connectivity = lambda_2 of the Laplacian L = D - A of the sensing graph (A_ij = 1 when
//                  |x_ij| <= sensing_radius), the algebraic connectivity (0 when disconnected).
// For N < 2 order = safety = union_ = 1 and connectivity = 0. connectivity is NaN above 1500
// agents (dense eigenproblem skipped). Separations use the KD-tree (neighbours.hpp).

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "swarm/guidance/params.hpp"

namespace swarm::guidance {

/// All agents at one instant (same order in every vector).
struct Frame {
    double t = 0;                                      ///< simulation time [s]
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< formation origin, world frame [m]
    std::vector<std::uint32_t> ids;                    ///< agent ids
    std::vector<Eigen::Vector3d> position;             ///< world frame [m]
    std::vector<Eigen::Vector3d> velocity;             ///< world frame [m/s]
};

/// One phase of the schedule: parameters active for t in [t_start, t_end).
struct PhaseWindow {
    std::string name;     ///< phase name (e.g. "A")
    double t_start = 0;   ///< [s]
    double t_end = 0;     ///< [s]
    PhaseParams params;   ///< parameters of the phase
};

/// Tolerances of the metrics (see the header comment for how they are used).
struct MetricsOptions {
    double radius_tol = 0.5;   ///< [m] |rho_i - expected radius| for "on a ring"
    double sigma_tol = 0.25;   ///< [m] |sigma_i| for "in the ring plane"
    double speed_tol = 0.1;    ///< [m/s] |v_i - u_c| for "at rest in the moving frame"
    double sensing_radius = std::numeric_limits<double>::infinity();  ///< [m] sensing graph
    double safety_distance = 1.0;  ///< [m] separation below which a pair is a violation
    double settle_after = 1.0;     ///< [s] min_separation_after ignores t < t0 + settle_after
    double ring_gap = 0.75;        ///< [m] radius gap that separates two rings
};

/// A ring found at phase end.
struct Ring {
    double radius = 0;   ///< mean |x_n| of the ring's agents [m]
    int count = 0;       ///< number of agents
    double spread = 0;   ///< max - min |x_n| within the ring [m]
    Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  ///< unit plane normal, world axes [-]
};

/// Metrics of one phase.
struct PhaseMetrics {
    std::string name;
    double t_start = 0, t_end = 0;      ///< window [s]
    std::vector<Ring> rings;            ///< at phase end, sorted by radius
    std::vector<double> expected_radii; ///< from analysis (see header comment) [m], ascending
    std::vector<double> equilibrium_radii; ///< stable single-agent radii E [m], ascending
    double max_abs_sigma = 0;           ///< at phase end, max_i |sigma_i| [m]
    double max_speed_dev = 0;           ///< max over the phase of |v - u_c| [m/s]
    double min_separation = 0;          ///< over the phase [m] (inf if N < 2)
    int separation_violations = 0;      ///< sum over frames of unordered pairs < safety_distance
    double energy_start = 0, energy_end = 0;  ///< E (potential.hpp swarm_energy) [m^2/s]
    bool converged = false;
    double t_converge = std::numeric_limits<double>::quiet_NaN();  ///< [s] (absolute time)
    double order = 0, safety = 0, union_ = 0, connectivity = 0;     ///< SwarmLab, at phase end
    double mean_neighbours = 0;         ///< mean sensing-graph degree at phase end
    double max_radius_error = 0;        ///< at phase end, max_i min_k |rho_i - expected_k| [m]
    int frames = 0;                     ///< number of frames in the window
};

/// Metrics over the whole run.
struct GlobalMetrics {
    double min_separation = 0;           ///< over all frames [m]
    double min_separation_after_1s = 0;  ///< over frames with t >= t0 + settle_after [m]
    double max_speed = 0;                ///< max |v| [m/s]
    double max_speed_dev = 0;            ///< max |v - u_c| with each frame's phase u_c [m/s]
};

struct RunMetrics {
    std::vector<PhaseMetrics> phases;
    GlobalMetrics global;
};

/// Computes per-phase and global metrics. Frames must be sorted by time; frames outside every
/// window count only towards the global metrics (max_speed_dev then uses u_c = 0).
/// @throws std::invalid_argument if a frame's vectors have different sizes.
[[nodiscard]] RunMetrics compute_metrics(std::span<const Frame> frames,
                                         std::span<const PhaseWindow> phases,
                                         const MetricsOptions& options);

/// Expected ring radii of a phase given every agent's |x_n| at phase end (rule in the header
/// comment) [m], ascending.
[[nodiscard]] std::vector<double> expected_radii(const PhaseParams& p,
                                                 std::span<const double> agent_radii);

/// The stable single-agent radii E (analysis.hpp stable_radii), for reference [m].

/// Algebraic connectivity lambda_2 of the graph with adjacency |x_i - x_j| <= radius.
[[nodiscard]] double algebraic_connectivity(std::span<const Eigen::Vector3d> positions,
                                            double radius);

/// lambda_2 of the Laplacian of a given symmetric 0/1 adjacency matrix (diagonal ignored).
[[nodiscard]] double algebraic_connectivity(const Eigen::MatrixXd& adjacency);

/// Rings (clusters of |x_n|) of the given formation-frame positions (rule in the header comment).
[[nodiscard]] std::vector<Ring> find_rings(std::span<const Eigen::Vector3d> xn,
                                           const Eigen::Vector3d& k, double ring_gap);

}  // namespace swarm::guidance
