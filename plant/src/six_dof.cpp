#include "swarm/plant/six_dof.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <numbers>

#include "swarm/plant/frames.hpp"

namespace swarm::plant {

namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr int kXi = 16;  // integrators (u, theta, v, psi) at the end of the integrated vector
}  // namespace

double wrap_angle(double a) noexcept {
    if (a >= -std::numbers::pi && a <= std::numbers::pi) return a;
    a = std::fmod(a + std::numbers::pi, 2.0 * std::numbers::pi);
    if (a < 0.0) a += 2.0 * std::numbers::pi;
    return a - std::numbers::pi;
}

GuidanceReferences guidance_references(const Eigen::Vector3d& v) noexcept {
    GuidanceReferences g;
    g.speed = v.norm();                                   // Eq. (19)
    g.yaw = std::atan2(v.y(), v.x());                     // Eq. (20)
    g.pitch = std::atan2(v.z(), std::hypot(v.x(), v.y()));  // Eq. (21), full-quadrant form
    return g;
}

std::shared_ptr<const PlantDesign> design_plant(const Airframe& af, double trim_speed) {
    auto d = std::make_shared<PlantDesign>();
    d->airframe = af;
    d->trim = trim_level_flight(af, trim_speed);
    d->lin = linearise(af, d->trim);
    Eigen::MatrixXd c_long = Eigen::MatrixXd::Zero(2, 6);
    c_long(0, 0) = 1.0;  // u
    c_long(1, 3) = 1.0;  // theta
    Eigen::MatrixXd c_lat = Eigen::MatrixXd::Zero(2, 7);
    c_lat(0, 0) = 1.0;  // v
    c_lat(1, 4) = 1.0;  // psi
    d->longitudinal = design_servo("longitudinal", d->lin.longitudinal.a, d->lin.longitudinal.b,
                                   c_long, {"u", "theta"}, af.longitudinal_poles);
    d->lateral = design_servo("lateral", d->lin.lateral.a, d->lin.lateral.b, c_lat,
                              {"v", "psi"}, af.lateral_poles);
    const auto& act = af.actuators;
    d->long_lo = {-act[kElevator].limit - d->trim.elevator,
                  std::max(-act[kThrust].limit, -d->trim.thrust)};
    d->long_hi = {act[kElevator].limit - d->trim.elevator, act[kThrust].limit};
    d->lat_lo = {-act[kAileron].limit, -act[kRudder].limit};
    d->lat_hi = {act[kAileron].limit, act[kRudder].limit};
    return d;
}

std::shared_ptr<const PlantDesign> cached_design(const std::string& airframe_path,
                                                 double trim_speed) {
    static std::mutex mutex;
    static std::map<std::pair<std::string, double>, std::shared_ptr<const PlantDesign>> cache;
    std::error_code ec;
    auto canonical = std::filesystem::weakly_canonical(airframe_path, ec).string();
    if (ec) canonical = airframe_path;
    const std::lock_guard<std::mutex> lock(mutex);
    auto& slot = cache[{canonical, trim_speed}];
    if (!slot) slot = design_plant(load_airframe(airframe_path), trim_speed);
    return slot;
}

// ---------------------------------------------------------------------------------------------

SixDofVehicle::SixDofVehicle(std::shared_ptr<const PlantDesign> design,
                             const VehicleState& initial)
    : design_(std::move(design)) {
    const Eigen::Vector3d& v = initial.velocity;
    last_yaw_ = std::hypot(v.x(), v.y()) > 1e-9 ? std::atan2(v.y(), v.x()) : initial.euler.z();
    psi_ref0_ = frames::heading_world_to_ned(last_yaw_);
    refs_.psi = psi_ref0_;
    refs_.speed = design_->trim.speed;
}

void SixDofVehicle::set_refs(const GuidanceReferences& g) noexcept {
    double yaw = g.yaw;
    if (!(g.speed > 1e-9) || !std::isfinite(yaw)) yaw = last_yaw_;  // no direction: hold
    last_yaw_ = yaw;
    refs_.speed = std::isfinite(g.speed) ? g.speed : design_->trim.speed;
    refs_.du = refs_.speed - design_->trim.speed;
    refs_.dtheta = std::isfinite(g.pitch) && g.speed > 1e-9 ? g.pitch : 0.0;
    refs_.psi = frames::heading_world_to_ned(yaw);
    refs_.psi_rel = wrap_angle(refs_.psi - psi_ref0_);
}

