#include "swarm/sim/node.hpp"

namespace swarm::sim {

namespace {
// Everything the command needs, so the lambda captures one pointer and std::function keeps it
// in its small buffer (no heap allocation per agent step).
struct FieldArgs {
    const guidance::NeighbourPositions* neighbours;
    const StepContext* ctx;
    Eigen::Vector3d u_c;
    Eigen::Vector3d x0;  // position at the step's start
    Eigen::Vector3d v0;  // field there at tau = 0 (origin + 0 u_c == origin exactly)
};

thread_local guidance::NeighbourBuffer t_neighbours;  // the span overload's copy, per thread
}  // namespace

StepOutput step_agent(plant::Vehicle& vehicle, const guidance::NeighbourPositions& neighbours,
                      const StepContext& ctx) noexcept {
    const Eigen::Vector3d x0 = vehicle.state().position;
    const FieldArgs args{&neighbours, &ctx, Eigen::Vector3d(ctx.params.u_x, 0.0, 0.0), x0,
                         guidance::velocity_field(x0, ctx.origin, neighbours, ctx.params)};
    StepOutput out;
    out.desired_velocity = args.v0;
    const FieldArgs* a = &args;
    vehicle.step(
        [a](const Eigen::Vector3d& x, double tau) -> Eigen::Vector3d {
            if (tau == 0.0 && x == a->x0) return a->v0 + a->ctx->kick;
            return guidance::velocity_field(x, a->ctx->origin + tau * a->u_c, *a->neighbours,
                                            a->ctx->params) +
                   a->ctx->kick;
        },
        ctx.dt);
    return out;
}

StepOutput step_agent(plant::Vehicle& vehicle, std::span<const Eigen::Vector3d> neighbours,
                      const StepContext& ctx) noexcept {
    t_neighbours.assign(neighbours);
    return step_agent(vehicle, t_neighbours.view(), ctx);
}

}  // namespace swarm::sim
