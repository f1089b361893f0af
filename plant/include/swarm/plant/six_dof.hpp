#pragma once
// 6-DOF fixed-wing vehicles under the robust servo controller of Section IV.B, driven by the
// guidance law of Section IV.A.
//
// Per step of length dt (the control rate): the desired world velocity is evaluated once at the
// step start (zero-order hold) and turned into references by Eqs. (19)-(21):
//   u_d = |v|, psi_d = atan2(v_y, v_x), theta_d = atan2(v_z, hypot(v_x, v_y))   (world frame)
// Controlled outputs (deviations from trim): u - u_0 -> u_d - V_trim, theta - theta_0 ->
// theta_d (trim is level, so theta_d is the commanded climb angle on top of the trim attitude),
// v -> 0 and psi -> psi_d, heading errors wrapped to [-pi, pi]. The continuous-time law of
// Eq. (31) with saturation and anti-windup (control.hpp) and the plant are integrated together by
// classical RK4 with sub-steps of at most kMaxSubstep (the 33 rad/s actuators).
//
//   Linear6Dof:    the paper's model: Eqs. (22)-(23) about trim (numerical linearisation),
//                  world position by the nonlinear navigation kinematics.
//   Nonlinear6Dof: the full nonlinear model (aircraft.hpp) under the same gains.

#include <memory>
#include <string>

#include "swarm/plant/control.hpp"
#include "swarm/plant/trim.hpp"
#include "swarm/plant/vehicle.hpp"

namespace swarm::plant {

inline constexpr double kMaxSubstep = 0.01;  ///< RK4 sub-step bound [s]

/// Everything derived from an airframe at a trim speed: shared by all agents (immutable).
struct PlantDesign {
    Airframe airframe;
    Trim trim;
    Linearisation lin;
    ServoDesign longitudinal;   ///< outputs u, theta; inputs delta_e, delta_t
    ServoDesign lateral;        ///< outputs v, psi; inputs delta_a, delta_r
    Eigen::Vector2d long_lo, long_hi;  ///< input bounds as deviations from trim (rad, N)
    Eigen::Vector2d lat_lo, lat_hi;
};

/// Trim, linearisation and both servo designs with the airframe's poles. Throws ConfigError.
[[nodiscard]] std::shared_ptr<const PlantDesign> design_plant(const Airframe& af,
                                                              double trim_speed);
/// design_plant(load_airframe(path), trim_speed), computed once per (path, speed) per process.
[[nodiscard]] std::shared_ptr<const PlantDesign> cached_design(const std::string& airframe_path,
                                                               double trim_speed);

/// Guidance commands of Eqs. (19)-(21) from a desired world velocity [m/s].
struct GuidanceReferences {
    double speed = 0.0;  ///< u_d [m/s]
    double yaw = 0.0;    ///< psi_d, world frame (from +x towards +y) [rad]
    double pitch = 0.0;  ///< theta_d, nose up + [rad]
};
[[nodiscard]] GuidanceReferences guidance_references(const Eigen::Vector3d& v_world) noexcept;

/// Wraps an angle to [-pi, pi].
[[nodiscard]] double wrap_angle(double a) noexcept;

/// Common part of the two 6-DOF vehicles: references, controller, RK4, telemetry, statistics.
class SixDofVehicle : public Vehicle {
public:
    static constexpr int kN = 20;  ///< size of the integrated vector (plant + 4 integrators)
    using Vec = Eigen::Matrix<double, kN, 1>;

    void step(const VelocityCommand& command, double dt) noexcept override;
    [[nodiscard]] VehicleState state() const noexcept override;
    [[nodiscard]] std::vector<std::string> telemetry_names() const override;
    void telemetry(std::vector<double>& out) const override;
    [[nodiscard]] std::vector<std::pair<std::string, double>> statistics() const override;

