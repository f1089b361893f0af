#include "swarm/sim/node.hpp"

#include "swarm/guidance/potential.hpp"

namespace swarm::sim {

namespace {
// Everything the command needs, so the lambda captures one pointer and std::function keeps it
// in its small buffer (no heap allocation per agent step).
struct FieldArgs {
    std::span<const Eigen::Vector3d> neighbours;
    const StepContext* ctx;
    Eigen::Vector3d u_c;
};
}  // namespace

StepOutput step_agent(plant::Vehicle& vehicle, std::span<const Eigen::Vector3d> neighbours,
                      const StepContext& ctx) noexcept {
    const FieldArgs args{neighbours, &ctx, Eigen::Vector3d(ctx.params.u_x, 0.0, 0.0)};
    StepOutput out;
    out.desired_velocity = guidance::velocity_field(vehicle.state().position, ctx.origin,
                                                    neighbours, ctx.params);
    const FieldArgs* a = &args;
    vehicle.step(
        [a](const Eigen::Vector3d& x, double tau) -> Eigen::Vector3d {
            return guidance::velocity_field(x, a->ctx->origin + tau * a->u_c, a->neighbours,
                                            a->ctx->params) +
                   a->ctx->kick;
        },
        ctx.dt);
    return out;
}

}  // namespace swarm::sim
