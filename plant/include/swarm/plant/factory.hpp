#pragma once
// Vehicle model selection by scenario name.

#include <memory>
#include <string>

#include "swarm/plant/vehicle.hpp"

namespace swarm::plant {

/// Scenario section `vehicle`.
struct VehicleConfig {
    std::string model = "pointmass";  ///< "pointmass" | "linear6dof" | "nonlinear6dof"
    std::string airframe;             ///< airframe YAML path (6-DOF models), resolved by caller
    double trim_speed = 11.3;         ///< V_trim [m/s] (6-DOF models)
};

/// Builds a vehicle at the given initial world state. For the 6-DOF models the initial velocity
/// sets the heading; the aircraft starts trimmed at V_trim. Throws ConfigError on an unknown
/// model or a bad airframe.
std::unique_ptr<Vehicle> make_vehicle(const VehicleConfig& config, const VehicleState& initial);

}  // namespace swarm::plant
