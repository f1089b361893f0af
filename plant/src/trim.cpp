#include "swarm/plant/trim.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "swarm/common/error.hpp"

namespace swarm::plant {

namespace {

AircraftState trim_state(const Airframe& af, double speed, double alpha, double de, double thrust,
                         EffectorVector& command) {
    (void)af;
    AircraftState x = AircraftState::Zero();
    x[kU] = speed * std::cos(alpha);
    x[kW] = speed * std::sin(alpha);
    x[kTheta] = alpha;
    x[kDe] = de;
    x[kT] = thrust;
    command = EffectorVector::Zero();
    command[kElevator] = de;
    command[kThrust] = thrust;
    return x;
}

Eigen::Vector3d trim_residual(const Airframe& af, double speed, const Eigen::Vector3d& z) {
    EffectorVector cmd;
    const AircraftState x = trim_state(af, speed, z[0], z[1], z[2], cmd);
    const AircraftState xd = aircraft_derivatives(af, x, cmd);
    return {xd[kU], xd[kW], xd[kQ]};
}

Mode make_mode(std::string name, std::complex<double> lambda) {
    Mode m;
    m.name = std::move(name);
    m.eigenvalue = lambda;
    m.frequency = std::abs(lambda);
    m.damping = m.frequency > 0.0 ? -lambda.real() / m.frequency : 0.0;
    return m;
}

std::vector<std::complex<double>> eigenvalues(const Eigen::MatrixXd& a) {
    Eigen::EigenSolver<Eigen::MatrixXd> es(a, false);
    std::vector<std::complex<double>> out;
    for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) out.push_back(es.eigenvalues()[i]);
    std::sort(out.begin(), out.end(), [](auto p, auto q) {
        if (std::abs(p) != std::abs(q)) return std::abs(p) > std::abs(q);
        return p.imag() > q.imag();
    });
    return out;
}

// Actuator rows of the models contain only their diagonal (-bandwidth), so the eigenvalues are
// those of the rigid-body block plus the actuator diagonals: identify them structurally.
void append_actuator_modes(const LinearModel& m, int first_actuator, std::vector<Mode>& modes) {
    for (int i = first_actuator; i < m.a.rows(); ++i) {
        modes.push_back(make_mode(m.states[static_cast<std::size_t>(i)] + " lag",
                                  {m.a(i, i), 0.0}));
    }
}

LinearModel extract(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const int* states,
                    int n, const int* inputs, int m) {
    LinearModel lm;
    lm.a.resize(n, n);
    lm.b.resize(n, m);
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) lm.a(i, j) = a(states[i], states[j]);
        for (int j = 0; j < m; ++j) lm.b(i, j) = b(states[i], inputs[j]);
    }
    return lm;
}

}  // namespace

Trim trim_level_flight(const Airframe& af, double speed) {
    if (!(speed > 0.0)) throw ConfigError("trim: speed must be > 0 m/s");
    const double qbar_s = 0.5 * af.air_density * speed * speed * af.wing_area;
    const double cl_req = af.mass * af.gravity / qbar_s;
    Eigen::Vector3d z((cl_req - af.aero.cl0) / af.aero.cl_alpha, 0.0,
                      qbar_s * (af.aero.cd0 + af.aero.cd_k * std::pow(cl_req - af.aero.cd_cl_min, 2)));
    Trim t;
    t.speed = speed;
    Eigen::Vector3d r = trim_residual(af, speed, z);
    int it = 0;
    for (; it < 50 && r.norm() > 1e-13; ++it) {
        Eigen::Matrix3d jac;
        const Eigen::Vector3d h(1e-7, 1e-7, 1e-6);
        for (int j = 0; j < 3; ++j) {
            Eigen::Vector3d zp = z, zm = z;
            zp[j] += h[j];
            zm[j] -= h[j];
            jac.col(j) = (trim_residual(af, speed, zp) - trim_residual(af, speed, zm)) / (2 * h[j]);
        }
        Eigen::Vector3d dz = jac.fullPivLu().solve(-r);
        // Damp large steps (angles by 0.1 rad, thrust by 10 N) so Newton stays in the basin.
        const double scale = std::max({1.0, std::abs(dz[0]) / 0.1, std::abs(dz[1]) / 0.1,
                                       std::abs(dz[2]) / 10.0});
        z += dz / scale;
        r = trim_residual(af, speed, z);
    }
    t.iterations = it;
    EffectorVector cmd;
    t.state = trim_state(af, speed, z[0], z[1], z[2], cmd);
    t.command = cmd;
    AirData air;
    const AircraftState xd = aircraft_derivatives(af, t.state, cmd, &air);
    t.residual = xd.segment<kNumAircraftStates - 3>(kU).norm();
    t.alpha = z[0];
    t.elevator = z[1];
    t.thrust = z[2];
    t.u0 = t.state[kU];
    t.w0 = t.state[kW];
    t.cl = air.cl;
    t.cd = air.cd;
    std::ostringstream why;
    if (!std::isfinite(t.residual) || t.residual > 1e-8) {
        why << "no convergence (residual " << t.residual << ")";
    } else if (std::abs(t.alpha) > 0.35) {
        why << "trim angle of attack " << t.alpha * 180 / std::numbers::pi
            << " deg beyond the linear lift range (|alpha| <= 20 deg)";
    } else if (std::abs(t.elevator) > af.actuators[kElevator].limit) {
        why << "trim elevator " << t.elevator * 180 / std::numbers::pi << " deg beyond its limit";
    } else if (t.thrust <= 0.0) {
        why << "trim thrust " << t.thrust << " N is not positive";
    }
    if (!why.str().empty()) {
        throw ConfigError(af.file + ": trim at " + std::to_string(speed) + " m/s: " + why.str());
    }
    return t;
}

