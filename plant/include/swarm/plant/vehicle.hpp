#pragma once
// The vehicle interface the guidance drives: a point mass (Section III) or a 6-DOF fixed-wing
// UAV under the robust servo controller (Section IV).
//
// World frame (used on every topic and file): x forward along the formation's travel, y left,
// z up, metres; Euler angles roll, pitch (nose up positive), yaw (from +x towards +y) in radians.
// Aircraft models convert to their body FRD / NED axes internally, in exactly one place.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace swarm::plant {

/// Desired world velocity [m/s] as a function of world position [m] and of the time tau [s] since
/// the start of the step (0 <= tau <= dt): the guidance law with the neighbour set frozen for the
/// step while the formation origin keeps moving with u_c.
using VelocityCommand =
    std::function<Eigen::Vector3d(const Eigen::Vector3d& position_world, double tau)>;

struct VehicleState {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();    ///< world frame [m]
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();    ///< world frame [m/s]
    Eigen::Vector3d euler = Eigen::Vector3d::Zero();       ///< roll, pitch, yaw, world frame [rad]
    Eigen::Vector3d body_rates = Eigen::Vector3d::Zero();  ///< p, q, r, body FRD axes [rad/s]
};

class Vehicle {
  public:
    virtual ~Vehicle() = default;
    /// Advance by dt [s] under the guidance command. Never throws.
    virtual void step(const VelocityCommand& command, double dt) noexcept = 0;
    [[nodiscard]] virtual VehicleState state() const noexcept = 0;
    /// Model name as in scenarios: "pointmass", "linear6dof", "nonlinear6dof".
    [[nodiscard]] virtual std::string model_name() const = 0;
    [[nodiscard]] virtual std::unique_ptr<Vehicle> clone() const = 0;
    /// Names, with units, of extra per-step values for time histories (Figs. 22-23).
    [[nodiscard]] virtual std::vector<std::string> telemetry_names() const { return {}; }
    /// Current values in the order of telemetry_names().
    virtual void telemetry(std::vector<double>& out) const { out.clear(); }
    /// Statistics accumulated since construction, named with units, e.g. "u_err_rms [m/s]",
    /// "sat_frac_elevator [-]". The engine writes their mean and max over agents into
    /// summary.json (section "vehicle").
    [[nodiscard]] virtual std::vector<std::pair<std::string, double>> statistics() const {
        return {};
    }
};

/// First-order point mass of Section III: xdot = command(x), integrated with classical RK4 at a
/// fixed step. velocity() is the RK4 mean velocity over the last step.
class PointMass final : public Vehicle {
  public:
    PointMass(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity);
    void step(const VelocityCommand& command, double dt) noexcept override;
    [[nodiscard]] VehicleState state() const noexcept override { return state_; }
    [[nodiscard]] std::string model_name() const override { return "pointmass"; }
    [[nodiscard]] std::unique_ptr<Vehicle> clone() const override {
        return std::make_unique<PointMass>(*this);
    }

  private:
    VehicleState state_;
};

}  // namespace swarm::plant
