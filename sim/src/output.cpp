#include "swarm/sim/output.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "swarm/common/error.hpp"
#include "swarm/common/version.hpp"
#include "swarm/guidance/analysis.hpp"
#include "swarm/sim/engine.hpp"

namespace swarm::sim {

namespace {

// Shortest decimal that reads back to the same double.
void put(std::string& line, double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    line.append(buf, r.ptr);
}

void put_time(std::string& line, double t) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, t, std::chars_format::general, 12);
    line.append(buf, r.ptr);
}

std::ofstream open_out(const std::filesystem::path& file) {
    std::ofstream out(file);
    if (!out) throw RuntimeError(file.string() + ": cannot open for writing");
    return out;
}

nlohmann::json vec(const Eigen::Vector3d& v) { return nlohmann::json::array({v[0], v[1], v[2]}); }

// JSON number that is null when not finite (nlohmann would do it too; explicit for readers).
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json phase_params(const Phase& p) {
    const auto& q = p.params;
    return {{"name", p.name}, {"t_start", p.t_start}, {"mu", q.mu},   {"r", q.r},
            {"c_r", q.c_r},   {"l_r", q.l_r},         {"c_h", q.c_h}, {"c_e", q.c_e},
            {"l_e", q.l_e},   {"k", vec(q.k)},        {"u_x", q.u_x}};
}

}  // namespace

void write_trajectory_csv(const std::filesystem::path& file,
                          std::span<const guidance::Frame> frames) {
    auto out = open_out(file);
    out << "t,id,x,y,z,vx,vy,vz\n";
    std::string line;
    for (const auto& f : frames) {
        for (std::size_t i = 0; i < f.position.size(); ++i) {
            line.clear();
            put_time(line, f.t);
            line += ',';
            line += std::to_string(f.ids[i]);
            for (int c = 0; c < 3; ++c) {
                line += ',';
                put(line, f.position[i][c]);
            }
            for (int c = 0; c < 3; ++c) {
                line += ',';
                put(line, f.velocity[i][c]);
            }
            line += '\n';
            out << line;
        }
    }
    if (!out) throw RuntimeError(file.string() + ": write failed");
}

void write_telemetry_csv(const std::filesystem::path& file, std::span<const guidance::Frame> frames,
                         const std::vector<std::string>& names,
                         const std::vector<std::vector<std::vector<double>>>& telemetry) {
    auto out = open_out(file);
    out << "t,id";
    for (const auto& n : names) out << ',' << n;
    out << '\n';
    std::string line;
    for (std::size_t k = 0; k < frames.size() && k < telemetry.size(); ++k) {
        for (std::size_t i = 0; i < telemetry[k].size(); ++i) {
            line.clear();
            put_time(line, frames[k].t);
            line += ',';
            line += std::to_string(frames[k].ids[i]);
            for (const double v : telemetry[k][i]) {
                line += ',';
                put(line, v);
            }
            line += '\n';
            out << line;
        }
    }
    if (!out) throw RuntimeError(file.string() + ": write failed");
}

std::vector<guidance::Frame> read_trajectory_csv(const std::filesystem::path& file) {
    std::ifstream in(file);
    if (!in) throw RuntimeError(file.string() + ": cannot open");
    std::string line;
    std::getline(in, line);
    if (line.rfind("t,id,x,y,z,vx,vy,vz", 0) != 0) {
        throw RuntimeError(file.string() + ":1: expected header t,id,x,y,z,vx,vy,vz");
    }
    std::vector<guidance::Frame> frames;
    std::size_t line_no = 1;
    while (std::getline(in, line)) {
        ++line_no;
        if (line.empty()) continue;
        double v[8];
        const char* p = line.data();
        const char* end = line.data() + line.size();
        for (int c = 0; c < 8; ++c) {
            const auto r = std::from_chars(p, end, v[c]);
            if (r.ec != std::errc{} || (c < 7 && (r.ptr == end || *r.ptr != ','))) {
                throw RuntimeError(file.string() + ":" + std::to_string(line_no) +
                                   ": malformed row");
            }
            p = r.ptr + (c < 7 ? 1 : 0);
        }
        if (frames.empty() || frames.back().t != v[0]) {
            frames.emplace_back();
            frames.back().t = v[0];
        }
        auto& f = frames.back();
        f.ids.push_back(static_cast<std::uint32_t>(v[1]));
        f.position.emplace_back(v[2], v[3], v[4]);
        f.velocity.emplace_back(v[5], v[6], v[7]);
    }
    return frames;
}

void assign_origins(std::span<guidance::Frame> frames, const Scenario& scenario) {
    const Schedule schedule(scenario);
    for (auto& f : frames) {
        f.origin = schedule.formation_origin(std::llround(f.t / scenario.time.dt));
    }
}

