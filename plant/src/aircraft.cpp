#include "swarm/plant/aircraft.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace swarm::plant {

namespace {

constexpr double kMinAirspeed = 0.1;  // [m/s] guards the non-dimensional rates

struct Loads {
    Eigen::Vector3d force;  // body FRD [N], aerodynamic + thrust
    double cl = 0.0;
    double cd = 0.0;
};

}  // namespace

Eigen::Matrix3d body_to_ned(const Eigen::Vector3d& euler) noexcept {
    const double sp = std::sin(euler.x()), cp = std::cos(euler.x());
    const double st = std::sin(euler.y()), ct = std::cos(euler.y());
    const double sy = std::sin(euler.z()), cy = std::cos(euler.z());
    Eigen::Matrix3d c;
    c << ct * cy, sp * st * cy - cp * sy, cp * st * cy + sp * sy,
        ct * sy, sp * st * sy + cp * cy, cp * st * sy - sp * cy,
        -st, sp * ct, cp * ct;
    return c;
}

AircraftState aircraft_derivatives(const Airframe& af, const AircraftState& x,
                                   const EffectorVector& command, AirData* air) noexcept {
    const auto& c = af.aero;
    const Eigen::Vector3d vb(x[kU], x[kV], x[kW]);
    const Eigen::Vector3d omega(x[kP], x[kQ], x[kR]);
    const double phi = x[kPhi], theta = x[kTheta], psi = x[kPsi];
    const double de = x[kDe], da = x[kDa], dr = x[kDr], thrust = x[kT];

    const double speed = std::max(vb.norm(), kMinAirspeed);
    const double alpha = std::atan2(vb.z(), vb.x());
    const double beta = std::asin(std::clamp(vb.y() / speed, -1.0, 1.0));
    const double qbar_s = 0.5 * af.air_density * speed * speed * af.wing_area;
    const double b2v = af.span / (2.0 * speed);
    const double c2v = af.chord / (2.0 * speed);

    const double cl_static =
        c.cl0 + c.cl_alpha * alpha + c.cl_q * omega.y() * c2v + c.cl_de * de;
    const double cy = c.cy_beta * beta + c.cy_p * omega.x() * b2v + c.cy_r * omega.z() * b2v +
                      c.cy_dr * dr;
    const Eigen::Vector3d lift_dir(std::sin(alpha), 0.0, -std::cos(alpha));
    const Eigen::Vector3d drag_dir = -vb / speed;
    const Eigen::Vector3d thrust_force(thrust, 0.0, 0.0);

    auto loads = [&](double alphadot) {
        Loads l;
        l.cl = cl_static + c.cl_alphadot * alphadot * c2v;
        l.cd = c.cd0 + c.cd_k * (l.cl - c.cd_cl_min) * (l.cl - c.cd_cl_min);
        l.force = qbar_s * (l.cl * lift_dir + l.cd * drag_dir + Eigen::Vector3d(0.0, cy, 0.0)) +
                  thrust_force;
        return l;
    };

    const double st = std::sin(theta), ct = std::cos(theta);
    const double sp = std::sin(phi), cp = std::cos(phi);
    const Eigen::Vector3d gravity_body = af.gravity * Eigen::Vector3d(-st, ct * sp, ct * cp);
    const Eigen::Vector3d coriolis = -omega.cross(vb);
    auto accel = [&](const Loads& l) -> Eigen::Vector3d {
        return l.force / af.mass + gravity_body + coriolis;
    };
    const double uw2 = std::max(vb.x() * vb.x() + vb.z() * vb.z(), kMinAirspeed * kMinAirspeed);
    auto alphadot_of = [&](const Eigen::Vector3d& a) {
        return (vb.x() * a.z() - vb.z() * a.x()) / uw2;
    };

    // alpha-dot appears on both sides (lift depends on it, it depends on the acceleration).
    // The map is a strong contraction (gain ~ rho S c CLad / 4m ~ 1e-2), so one fixed-point step
    // and two secant steps solve it to round-off; a fixed count keeps f smooth for Jacobians.
    double a0 = 0.0;
    double g0 = alphadot_of(accel(loads(a0)));
    double a1 = g0;
    double g1 = alphadot_of(accel(loads(a1)));
    for (int it = 0; it < 2; ++it) {
        const double r0 = a0 - g0, r1 = a1 - g1;
        const double denom = r1 - r0;
        const double a2 = denom != 0.0 ? a1 - r1 * (a1 - a0) / denom : a1;
        a0 = a1;
        g0 = g1;
        a1 = a2;
        g1 = alphadot_of(accel(loads(a1)));
    }
    const double alphadot = a1;
    const Loads l = loads(alphadot);
    const Eigen::Vector3d vdot = accel(l);

    const double cl_roll = c.cl_beta * beta + c.cl_p * omega.x() * b2v +
                           c.cl_r * omega.z() * b2v + c.cl_da * da;
    const double cm = c.cm0 + c.cm_alpha * alpha + c.cm_q * omega.y() * c2v + c.cm_de * de;
    const double cn = c.cn_beta * beta + c.cn_p * omega.x() * b2v + c.cn_r * omega.z() * b2v +
                      c.cn_dr * dr;
    const Eigen::Vector3d moment(qbar_s * af.span * cl_roll,
                                 qbar_s * af.chord * cm + af.thrust_offset_z * thrust,
                                 qbar_s * af.span * cn);
    Eigen::Matrix3d inertia;
    inertia << af.ixx, 0.0, -af.ixz, 0.0, af.iyy, 0.0, -af.ixz, 0.0, af.izz;
    const Eigen::Vector3d omegadot =
        inertia.ldlt().solve(moment - omega.cross(inertia * omega));

    const double tt = std::tan(theta);
    const double q_sp_r_cp = omega.y() * sp + omega.z() * cp;
    const Eigen::Matrix3d c_nb = body_to_ned(Eigen::Vector3d(phi, theta, psi));

    AircraftState xdot;
    xdot.segment<3>(kPn) = c_nb * vb;
    xdot.segment<3>(kU) = vdot;
    xdot[kPhi] = omega.x() + q_sp_r_cp * tt;
    xdot[kTheta] = omega.y() * cp - omega.z() * sp;
    xdot[kPsi] = q_sp_r_cp / ct;
    xdot.segment<3>(kP) = omegadot;
    for (int e = 0; e < kNumEffectors; ++e) {
        xdot[kDe + e] = af.actuators[e].bandwidth * (command[e] - x[kDe + e]);
    }
    if (air != nullptr) {
        air->airspeed = speed;
        air->alpha = alpha;
        air->beta = beta;
        air->alphadot = alphadot;
        air->cl = l.cl;
        air->cd = l.cd;
    }
    return xdot;
}

unsigned saturate_command(const Airframe& af, double thrust_trim, EffectorVector& command) noexcept {
    unsigned mask = 0;
    for (int e = 0; e < kNumEffectors; ++e) {
        const double lim = af.actuators[e].limit;
        double lo = -lim, hi = lim;
        if (e == kThrust) {
            lo = std::max(0.0, thrust_trim - lim);
            hi = thrust_trim + lim;
        }
        const double v = command[e];
        if (!(v >= lo)) {  // also catches NaN
            command[e] = std::isnan(v) ? (e == kThrust ? thrust_trim : 0.0) : lo;
            mask |= 1U << e;
        } else if (v > hi) {
            command[e] = hi;
            mask |= 1U << e;
        }
    }
    return mask;
}

}  // namespace swarm::plant