SixDofVehicle::Control SixDofVehicle::control(const Vec& s, const Refs& r) const noexcept {
    Unpacked up;
    unpack(s, up);
    Eigen::Matrix<double, 7, 1> x_lat = up.x_lat;
    const double e_psi = wrap_angle(psi_ref0_ + x_lat[4] - r.psi);
    // Feed back the representative of psi nearest the reference, so a 2 pi turn leaves no
    // offset for the integrator to cancel (same closed-loop poles: psi_d is exogenous).
    x_lat[4] = r.psi_rel + e_psi;
    const Eigen::Vector2d e_long(up.x_long[0] - r.du, up.x_long[3] - r.dtheta);
    const Eigen::Vector2d e_lat(x_lat[0], e_psi);
    const auto& d = *design_;
    const ServoOutput lo = servo_law(d.longitudinal, up.x_long, s.segment<2>(kXi), e_long,
                                     d.long_lo, d.long_hi, anti_windup_);
    const ServoOutput la = servo_law(d.lateral, x_lat, s.segment<2>(kXi + 2), e_lat, d.lat_lo,
                                     d.lat_hi, anti_windup_);
    Control c;
    c.u_long = lo.u;
    c.u_lat = la.u;
    c.xi_dot << lo.xi_dot, la.xi_dot;
    c.error << e_long, e_lat;
    c.saturated = ((lo.saturated & 1U) ? 1U << kElevator : 0U) |
                  ((lo.saturated & 2U) ? 1U << kThrust : 0U) |
                  ((la.saturated & 1U) ? 1U << kAileron : 0U) |
                  ((la.saturated & 2U) ? 1U << kRudder : 0U);
    return c;
}

SixDofVehicle::Vec SixDofVehicle::derivative(const Vec& s, const Refs& r) const noexcept {
    const Control c = control(s, r);
    Vec d = plant_derivative(s, c.u_long, c.u_lat);
    d.segment<4>(kXi) = c.xi_dot;
    return d;
}

