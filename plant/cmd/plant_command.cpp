// `swarm plant AIRFRAME [--speed V] [--json]`: trim, linear models (Eqs. 22-23), modes, the
// rank test of Eq. (30) and the placed closed-loop poles of Eq. (31).
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>

#include "swarm/app/command.hpp"
#include "swarm/common/error.hpp"
#include "swarm/plant/six_dof.hpp"

namespace {

using namespace swarm::plant;
constexpr double kDeg = 180.0 / std::numbers::pi;

struct Options {
    std::string airframe;
    double speed = 0.0;
    bool json = false;
};

nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
    nlohmann::json rows = nlohmann::json::array();
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
        nlohmann::json row = nlohmann::json::array();
        for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
        rows.push_back(row);
    }
    return rows;
}

nlohmann::json modes_json(const std::vector<Mode>& modes) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& m : modes) {
        out.push_back({{"name", m.name},
                       {"eigenvalue", {m.eigenvalue.real(), m.eigenvalue.imag()}},
                       {"damping", m.damping},
                       {"frequency_rad_s", m.frequency}});
    }
    return out;
}

nlohmann::json servo_json(const ServoDesign& d) {
    nlohmann::json poles = nlohmann::json::array();
    for (std::size_t i = 0; i < d.placement.requested.size(); ++i) {
        poles.push_back(
            {{"requested", {d.placement.requested[i].real(), d.placement.requested[i].imag()}},
             {"achieved", {d.placement.achieved[i].real(), d.placement.achieved[i].imag()}}});
    }
    return {
        {"outputs", d.outputs},
        {"rank_test",
         {{"rank", d.rank}, {"required", d.rank_required}, {"passed", d.rank == d.rank_required}}},
        {"K1", matrix_json(d.k1)},
        {"K2", matrix_json(d.k2)},
        {"closed_loop_poles", poles},
        {"max_relative_pole_error", d.placement.max_relative_error},
        {"eigenvector_condition", d.placement.eigenvector_condition}};
}

nlohmann::json model_json(const LinearModel& m, const std::vector<Mode>& modes,
                          const ServoDesign& d) {
    nlohmann::json states = nlohmann::json::array(), inputs = nlohmann::json::array();
    for (std::size_t i = 0; i < m.states.size(); ++i) {
        states.push_back({{"name", m.states[i]}, {"unit", m.state_units[i]}});
    }
    for (std::size_t i = 0; i < m.inputs.size(); ++i) {
        inputs.push_back({{"name", m.inputs[i]}, {"unit", m.input_units[i]}});
    }
    return {{"A", matrix_json(m.a)}, {"B", matrix_json(m.b)},      {"states", states},
            {"inputs", inputs},      {"modes", modes_json(modes)}, {"controller", servo_json(d)}};
}

void print_matrix(std::ostringstream& os, const std::string& title, const Eigen::MatrixXd& m,
                  const std::vector<std::string>& rows, const std::vector<std::string>& cols) {
    os << title << "\n" << std::string(14, ' ');
    char buf[64];
    for (const auto& c : cols) {
        std::snprintf(buf, sizeof buf, "%12s", c.c_str());
        os << buf;
    }
    os << "\n";
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
        std::snprintf(buf, sizeof buf, "  %-12s", rows[static_cast<std::size_t>(i)].c_str());
        os << buf;
        for (Eigen::Index j = 0; j < m.cols(); ++j) {
            std::snprintf(buf, sizeof buf, "%12.5g", m(i, j));
            os << buf;
        }
        os << "\n";
    }
}

void print_channel(std::ostringstream& os, const std::string& title, const LinearModel& m,
                   const std::vector<Mode>& modes, const ServoDesign& d) {
    std::vector<std::string> sn, in;
    for (std::size_t i = 0; i < m.states.size(); ++i) {
        sn.push_back(m.states[i] + " [" + m.state_units[i] + "]");
    }
    for (std::size_t i = 0; i < m.inputs.size(); ++i) {
        in.push_back(m.inputs[i] + " [" + m.input_units[i] + "]");
    }
    os << "\n== " << title << " ==\n";
    print_matrix(os, "A (rows: d/dt of state; SI units per state)", m.a, sn, m.states);
    print_matrix(os, "B", m.b, sn, m.inputs);
    os << "inputs: ";
    for (const auto& s : in) os << s << "  ";
    os << "\nmodes:\n";
    char buf[160];
    for (const auto& mo : modes) {
        std::snprintf(buf, sizeof buf, "  %-22s %10.4f %+10.4fi  zeta %7.3f  omega_n %8.4f rad/s\n",
                      mo.name.c_str(), mo.eigenvalue.real(), mo.eigenvalue.imag(), mo.damping,
                      mo.frequency);
        os << buf;
    }
    os << "controller (outputs";
    for (const auto& o : d.outputs) os << " " << o;
    os << "): rank [A B; C 0] = " << d.rank << ", n + p = " << d.rank_required
       << (d.rank == d.rank_required ? " (Eq. 30 passed)" : " (FAILED)") << "\n";
    print_matrix(os, "K1", d.k1, m.inputs, m.states);
    print_matrix(os, "K2", d.k2, m.inputs, d.outputs);
    os << "closed-loop poles (requested -> achieved):\n";
    for (std::size_t i = 0; i < d.placement.requested.size(); ++i) {
        std::snprintf(buf, sizeof buf, "  %9.4f %+9.4fi -> %9.4f %+9.4fi\n",
                      d.placement.requested[i].real(), d.placement.requested[i].imag(),
                      d.placement.achieved[i].real(), d.placement.achieved[i].imag());
        os << buf;
    }
    std::snprintf(buf, sizeof buf, "  max relative error %.3g, eigenvector condition %.3g\n",
                  d.placement.max_relative_error, d.placement.eigenvector_condition);
    os << buf;
}