Linearisation linearise(const Airframe& af, const Trim& trim, double step) {
    auto jacobians = [&](double h, Eigen::MatrixXd& a, Eigen::MatrixXd& b) {
        a.resize(kNumAircraftStates, kNumAircraftStates);
        b.resize(kNumAircraftStates, kNumEffectors);
        for (int j = 0; j < kNumAircraftStates; ++j) {
            const double dh = h * std::max(1.0, std::abs(trim.state[j]));
            AircraftState xp = trim.state, xm = trim.state;
            xp[j] += dh;
            xm[j] -= dh;
            a.col(j) = (aircraft_derivatives(af, xp, trim.command) -
                        aircraft_derivatives(af, xm, trim.command)) / (2 * dh);
        }
        for (int j = 0; j < kNumEffectors; ++j) {
            const double dh = h * std::max(1.0, std::abs(trim.command[j]));
            EffectorVector up = trim.command, um = trim.command;
            up[j] += dh;
            um[j] -= dh;
            b.col(j) = (aircraft_derivatives(af, trim.state, up) -
                        aircraft_derivatives(af, trim.state, um)) / (2 * dh);
        }
    };
    Linearisation lin;
    lin.step = step;
    jacobians(step, lin.a_full, lin.b_full);
    Eigen::MatrixXd a2, b2;
    jacobians(step / 4.0, a2, b2);
    auto rel = [](const Eigen::MatrixXd& p, const Eigen::MatrixXd& q) {
        return ((p - q).array().abs() / (1.0 + p.array().abs())).maxCoeff();
    };
    lin.step_check = std::max(rel(lin.a_full, a2), rel(lin.b_full, b2));

    lin.longitudinal = extract(lin.a_full, lin.b_full, kLongStates, 6, kLongInputs, 2);
    lin.longitudinal.states = {"u", "w", "q", "theta", "delta_e", "delta_t"};
    lin.longitudinal.state_units = {"m/s", "m/s", "rad/s", "rad", "rad", "N"};
    lin.longitudinal.inputs = {"delta_e_cmd", "delta_t_cmd"};
    lin.longitudinal.input_units = {"rad", "N"};
    lin.lateral = extract(lin.a_full, lin.b_full, kLatStates, 7, kLatInputs, 2);
    lin.lateral.states = {"v", "p", "r", "phi", "psi", "delta_a", "delta_r"};
    lin.lateral.state_units = {"m/s", "rad/s", "rad/s", "rad", "rad", "rad", "rad"};
    lin.lateral.inputs = {"delta_a_cmd", "delta_r_cmd"};
    lin.lateral.input_units = {"rad", "rad"};

    double coupling = 0.0;
    for (int i : kLongStates) {
        for (int j : kLatStates) {
            coupling = std::max({coupling, std::abs(lin.a_full(i, j)), std::abs(lin.a_full(j, i))});
        }
        for (int j : kLatInputs) coupling = std::max(coupling, std::abs(lin.b_full(i, j)));
    }
    for (int i : kLatStates) {
        for (int j : kLongInputs) coupling = std::max(coupling, std::abs(lin.b_full(i, j)));
    }
    lin.coupling = coupling;
    lin.longitudinal_modes = identify_longitudinal_modes(lin.longitudinal);
    lin.lateral_modes = identify_lateral_modes(lin.lateral);
    return lin;
}

std::vector<Mode> identify_longitudinal_modes(const LinearModel& m) {
    // Rigid-body block (u, w, q, theta): two pairs; the faster is the short period.
    const auto ev = eigenvalues(m.a.topLeftCorner(4, 4));
    std::vector<Mode> modes;
    for (std::size_t i = 0; i < ev.size(); ++i) {
        modes.push_back(make_mode(i < 2 ? "short period" : "phugoid", ev[i]));
    }
    append_actuator_modes(m, 4, modes);
    return modes;
}

std::vector<Mode> identify_lateral_modes(const LinearModel& m) {
    // (v, p, r, phi) block: roll subsidence (fast real), Dutch roll (pair), spiral (slow real).
    // psi has a zero column (nothing depends on heading): its mode is the diagonal entry, ~0.
    const auto ev = eigenvalues(m.a.topLeftCorner(4, 4));
    std::vector<Mode> modes;
    std::vector<std::complex<double>> real_ones, pair;
    for (auto l : ev) {
        (std::abs(l.imag()) > 1e-9 ? pair : real_ones).push_back(l);
    }
    if (pair.size() == 2 && real_ones.size() == 2) {
        modes.push_back(make_mode("roll subsidence", real_ones[0]));
        modes.push_back(make_mode("Dutch roll", pair[0]));
        modes.push_back(make_mode("Dutch roll", pair[1]));
        modes.push_back(make_mode("spiral", real_ones[1]));
    } else {  // all real (no oscillatory Dutch roll): order by speed
        modes.push_back(make_mode("roll subsidence", ev[0]));
        modes.push_back(make_mode("Dutch roll", ev[1]));
        modes.push_back(make_mode("Dutch roll", ev[2]));
        modes.push_back(make_mode("spiral", ev[3]));
    }
    modes.push_back(make_mode("heading", {m.a(4, 4), 0.0}));
    append_actuator_modes(m, 5, modes);
    return modes;
}

}  // namespace swarm::plant
