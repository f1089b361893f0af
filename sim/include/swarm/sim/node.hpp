#pragma once
// The one agent step shared by the in-process engine and the distributed DDS agent.
// Only the transport differs between the two: both select neighbours (kd-tree radius query),
// order them by ascending agent id, and call step_agent() with the same inputs, which is what
// makes "distributed equals in-process" testable bit for bit.

#include <Eigen/Core>
#include <cstddef>
#include <span>

#include "swarm/guidance/params.hpp"
#include "swarm/guidance/potential.hpp"
#include "swarm/plant/vehicle.hpp"

namespace swarm::sim {

/// Context of one step of one agent.
struct StepContext {
    double t = 0.0;                                    ///< sim time at step start [s]
    double dt = 0.01;                                  ///< step [s]
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< formation origin at t, world [m]
    guidance::PhaseParams params;                      ///< phase in force at t
    /// Extra world velocity added to the field during this step [m/s]: the seeded
    /// symmetry-breaking displacement at a phase switch applied as displacement / dt over the
    /// switch step (errata item 8; sim/random.hpp switch_perturbation). Zero otherwise.
    Eigen::Vector3d kick = Eigen::Vector3d::Zero();
};

struct StepOutput {
    Eigen::Vector3d desired_velocity =
        Eigen::Vector3d::Zero();  ///< field at step start, world [m/s]
};

/// Advance one agent by ctx.dt: the guidance velocity field (Eq. 18 corrected) over the given
/// neighbours, the formation origin advancing with u_c inside the step, then the vehicle model.
/// @param neighbours neighbour positions, world frame [m], in ascending agent id (sum order is
///                   part of the contract so both engines produce identical floating point).
/// The neighbours are copied once into a structure of arrays (per thread, reused: no allocation
/// once the largest neighbour set has been seen) and the overload below runs.
StepOutput step_agent(plant::Vehicle& vehicle, std::span<const Eigen::Vector3d> neighbours,
                      const StepContext& ctx) noexcept;

/// The same step over neighbours already laid out as a structure of arrays (the in-process
/// engine builds them so). The field at the start of the step is evaluated once and serves as
/// both desired_velocity and the first RK4 stage (bit for bit what evaluating it twice gives).
StepOutput step_agent(plant::Vehicle& vehicle, const guidance::NeighbourPositions& neighbours,
                      const StepContext& ctx) noexcept;

}  // namespace swarm::sim
