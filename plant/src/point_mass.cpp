#include <cmath>

#include "swarm/plant/vehicle.hpp"

namespace swarm::plant {

PointMass::PointMass(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity) {
    state_.position = position;
    state_.velocity = velocity;
}

void PointMass::step(const VelocityCommand& command, double dt) noexcept {
    const Eigen::Vector3d x = state_.position;
    const Eigen::Vector3d k1 = command(x, 0.0);
    const Eigen::Vector3d k2 = command(x + 0.5 * dt * k1, 0.5 * dt);
    const Eigen::Vector3d k3 = command(x + 0.5 * dt * k2, 0.5 * dt);
    const Eigen::Vector3d k4 = command(x + dt * k3, dt);
    const Eigen::Vector3d v = (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0;
    state_.position = x + dt * v;
    state_.velocity = v;
    const double horizontal = std::hypot(v.x(), v.y());
    state_.euler = Eigen::Vector3d(0.0, std::atan2(v.z(), horizontal), std::atan2(v.y(), v.x()));
}

}  // namespace swarm::plant
