#include "swarm/sim/node.hpp"

#include "swarm/guidance/potential.hpp"

namespace swarm::sim {

StepOutput step_agent(plant::Vehicle& vehicle, std::span<const Eigen::Vector3d> neighbours,
                      const StepContext& ctx) noexcept {
    const Eigen::Vector3d u_c(ctx.params.u_x, 0.0, 0.0);
    StepOutput out;
    out.desired_velocity = guidance::velocity_field(vehicle.state().position, ctx.origin,
                                                    neighbours, ctx.params);
    vehicle.step(
        [&](const Eigen::Vector3d& x, double tau) {
            return guidance::velocity_field(x, ctx.origin + tau * u_c, neighbours, ctx.params);
        },
        ctx.dt);
    return out;
}

}  // namespace swarm::sim
