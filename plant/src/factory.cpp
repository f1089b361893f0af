#include "swarm/plant/factory.hpp"

#include "swarm/common/error.hpp"

namespace swarm::plant {

std::unique_ptr<Vehicle> make_vehicle(const VehicleConfig& config, const VehicleState& initial) {
    if (config.model == "pointmass") {
        return std::make_unique<PointMass>(initial.position, initial.velocity);
    }
    throw ConfigError("vehicle.model: unknown model '" + config.model +
                      "' (allowed: pointmass, linear6dof, nonlinear6dof)");
}

}  // namespace swarm::plant
