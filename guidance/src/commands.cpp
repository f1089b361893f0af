#include "swarm/guidance/commands.hpp"

#include <cmath>

namespace swarm::guidance {

GuidanceCommand guidance_command(const Eigen::Vector3d& v) noexcept {
    GuidanceCommand c;
    c.u_d = v.norm();
    c.psi_d = std::atan2(v.y(), v.x());
    c.theta_d = std::atan2(v.z(), std::hypot(v.x(), v.y()));
    return c;
}

Eigen::Vector3d command_velocity(const GuidanceCommand& c) noexcept {
    const double horizontal = c.u_d * std::cos(c.theta_d);
    return {horizontal * std::cos(c.psi_d), horizontal * std::sin(c.psi_d),
            c.u_d * std::sin(c.theta_d)};
}

}  // namespace swarm::guidance
