#pragma once
// Airframe data of a fixed-wing UAV (mass, geometry, aerodynamic coefficients, actuators, limits,
// controller poles), loaded from a YAML data file (plant/airframes/*.yaml).
//
// Frames: body axes are FRD (x forward, y right wing, z down) with origin at the CG. Angles in
// radians in memory; the file states limits in degrees where the field name ends in `_deg`.

#include <complex>
#include <string>
#include <vector>

namespace swarm::plant {

/// Non-dimensional aerodynamic coefficients. Rates are non-dimensionalised as p b / 2V,
/// q c / 2V, r b / 2V and alpha-dot as alphadot c / 2V. Angles [rad], surface deflections [rad].
/// Sign conventions: positive elevator gives Cm < 0 (trailing edge down), positive rudder gives
/// Cn < 0, positive aileron gives Cl > 0.
struct AeroCoefficients {
    double cl0 = 0.0, cl_alpha = 0.0, cl_alphadot = 0.0, cl_q = 0.0, cl_de = 0.0;
    double cd0 = 0.0;      ///< CD = cd0 + cd_k (CL - cd_cl_min)^2
    double cd_k = 0.0;
    double cd_cl_min = 0.0;
    double cm0 = 0.0, cm_alpha = 0.0, cm_q = 0.0, cm_de = 0.0;
    double cy_beta = 0.0, cy_p = 0.0, cy_r = 0.0, cy_dr = 0.0;
    double cl_beta = 0.0, cl_p = 0.0, cl_r = 0.0, cl_da = 0.0;   ///< rolling moment Cl
    double cn_beta = 0.0, cn_p = 0.0, cn_r = 0.0, cn_dr = 0.0;
};

/// One actuator: first-order lag delta_dot = (delta_cmd - delta) * bandwidth, with the command
/// saturated before the lag (so the deflection stays within the limit too).
struct Actuator {
    double bandwidth = 33.0;  ///< 1/T [rad/s]
    double limit = 0.0;       ///< surfaces: |deflection| <= limit [rad], absolute;
                              ///< thrust: |T - T_trim| <= limit [N]
};

/// Indices of the four effectors, used for arrays of commands, deflections and limits.
enum Effector : int { kElevator = 0, kAileron = 1, kRudder = 2, kThrust = 3, kNumEffectors = 4 };

struct Airframe {
    std::string name;            ///< airframe id, e.g. "ultrastick25e"
    std::string source;          ///< citation of the data
    std::string file;            ///< path it was loaded from (empty if built in code)
    double mass = 0.0;           ///< [kg]
    double ixx = 0.0, iyy = 0.0, izz = 0.0;  ///< principal-axis moments, body FRD [kg m^2]
    double ixz = 0.0;            ///< product of inertia integral(x z dm), body FRD [kg m^2]
                                 ///< (inertia tensor element J_xz = -ixz)
    double wing_area = 0.0;      ///< S [m^2]
    double span = 0.0;           ///< b [m]
    double chord = 0.0;          ///< mean aerodynamic chord c [m]
    double air_density = 1.225;  ///< rho [kg/m^3]
    double gravity = 9.80665;    ///< g [m/s^2]
    double thrust_offset_z = 0.0;  ///< thrust line below the CG along body +z [m]
    AeroCoefficients aero;
    Actuator actuators[kNumEffectors];
    double trim_speed = 11.3;    ///< default V_trim [m/s]
    /// Requested closed-loop poles [rad/s] of the augmented systems of Eq. (29):
    /// longitudinal 8 = 6 states + 2 integrators, lateral 9 = 7 states + 2 integrators.
    std::vector<std::complex<double>> longitudinal_poles;
    std::vector<std::complex<double>> lateral_poles;
};

/// Effector names, in Effector order: "elevator", "aileron", "rudder", "thrust".
[[nodiscard]] const char* effector_name(int effector) noexcept;

/// Loads and validates an airframe YAML file. Throws swarm::ConfigError naming file:line, the
/// field and the allowed range on any missing, unknown or out-of-range entry.
[[nodiscard]] Airframe load_airframe(const std::string& path);

/// Same, from YAML text (`origin` names the text in error messages).
[[nodiscard]] Airframe parse_airframe(const std::string& yaml_text, const std::string& origin);

/// Default airframe file of the source tree (plant/airframes/ultrastick25e.yaml), absolute.
[[nodiscard]] std::string default_airframe_path();

}  // namespace swarm::plant