int run(const Options& o) {
    const Airframe af = load_airframe(o.airframe);
    const double speed = o.speed > 0.0 ? o.speed : af.trim_speed;
    const auto d = design_plant(af, speed);
    const Trim& t = d->trim;
    if (o.json) {
        nlohmann::json j;
        j["airframe"] = {{"name", af.name}, {"file", af.file}, {"source", af.source}};
        j["trim"] = {{"speed_m_s", t.speed},
                     {"alpha_rad", t.alpha},
                     {"alpha_deg", t.alpha * kDeg},
                     {"theta_rad", t.alpha},
                     {"elevator_rad", t.elevator},
                     {"elevator_deg", t.elevator * kDeg},
                     {"thrust_n", t.thrust},
                     {"u0_m_s", t.u0},
                     {"w0_m_s", t.w0},
                     {"cl", t.cl},
                     {"cd", t.cd},
                     {"residual", t.residual},
                     {"iterations", t.iterations}};
        j["linearisation"] = {{"relative_step", d->lin.step},
                              {"step_check", d->lin.step_check},
                              {"long_lat_coupling", d->lin.coupling}};
        j["longitudinal"] =
            model_json(d->lin.longitudinal, d->lin.longitudinal_modes, d->longitudinal);
        j["lateral"] = model_json(d->lin.lateral, d->lin.lateral_modes, d->lateral);
        std::printf("%s\n", j.dump(2).c_str());
        return swarm::kExitOk;
    }
    std::ostringstream os;
    char buf[400];
    os << "airframe " << af.name << " (" << af.file << ")\nsource: " << af.source << "\n\n";
    std::snprintf(buf, sizeof buf,
                  "trim (straight and level, V = %.3f m/s): alpha = theta = %.4f deg, "
                  "delta_e = %.4f deg, T = %.4f N\n  u0 = %.4f m/s, w0 = %.4f m/s, CL = %.4f, "
                  "CD = %.4f, residual |xdot| = %.2e (%d Newton iterations)\n",
                  t.speed, t.alpha * kDeg, t.elevator * kDeg, t.thrust, t.u0, t.w0, t.cl, t.cd,
                  t.residual, t.iterations);
    os << buf;
    std::snprintf(buf, sizeof buf,
                  "linearisation: central differences, relative step %.1e; |J(h) - J(h/4)| "
                  "check %.2e; long/lat coupling %.2e\n",
                  d->lin.step, d->lin.step_check, d->lin.coupling);
    os << buf;
    print_channel(os, "longitudinal (Eq. 22)", d->lin.longitudinal, d->lin.longitudinal_modes,
                  d->longitudinal);
    print_channel(os, "lateral (Eq. 23)", d->lin.lateral, d->lin.lateral_modes, d->lateral);
    std::printf("%s", os.str().c_str());
    return swarm::kExitOk;
}

const swarm::app::CommandRegistrar kRegistrar{
    "plant", "Trim, linearise and design the servo controller of an airframe (paper Sec. IV)",
    [](CLI::App& cmd) {
        auto opts = std::make_shared<Options>();
        cmd.add_option("airframe", opts->airframe,
                       "Airframe YAML (e.g. plant/airframes/"
                       "ultrastick25e.yaml)")
            ->required();
        cmd.add_option("--speed", opts->speed, "Trim speed [m/s] (default: the file's trim.speed)")
            ->check(swarm::app::finite_range(1.0, 200.0));
        cmd.add_flag("--json", opts->json, "Print JSON instead of text");
        return [opts] { return run(*opts); };
    }};

}  // namespace
