#include "swarm/plant/factory.hpp"

#include "swarm/common/error.hpp"
#include "swarm/plant/airframe.hpp"
#include "swarm/plant/six_dof.hpp"

namespace swarm::plant {

std::unique_ptr<Vehicle> make_vehicle(const VehicleConfig& config, const VehicleState& initial) {
    if (config.model == "pointmass") {
        return std::make_unique<PointMass>(initial.position, initial.velocity);
    }
    if (config.model == "linear6dof" || config.model == "nonlinear6dof") {
        if (!(config.trim_speed >= 1.0 && config.trim_speed <= 200.0)) {
            throw ConfigError("vehicle.trim_speed: " + std::to_string(config.trim_speed) +
                              " m/s out of range [1, 200]");
        }
        const std::string path =
            config.airframe.empty() ? default_airframe_path() : config.airframe;
        auto design = cached_design(path, config.trim_speed);
        if (config.model == "linear6dof") return std::make_unique<Linear6Dof>(design, initial);
        return std::make_unique<Nonlinear6Dof>(design, initial);
    }
    throw ConfigError("vehicle.model: unknown model '" + config.model +
                      "' (allowed: pointmass, linear6dof, nonlinear6dof)");
}

}  // namespace swarm::plant