void SixDofVehicle::advance(const Refs& r, double dt) noexcept {
    if (!(dt > 0.0)) return;
    const int n = std::max(1, static_cast<int>(std::ceil(dt / kMaxSubstep - 1e-9)));
    const double h = dt / n;
    for (int i = 0; i < n; ++i) {
        const Vec k1 = derivative(s_, r);
        const Vec k2 = derivative(s_ + 0.5 * h * k1, r);
        const Vec k3 = derivative(s_ + 0.5 * h * k2, r);
        const Vec k4 = derivative(s_ + h * k3, r);
        s_ += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
}

void SixDofVehicle::step_references(const GuidanceReferences& ref, double dt) noexcept {
    set_refs(ref);
    const Control c = control(s_, refs_);
    ++steps_;
    for (int i = 0; i < 4; ++i) {
        const double e = std::abs(c.error[i]);
        err_sq_[i] += e * e;
        err_max_[i] = std::max(err_max_[i], e);
    }
    for (int e = 0; e < kNumEffectors; ++e) {
        if (c.saturated & (1U << e)) ++sat_count_[e];
    }
    if (c.saturated != 0U) ++sat_count_[kNumEffectors];
    const EffectorVector dev = effectors() - design_->trim.command;
    max_dev_ = max_dev_.cwiseMax(dev.cwiseAbs());
    Unpacked up;
    unpack(s_, up);
    max_alpha_ = std::max(max_alpha_, std::abs(std::atan2(up.velocity_body.z(),
                                                          up.velocity_body.x())));
    advance(refs_, dt);
}

void SixDofVehicle::step(const VelocityCommand& command, double dt) noexcept {
    const Eigen::Vector3d v = command(state().position, 0.0);  // zero-order hold over the step
    step_references(guidance_references(v), dt);
}

VehicleState SixDofVehicle::state() const noexcept {
    Unpacked up;
    unpack(s_, up);
    VehicleState st;
    st.position = frames::ned_to_world(up.position_ned);
    st.velocity = frames::ned_to_world(body_to_ned(up.euler_ned) * up.velocity_body);
    Eigen::Vector3d e = up.euler_ned;
    e.z() = wrap_angle(e.z());
    st.euler = frames::euler_ned_to_world(e);
    st.body_rates = up.rates;
    return st;
}

Eigen::Vector4d SixDofVehicle::outputs() const noexcept {
    Unpacked up;
    unpack(s_, up);
    return {up.x_long[0], up.x_long[3], up.x_lat[0], psi_ref0_ + up.x_lat[4]};
}

EffectorVector SixDofVehicle::effectors() const noexcept {
    Unpacked up;
    unpack(s_, up);
    return up.effectors;
}

std::vector<std::string> SixDofVehicle::telemetry_names() const {
    return {"speed [m/s]",        "speed_ref [m/s]",    "alpha [deg]",
            "beta [deg]",         "p [deg/s]",          "q [deg/s]",
            "r [deg/s]",          "roll [deg]",         "pitch [deg]",
            "yaw [deg]",          "elevator_cmd [deg]", "aileron_cmd [deg]",
            "rudder_cmd [deg]",   "thrust_cmd [N]",     "elevator [deg]",
            "aileron [deg]",      "rudder [deg]",       "thrust [N]",
            "u [m/s]",            "u_ref [m/s]",        "dtheta [deg]",
            "dtheta_ref [deg]",   "v [m/s]",            "v_ref [m/s]",
            "psi [deg]",          "psi_ref [deg]"};
}

void SixDofVehicle::telemetry(std::vector<double>& out) const {
    Unpacked up;
    unpack(s_, up);
    const Control c = control(s_, refs_);
    const auto& t = design_->trim;
    const VehicleState st = state();
    const double speed = up.velocity_body.norm();
    out.clear();
    out.push_back(speed);
    out.push_back(refs_.speed);
    out.push_back(std::atan2(up.velocity_body.z(), up.velocity_body.x()) * kRadToDeg);
    out.push_back(std::asin(std::clamp(up.velocity_body.y() / std::max(speed, 1e-9), -1.0, 1.0)) *
                  kRadToDeg);
    for (int i = 0; i < 3; ++i) out.push_back(up.rates[i] * kRadToDeg);
    for (int i = 0; i < 3; ++i) out.push_back(st.euler[i] * kRadToDeg);
    // Commands after saturation, absolute for surfaces, thrust as offset about trim.
    out.push_back((t.elevator + c.u_long[0]) * kRadToDeg);
    out.push_back(c.u_lat[0] * kRadToDeg);
    out.push_back(c.u_lat[1] * kRadToDeg);
    out.push_back(c.u_long[1]);
    out.push_back(up.effectors[kElevator] * kRadToDeg);
    out.push_back(up.effectors[kAileron] * kRadToDeg);
    out.push_back(up.effectors[kRudder] * kRadToDeg);
    out.push_back(up.effectors[kThrust] - t.thrust);
    out.push_back(up.velocity_body.x());
    out.push_back(t.u0 + refs_.du);
    out.push_back(up.x_long[3] * kRadToDeg);
    out.push_back(refs_.dtheta * kRadToDeg);
    out.push_back(up.x_lat[0]);
    out.push_back(0.0);
    out.push_back(st.euler.z() * kRadToDeg);
    out.push_back(-refs_.psi * kRadToDeg);  // back to the world yaw convention
}

std::vector<std::pair<std::string, double>> SixDofVehicle::statistics() const {
    const double n = std::max<double>(1.0, static_cast<double>(steps_));
    std::vector<std::pair<std::string, double>> s;
    const char* names[4] = {"u", "theta", "v", "psi"};
    const bool angle[4] = {false, true, false, true};
    for (int i = 0; i < 4; ++i) {
        const double k = angle[i] ? kRadToDeg : 1.0;
        const std::string unit = angle[i] ? " [deg]" : " [m/s]";
        s.emplace_back(std::string(names[i]) + "_err_rms" + unit, std::sqrt(err_sq_[i] / n) * k);
        s.emplace_back(std::string(names[i]) + "_err_max" + unit, err_max_[i] * k);
    }
    for (int e = 0; e < kNumEffectors; ++e) {
        s.emplace_back(std::string("sat_frac_") + effector_name(e) + " [-]",
                       static_cast<double>(sat_count_[e]) / n);
    }
    s.emplace_back("sat_frac_any [-]", static_cast<double>(sat_count_[kNumEffectors]) / n);
    for (int e = 0; e < kThrust; ++e) {
        s.emplace_back(std::string("max_abs_") + effector_name(e) + "_dev [deg]",
                       max_dev_[e] * kRadToDeg);
    }
    s.emplace_back("max_abs_thrust_dev [N]", max_dev_[kThrust]);
    s.emplace_back("max_alpha [deg]", max_alpha_ * kRadToDeg);
    return s;
}

// ---------------------------------------------------------------------------------------------
// Linear6Dof: s = [x_long (6) | x_lat (7) | p_ned (3) | xi (4)].

Linear6Dof::Linear6Dof(std::shared_ptr<const PlantDesign> design, const VehicleState& initial)
    : SixDofVehicle(std::move(design), initial) {
    s_.segment<3>(13) = frames::world_to_ned(initial.position);
}

void Linear6Dof::unpack(const Vec& s, Unpacked& out) const noexcept {
    const auto& t = design_->trim;
    out.x_long = s.segment<6>(0);
    out.x_lat = s.segment<7>(6);
    out.position_ned = s.segment<3>(13);
    out.velocity_body = {t.u0 + s[0], s[6], t.w0 + s[1]};
    out.euler_ned = {s[9], t.alpha + s[3], psi_ref0_ + s[10]};
    out.rates = {s[7], s[2], s[8]};
    out.effectors = {t.elevator + s[4], s[11], s[12], t.thrust + s[5]};
}

SixDofVehicle::Vec Linear6Dof::plant_derivative(const Vec& s, const Eigen::Vector2d& u_long,
                                                const Eigen::Vector2d& u_lat) const noexcept {
    const auto& lon = design_->lin.longitudinal;
    const auto& lat = design_->lin.lateral;
    Vec d = Vec::Zero();
    d.segment<6>(0).noalias() = lon.a * s.segment<6>(0) + lon.b * u_long;
    d.segment<7>(6).noalias() = lat.a * s.segment<7>(6) + lat.b * u_lat;
    const auto& t = design_->trim;
    const Eigen::Vector3d euler(s[9], t.alpha + s[3], psi_ref0_ + s[10]);
    d.segment<3>(13) = body_to_ned(euler) * Eigen::Vector3d(t.u0 + s[0], s[6], t.w0 + s[1]);
    return d;
}

// ---------------------------------------------------------------------------------------------
// Nonlinear6Dof: s = [aircraft state (16) | xi (4)].

Nonlinear6Dof::Nonlinear6Dof(std::shared_ptr<const PlantDesign> design,
                             const VehicleState& initial)
    : SixDofVehicle(std::move(design), initial) {
    s_.head<16>() = design_->trim.state;
    s_.segment<3>(kPn) = frames::world_to_ned(initial.position);
    s_[kPsi] = psi_ref0_;
}

void Nonlinear6Dof::unpack(const Vec& s, Unpacked& out) const noexcept {
    const auto& t = design_->trim;
    out.position_ned = s.segment<3>(kPn);
    out.velocity_body = s.segment<3>(kU);
    out.euler_ned = s.segment<3>(kPhi);
    out.rates = s.segment<3>(kP);
    out.effectors = s.segment<4>(kDe);
    out.x_long << s[kU] - t.u0, s[kW] - t.w0, s[kQ], s[kTheta] - t.alpha, s[kDe] - t.elevator,
        s[kT] - t.thrust;
    out.x_lat << s[kV], s[kP], s[kR], s[kPhi], s[kPsi] - psi_ref0_, s[kDa], s[kDr];
}

SixDofVehicle::Vec Nonlinear6Dof::plant_derivative(const Vec& s, const Eigen::Vector2d& u_long,
                                                   const Eigen::Vector2d& u_lat) const noexcept {
    const auto& t = design_->trim;
    EffectorVector cmd;
    cmd[kElevator] = t.elevator + u_long[0];
    cmd[kThrust] = t.thrust + u_long[1];
    cmd[kAileron] = u_lat[0];
    cmd[kRudder] = u_lat[1];
    Vec d = Vec::Zero();
    d.head<16>() = aircraft_derivatives(design_->airframe, s.head<16>(), cmd);
    return d;
}

}  // namespace swarm::plant