nlohmann::json make_summary(
    const Scenario& scenario, std::span<const guidance::Frame> frames, const RunInfo& info,
    const std::vector<std::vector<std::pair<std::string, double>>>& vehicle_statistics) {
    using nlohmann::json;
    const auto windows = scenario.phase_windows();
    const auto metrics = guidance::compute_metrics(frames, windows, scenario.metrics);

    json j;
    j["scenario"] = scenario.name;
    j["scenario_file"] = scenario.source.string();
    j["seed"] = scenario.seed;
    j["init_seed"] = scenario.init_seed();
    j["engine"] = info.engine;
    j["version"] = std::string(kVersion);
    j["command_line"] = info.command_line;
    j["interrupted"] = info.interrupted;
    j["wall_time_s"] = info.wall_time_s;
    j["agents"] = scenario.agents.count;
    j["vehicle_model"] = scenario.vehicle.model;
    j["dt"] = scenario.time.dt;
    j["duration"] = scenario.time.duration;
    j["t_end"] = frames.empty() ? 0.0 : frames.back().t;
    j["frames"] = frames.size();

    json params;
    for (const auto& p : scenario.phases) params["phases"].push_back(phase_params(p));
    params["sensing_radius"] = num(scenario.network.sensing_radius);
    params["perturbation"] = {{"enabled", scenario.perturbation.enabled},
                              {"amplitude", scenario.perturbation.amplitude}};
    params["metrics"] = {{"radius_tol", scenario.metrics.radius_tol},
                         {"sigma_tol", scenario.metrics.sigma_tol},
                         {"speed_tol", scenario.metrics.speed_tol},
                         {"safety_distance", scenario.metrics.safety_distance},
                         {"settle_after", scenario.metrics.settle_after},
                         {"ring_gap", scenario.metrics.ring_gap}};
    j["parameters"] = params;

    j["phases"] = json::array();
    for (std::size_t pi = 0; pi < metrics.phases.size() && pi < windows.size(); ++pi) {
        const auto& m = metrics.phases[pi];
        const auto& pp = windows[pi].params;
        json p;
        p["name"] = m.name;
        p["t_start"] = m.t_start;
        p["t_end"] = m.t_end;
        p["rings"] = json::array();
        for (const auto& r : m.rings) {
            p["rings"].push_back(
                {{"radius", r.radius}, {"count", r.count}, {"normal", vec(r.normal)}});
        }
        p["expected_radii"] = m.expected_radii;
        // The analysis of the phase's parameters, independent of the run (swarm check).
        p["stable_radii"] = guidance::stable_radii(pp);
        const auto bif = guidance::classify_bifurcation(pp);
        p["mu_c"] = num(bif.mu_c);
        p["subcritical"] = bif.subcritical;
        p["regime"] = bif.regime == guidance::Regime::kDoubleRing   ? "double_ring"
                      : bif.regime == guidance::Regime::kHysteresis ? "hysteresis"
                                                                    : "single_ring";
        p["k"] = vec(pp.k);
        p["u_x"] = pp.u_x;
        p["max_abs_sigma"] = num(m.max_abs_sigma);
        p["max_radius_error"] = num(m.max_radius_error);
        p["max_speed_dev"] = num(m.max_speed_dev);
        p["min_separation"] = num(m.min_separation);
        p["separation_violations"] = m.separation_violations;
        p["energy_start"] = num(m.energy_start);
        p["energy_end"] = num(m.energy_end);
        p["energy_drop"] = num(m.energy_start - m.energy_end);
        p["converged"] = m.converged;
        p["t_converge"] = num(m.t_converge);
        p["order"] = num(m.order);
        p["safety"] = num(m.safety);
        p["union"] = num(m.union_);
        p["connectivity"] = num(m.connectivity);
        p["mean_neighbours"] = num(m.mean_neighbours);
        p["frames"] = m.frames;
        j["phases"].push_back(p);
    }
    const auto& g = metrics.global;
    j["global"] = {{"min_separation", num(g.min_separation)},
                   {"min_separation_after_1s", num(g.min_separation_after_1s)},
                   {"max_speed", num(g.max_speed)},
                   {"max_speed_dev", num(g.max_speed_dev)}};
    const auto& c = scenario.constraints;
    j["constraints"] = {
        {"max_speed_dev", num(c.max_speed_dev)},
        {"min_separation", c.min_separation},
        {"speed_ok", !(g.max_speed_dev > c.max_speed_dev)},
        {"separation_ok_after_1s", !(g.min_separation_after_1s < c.min_separation)}};

    // Vehicle statistics: mean and max over agents, keyed by the statistic's name.
    std::map<std::string, std::pair<double, double>> acc;  // name -> (sum, max)
    std::map<std::string, int> count;
    for (const auto& agent : vehicle_statistics) {
        for (const auto& [name, value] : agent) {
            auto [it, fresh] = acc.try_emplace(name, 0.0, -std::numeric_limits<double>::infinity());
            it->second.first += value;
            it->second.second = std::max(it->second.second, value);
            ++count[name];
        }
    }
    j["vehicle"] = json::object();
    for (const auto& [name, sm] : acc) {
        j["vehicle"][name] = {{"mean", num(sm.first / count[name])}, {"max", num(sm.second)}};
    }
    for (const auto& [key, value] : info.extra.items()) j[key] = value;
    return j;
}

void write_json(const std::filesystem::path& file, const nlohmann::json& json) {
    auto out = open_out(file);
    // Strings may come from a recording (vendor, command line, scenario name): invalid UTF-8
    // is replaced (U+FFFD), not an exception (found by fuzzing the recording reader).
    out << json.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
    if (!out) throw RuntimeError(file.string() + ": write failed");
}

}  // namespace swarm::sim
