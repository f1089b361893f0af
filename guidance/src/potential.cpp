#include "swarm/guidance/potential.hpp"

#include <cmath>

namespace swarm::guidance {

Eigen::Vector3d safe_unit(const Eigen::Vector3d& x) noexcept {
    const double n = x.norm();
    return x / std::max(n, kUnitVectorEps);
}

double steering_potential(const Eigen::Vector3d& xn, const PhaseParams& p) noexcept {
    const double d = xn.norm() - p.r;
    const double sigma = p.k.dot(xn);
    return p.c_h * (std::sqrt(d * d + 1.0) + std::sqrt(sigma * sigma + 1.0)) +
           p.mu * p.c_e * std::exp(-d * d / p.l_e);
}

Eigen::Vector3d steering_gradient(const Eigen::Vector3d& xn, const PhaseParams& p) noexcept {
    const double d = xn.norm() - p.r;
    const double sigma = p.k.dot(xn);
    // d/d(rho) of the radial terms; the sigma term acts along k.
    const double radial = p.c_h * d / std::sqrt(d * d + 1.0) -
                          2.0 * p.mu * p.c_e / p.l_e * d * std::exp(-d * d / p.l_e);
    return radial * safe_unit(xn) + p.c_h * sigma / std::sqrt(sigma * sigma + 1.0) * p.k;
}

double pair_repulsion_potential(double dist, const PhaseParams& p) noexcept {
    return p.c_r * std::exp(-dist / p.l_r);
}

Eigen::Vector3d repulsion_velocity(const Eigen::Vector3d& xi,
                                   std::span<const Eigen::Vector3d> neighbours,
                                   const PhaseParams& p) noexcept {
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    for (const auto& xj : neighbours) {
        const Eigen::Vector3d xij = xi - xj;
        const double dist = xij.norm();
        if (dist <= 0.0) continue;  // coincident: direction undefined, contributes nothing
        v += (p.c_r / p.l_r) * std::exp(-dist / p.l_r) / dist * xij;
    }
    return v;
}

Eigen::Vector3d velocity_field(const Eigen::Vector3d& xi, const Eigen::Vector3d& origin,
                               std::span<const Eigen::Vector3d> neighbours,
                               const PhaseParams& p) noexcept {
    return -steering_gradient(xi - origin, p) + repulsion_velocity(xi, neighbours, p) +
           Eigen::Vector3d(p.u_x, 0.0, 0.0);
}

double swarm_energy(std::span<const Eigen::Vector3d> positions, const Eigen::Vector3d& origin,
                    const PhaseParams& p) noexcept {
    double e = 0.0;
    for (std::size_t i = 0; i < positions.size(); ++i) {
        e += steering_potential(positions[i] - origin, p);
        for (std::size_t j = i + 1; j < positions.size(); ++j) {
            e += pair_repulsion_potential((positions[i] - positions[j]).norm(), p);
        }
    }
    return e;
}

}  // namespace swarm::guidance