    /// Sets the references directly (world yaw/pitch, speed), bypassing the guidance; for tests.
    void step_references(const GuidanceReferences& ref, double dt) noexcept;
    /// Disables the anti-windup (for tests that show what it does).
    void set_anti_windup(bool on) noexcept { anti_windup_ = on; }
    /// Integrator states (u, theta, v, psi) [m s, rad s, m, rad s].
    [[nodiscard]] Eigen::Vector4d integrators() const noexcept { return s_.tail<4>(); }
    /// Deviations from trim of the controlled outputs: u [m/s], theta [rad], v [m/s], and the
    /// NED heading psi [rad] (continuous, not wrapped).
    [[nodiscard]] Eigen::Vector4d outputs() const noexcept;
    /// Absolute effector states (delta_e, delta_a, delta_r [rad], T [N]).
    [[nodiscard]] EffectorVector effectors() const noexcept;
    [[nodiscard]] const PlantDesign& design() const noexcept { return *design_; }

protected:
    /// Quantities both models provide from their integrated vector.
    struct Unpacked {
        Eigen::Vector3d position_ned;
        Eigen::Vector3d velocity_body;   ///< (u, v, w) absolute, FRD [m/s]
        Eigen::Vector3d euler_ned;       ///< (phi, theta, psi), psi continuous [rad]
        Eigen::Vector3d rates;           ///< (p, q, r) FRD [rad/s]
        EffectorVector effectors;        ///< absolute (rad, N)
        Eigen::Matrix<double, 6, 1> x_long;  ///< Eq. (22) deviation states
        Eigen::Matrix<double, 7, 1> x_lat;   ///< Eq. (23), psi = psi - psi_ref0 (continuous)
    };
    SixDofVehicle(std::shared_ptr<const PlantDesign> design, const VehicleState& initial);
    virtual void unpack(const Vec& s, Unpacked& out) const noexcept = 0;
    /// Plant part of ds/dt (entries 0..15) for deviation inputs (delta_e, delta_t) and
    /// (delta_a, delta_r); entries 16..19 are filled by the caller.
    virtual Vec plant_derivative(const Vec& s, const Eigen::Vector2d& u_long,
                                 const Eigen::Vector2d& u_lat) const noexcept = 0;

    std::shared_ptr<const PlantDesign> design_;
    Vec s_ = Vec::Zero();
    double psi_ref0_ = 0.0;  ///< NED heading the linear model is referred to [rad]

private:
    struct Refs {
        double du = 0.0;       ///< u_d - V_trim [m/s]
        double dtheta = 0.0;   ///< theta_d [rad]
        double psi = 0.0;      ///< psi_d NED [rad]
        double psi_rel = 0.0;  ///< wrap(psi_d - psi_ref0) [rad]
        double speed = 0.0;    ///< u_d [m/s]
    };
    struct Control {
        Eigen::Vector2d u_long, u_lat;
        Eigen::Vector4d xi_dot;
        Eigen::Vector4d error;  ///< e_u, e_theta, e_v, e_psi
        unsigned saturated = 0;  ///< Effector bit mask
    };
    Control control(const Vec& s, const Refs& r) const noexcept;
    Vec derivative(const Vec& s, const Refs& r) const noexcept;
    void advance(const Refs& r, double dt) noexcept;
    void set_refs(const GuidanceReferences& g) noexcept;

    Refs refs_;
    double last_yaw_ = 0.0;
    bool anti_windup_ = true;
    // statistics
    long steps_ = 0;
    Eigen::Vector4d err_sq_ = Eigen::Vector4d::Zero();
    Eigen::Vector4d err_max_ = Eigen::Vector4d::Zero();
    long sat_count_[kNumEffectors + 1] = {0, 0, 0, 0, 0};
    EffectorVector max_dev_ = EffectorVector::Zero();
    double max_alpha_ = 0.0;
};

class Linear6Dof final : public SixDofVehicle {
public:
    Linear6Dof(std::shared_ptr<const PlantDesign> design, const VehicleState& initial);
    [[nodiscard]] std::string model_name() const override { return "linear6dof"; }
    [[nodiscard]] std::unique_ptr<Vehicle> clone() const override {
        return std::make_unique<Linear6Dof>(*this);
    }

private:
    void unpack(const Vec& s, Unpacked& out) const noexcept override;
    Vec plant_derivative(const Vec& s, const Eigen::Vector2d& u_long,
                         const Eigen::Vector2d& u_lat) const noexcept override;
};

class Nonlinear6Dof final : public SixDofVehicle {
public:
    Nonlinear6Dof(std::shared_ptr<const PlantDesign> design, const VehicleState& initial);
    [[nodiscard]] std::string model_name() const override { return "nonlinear6dof"; }
    [[nodiscard]] std::unique_ptr<Vehicle> clone() const override {
        return std::make_unique<Nonlinear6Dof>(*this);
    }
    /// The full aircraft state (for tests).
    [[nodiscard]] AircraftState aircraft_state() const noexcept { return s_.head<16>(); }
    /// Perturbs the aircraft state (for tests), e.g. an initial pitch-rate disturbance.
    void perturb(const AircraftState& dx) noexcept { s_.head<16>() += dx; }

private:
    void unpack(const Vec& s, Unpacked& out) const noexcept override;
    Vec plant_derivative(const Vec& s, const Eigen::Vector2d& u_long,
                         const Eigen::Vector2d& u_lat) const noexcept override;
};

}  // namespace swarm::plant
