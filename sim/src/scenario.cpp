#include "swarm/sim/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <variant>

#include "swarm/common/error.hpp"
#include "swarm/common/file.hpp"
#include "swarm/common/yaml.hpp"

namespace swarm::sim {

namespace {

using Value = std::variant<double, std::int64_t, bool, std::string, Eigen::Vector3d>;

enum class Kind { kNumber, kInteger, kBool, kString, kVec3, kEnum, kPath };

struct Range {
    double lo = -kInf;
    double hi = kInf;
    bool lo_open = false;
    bool hi_open = false;
    [[nodiscard]] bool contains(double v) const {
        return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    }
};

std::string fmt_num(double v) {
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

std::string fmt_range(const Range& r) {
    return std::string(r.lo_open ? "(" : "[") + fmt_num(r.lo) + ", " + fmt_num(r.hi) +
           (r.hi_open ? ")" : "]");
}

std::string fmt_value(const Value& v) {
    struct V {
        std::string operator()(double d) const { return fmt_num(d); }
        std::string operator()(std::int64_t i) const { return std::to_string(i); }
        std::string operator()(bool b) const { return b ? "true" : "false"; }
        std::string operator()(const std::string& s) const { return s.empty() ? "\"\"" : s; }
        std::string operator()(const Eigen::Vector3d& x) const {
            return "[" + fmt_num(x[0]) + ", " + fmt_num(x[1]) + ", " + fmt_num(x[2]) + "]";
        }
    };
    return std::visit(V{}, v);
}

// Setters and getters act on the scenario (global fields) or on one phase (phases[] fields).
using SetFn = std::function<void(Scenario&, Phase&, const Value&)>;
using GetFn = std::function<Value(const Scenario&, const Phase&)>;

struct Spec {
    std::string path;
    Kind kind;
    std::string unit;
    Range range;
    std::vector<std::string> choices;
    std::string description;
    SetFn set;
    GetFn get;
    std::string default_override;  // default text when the getter's default is not meaningful
};

double num(const Value& v) { return std::get<double>(v); }

// Helpers that build specs for member pointers.
Spec number(std::string path, std::string unit, Range range, std::string description,
            std::function<double&(Scenario&, Phase&)> ref) {
    return Spec{std::move(path),
                Kind::kNumber,
                std::move(unit),
                range,
                {},
                std::move(description),
                [ref](Scenario& s, Phase& p, const Value& v) { ref(s, p) = num(v); },
                [ref](const Scenario& s, const Phase& p) -> Value {
                    return ref(const_cast<Scenario&>(s), const_cast<Phase&>(p));
                },
                {}};
}

#define SCN(member) [](Scenario& s, Phase&) -> double& { return s.member; }
#define PHS(member) [](Scenario&, Phase& p) -> double& { return p.params.member; }

const Range kPositiveLength{0.0, 1e6, true, false};  // (0, 1e6] m
const Range kNonNegative{0.0, 1e6};                  // [0, 1e6]
const Range kProbability{0.0, 1.0};

/// A string field of the scenario (free text, enum or path).
void add_text(std::vector<Spec>& v, std::string path, std::string description,
              std::function<std::string&(Scenario&)> ref, Kind kind = Kind::kString,
              std::vector<std::string> choices = {}) {
    v.push_back(Spec{
        std::move(path),
        kind,
        "-",
        {},
        std::move(choices),
        std::move(description),
        [ref](Scenario& s, Phase&, const Value& x) { ref(s) = std::get<std::string>(x); },
        [ref](const Scenario& s, const Phase&) -> Value { return ref(const_cast<Scenario&>(s)); },
        {}});
}

/// A boolean field of the scenario.
void add_flag(std::vector<Spec>& v, std::string path, std::string description,
              std::function<bool&(Scenario&)> ref) {
    v.push_back(Spec{
        std::move(path),
        Kind::kBool,
        "-",
        {},
        {},
        std::move(description),
        [ref](Scenario& s, Phase&, const Value& x) { ref(s) = std::get<bool>(x); },
        [ref](const Scenario& s, const Phase&) -> Value { return ref(const_cast<Scenario&>(s)); },
        {}});
}

/// A vector field of the scenario or of a phase.
void add_vec3(std::vector<Spec>& v, std::string path, std::string unit, Range range,
              std::string description, std::function<Eigen::Vector3d&(Scenario&, Phase&)> ref) {
    v.push_back(Spec{
        std::move(path),
        Kind::kVec3,
        std::move(unit),
        range,
        {},
        std::move(description),
        [ref](Scenario& s, Phase& p, const Value& x) { ref(s, p) = std::get<Eigen::Vector3d>(x); },
        [ref](const Scenario& s, const Phase& p) -> Value {
            return ref(const_cast<Scenario&>(s), const_cast<Phase&>(p));
        },
        {}});
}

void add_general_specs(std::vector<Spec>& v) {
    add_text(v, "name", "scenario name (recorded in summary.json)",
             [](Scenario& s) -> std::string& { return s.name; });
    v.back().default_override = "file stem";
    add_text(v, "description", "free text",
             [](Scenario& s) -> std::string& { return s.description; });
    v.push_back(Spec{
        "seed",
        Kind::kInteger,
        "-",
        Range{0, 9.2e18},
        {},
        "run seed (initial conditions unless agents.init.seed, perturbations); "
        "--seed overrides it",
        [](Scenario& s, Phase&, const Value& x) {
            s.seed = static_cast<std::uint64_t>(std::get<std::int64_t>(x));
        },
        [](const Scenario& s, const Phase&) -> Value { return static_cast<std::int64_t>(s.seed); },
        {}});
}

void add_agents_specs(std::vector<Spec>& v) {
    v.push_back(Spec{"agents.count",
                     Kind::kInteger,
                     "-",
                     Range{1, 100000},
                     {},
                     "number of agents (ids 0..count-1)",
                     [](Scenario& s, Phase&, const Value& x) {
                         s.agents.count = static_cast<int>(std::get<std::int64_t>(x));
                     },
                     [](const Scenario& s, const Phase&) -> Value {
                         return static_cast<std::int64_t>(s.agents.count);
                     },
                     {}});
    add_text(v, "agents.init.generator",
             "initial-condition generator: positions uniform in the box, "
             "rejecting any closer than min_separation to an earlier one",
             [](Scenario& s) -> std::string& { return s.agents.init.generator; }, Kind::kEnum,
             {"uniform_box"});
    add_vec3(v, "agents.init.box_min", "m", Range{-1e5, 1e5},
             "lower corner of the initial box, formation frame at t = 0 (= world at t = 0)",
             [](Scenario& s, Phase&) -> Eigen::Vector3d& { return s.agents.init.box_min; });
    add_vec3(v, "agents.init.box_max", "m", Range{-1e5, 1e5},
             "upper corner of the initial box (each component > box_min's)",
             [](Scenario& s, Phase&) -> Eigen::Vector3d& { return s.agents.init.box_max; });
    add_vec3(v, "agents.init.velocity", "m/s", Range{-1e3, 1e3},
             "initial velocity of every agent, world frame (sets the heading of 6-DOF models)",
             [](Scenario& s, Phase&) -> Eigen::Vector3d& { return s.agents.init.velocity; });
    v.push_back(number("agents.init.speed", "m/s", Range{-1e3, 1e3},
                       "shorthand for velocity = [speed, 0, 0] (give one of the two)",
                       [](Scenario& s, Phase&) -> double& { return s.agents.init.velocity[0]; }));
    v.back().set = [](Scenario& s, Phase&, const Value& x) {
        s.agents.init.velocity = Eigen::Vector3d(num(x), 0.0, 0.0);
    };
    v.push_back(number("agents.init.min_separation", "m", Range{0, 1e3},
                       "minimum distance between any two initial positions",
                       SCN(agents.init.min_separation)));
    v.push_back(Spec{"agents.init.seed",
                     Kind::kInteger,
                     "-",
                     Range{0, 9.2e18},
                     {},
                     "seed of the initial-condition generator",
                     [](Scenario& s, Phase&, const Value& x) {
                         s.agents.init.seed = static_cast<std::uint64_t>(std::get<std::int64_t>(x));
                     },
                     [](const Scenario& s, const Phase&) -> Value {
                         return static_cast<std::int64_t>(s.init_seed());
                     },
                     "run seed"});
}

void add_vehicle_specs(std::vector<Spec>& v) {
    add_text(v, "vehicle.model", "vehicle model",
             [](Scenario& s) -> std::string& { return s.vehicle.model; }, Kind::kEnum,
             {"pointmass", "linear6dof", "nonlinear6dof"});
    add_text(
        v, "vehicle.airframe", "airframe YAML of the 6-DOF models, relative to the scenario file",
        [](Scenario& s) -> std::string& { return s.vehicle.airframe; }, Kind::kPath);
    v.push_back(number("vehicle.trim_speed", "m/s", Range{0, 1e3, true},
                       "trim speed V_trim of the 6-DOF models", SCN(vehicle.trim_speed)));
}

void add_time_specs(std::vector<Spec>& v) {
    v.push_back(number("time.dt", "s", Range{1e-6, 1},
                       "fixed integration step (RK4 "
                       "for the point mass)",
                       SCN(time.dt)));
    v.push_back(number("time.duration", "s", Range{0, 1e6, true},
                       "simulated time (--duration overrides it)", SCN(time.duration)));
    v.push_back(number("time.output_interval", "s", Range{0, 1e4, true},
                       "spacing of output frames, rounded to a multiple of dt (>= dt)",
                       SCN(time.output_interval)));
}

void add_phases_specs(std::vector<Spec>& v) {
    v.push_back(Spec{"phases[].name",
                     Kind::kString,
                     "-",
                     {},
                     {},
                     "phase name",
                     [](Scenario&, Phase& p, const Value& x) { p.name = std::get<std::string>(x); },
                     [](const Scenario&, const Phase& p) -> Value { return p.name; },
                     "A, B, C, ..."});
    v.push_back(number("phases[].t_start", "s", Range{0, 1e6},
                       "start time; 0 for the first phase, strictly increasing, "
                       "required after the first",
                       [](Scenario&, Phase& p) -> double& { return p.t_start; }));
    v.push_back(
        number("phases[].mu", "-", Range{-10, 10}, "bifurcation parameter mu (Eq. 14)", PHS(mu)));
    v.push_back(number("phases[].r", "m", Range{0, 1e4, true}, "ring radius r (Eq. 14)", PHS(r)));
    v.push_back(number("phases[].c_r", "m^2/s", Range{0, 1e4}, "repulsion amplitude C_r (Eq. 12)",
                       PHS(c_r)));
    v.push_back(number("phases[].l_r", "m", Range{0, 1e3, true}, "repulsion length L_r (Eq. 12)",
                       PHS(l_r)));
    v.push_back(number("phases[].c_h", "m/s", Range{0, 1e3}, "hyperbolic amplitude C_h (Eq. 14)",
                       PHS(c_h)));
    v.push_back(number("phases[].c_e", "m^2/s", Range{0, 1e4}, "exponential amplitude C_e (Eq. 14)",
                       PHS(c_e)));
    v.push_back(number("phases[].l_e", "m^2", Range{0, 1e4, true},
                       "exponential length L_e (Eq. 14)", PHS(l_e)));
    add_vec3(v, "phases[].k", "-", Range{-10, 10},
             "formation vector k = [a, b, c] (Eq. 17); "
             "[1,0,0]: ring in the y-z plane, [0,0,1]: x-y plane, [0,0,0]: sphere",
             [](Scenario&, Phase& p) -> Eigen::Vector3d& { return p.params.k; });
    v.push_back(number("phases[].u_x", "m/s", Range{-100, 100},
                       "formation speed along world x, u_c = [u_x, 0, 0] (Eq. 18)", PHS(u_x)));
}

void add_perturbation_specs(std::vector<Spec>& v) {
    add_flag(v, "perturbation.enabled", "displace every agent at each phase switch (errata item 8)",
             [](Scenario& s) -> bool& { return s.perturbation.enabled; });
    v.push_back(number("perturbation.amplitude", "m", Range{0, 10},
                       "length of the displacement; its direction is uniform on the "
                       "sphere, seeded by (run seed, agent id, phase index)",
                       SCN(perturbation.amplitude)));
}

void add_constraints_specs(std::vector<Spec>& v) {
    v.push_back(number("constraints.max_speed_dev", "m/s", Range{0, kInf, true},
                       "limit on |xdot - u_c| the parameters are designed for",
                       SCN(constraints.max_speed_dev)));
    v.push_back(number("constraints.min_separation", "m", Range{0, 1e3},
                       "required minimum pairwise separation |x_ij|_min",
                       SCN(constraints.min_separation)));
}

void add_network_specs(std::vector<Spec>& v) {
    v.push_back(number("network.sensing_radius", "m", Range{0, kInf, true},
                       "repulsion uses neighbours within this distance ('inf': all)",
                       SCN(network.sensing_radius)));
    v.push_back(number("network.state_rate_hz", "Hz", Range{0, 1e4, true},
                       "state publication rate (distributed runs)", SCN(network.state_rate_hz)));
    v.push_back(number("network.stale_timeout", "s", Range{0, 1e4},
                       "peer states older than this are ignored (distributed runs)",
                       SCN(network.stale_timeout)));
    add_flag(v, "network.dead_reckoning",
             "extrapolate each neighbour's last state by its velocity and age (mitigation)",
             [](Scenario& s) -> bool& { return s.network.dead_reckoning; });
    add_flag(v, "network.interest.enabled",
             "interest management: full-rate states only from agents within sensing_radius + "
             "margin of the latest beacons (docs/middleware.md)",
             [](Scenario& s) -> bool& { return s.network.interest.enabled; });
    v.push_back(number("network.interest.margin", "m", Range{-1, 1e4},
                       "extra distance beyond sensing_radius; -1: auto = 2 max_speed_dev "
                       "(1/beacon_rate_hz + discovery_delay + latency + jitter)",
                       SCN(network.interest.margin)));
    v.back().default_override = "-1 (auto)";
    v.push_back(number("network.interest.hysteresis", "m", kNonNegative,
                       "an agent leaves the interest set beyond radius + margin + hysteresis",
                       SCN(network.interest.hysteresis)));
    v.push_back(number("network.interest.beacon_rate_hz", "Hz", Range{0, 1e4, true},
                       "rate of the all-to-all beacon (position, velocity); <= state_rate_hz",
                       SCN(network.interest.beacon_rate_hz)));
    v.push_back(number("network.interest.discovery_delay", "s", Range{0, 60},
                       "a beacon is used this long after its step (time to reach everyone "
                       "and to re-subscribe)",
                       SCN(network.interest.discovery_delay)));
    add_text(v, "network.state_qos",
             "state topic QoS of realtime agents: best_effort (profile state), reliable_1 / "
             "reliable_8 (RELIABLE, KEEP_LAST 1 / 8)",
             [](Scenario& s) -> std::string& { return s.network.state_qos; }, Kind::kEnum,
             {"best_effort", "reliable_1", "reliable_8"});
    v.push_back(number("network.transport_loss", "-", Range{0.0, 1.0, false, true},
                       "real UDP datagram loss in the run's network namespace (swarm sweep "
                       "--engine realtime|lockstep; scripts/lossy-netns.sh)",
                       SCN(network.transport_loss)));
}

void add_links_specs(std::vector<Spec>& v) {
    v.push_back(number("network.links.loss", "-", kProbability,
                       "Bernoulli loss probability per sample", SCN(network.links.loss)));
    add_flag(v, "network.links.gilbert_elliott", "use the Gilbert-Elliott burst-loss chain",
             [](Scenario& s) -> bool& { return s.network.links.gilbert_elliott; });
    v.push_back(number("network.links.ge_p_good_to_bad", "-", kProbability,
                       "P(good -> bad) per sample", SCN(network.links.ge_p_good_to_bad)));
    v.push_back(number("network.links.ge_p_bad_to_good", "-", kProbability,
                       "P(bad -> good) per sample", SCN(network.links.ge_p_bad_to_good)));
    v.push_back(number("network.links.ge_loss_good", "-", kProbability,
                       "loss probability in the good state", SCN(network.links.ge_loss_good)));
    v.push_back(number("network.links.ge_loss_bad", "-", kProbability,
                       "loss probability in the bad state", SCN(network.links.ge_loss_bad)));
    v.push_back(number("network.links.range_loss_start", "m", kNonNegative,
                       "range at which extra loss starts rising from 0",
                       SCN(network.links.range_loss_start)));
    v.push_back(number("network.links.range_loss_end", "m", kNonNegative,
                       "range at which the extra loss reaches 1 (<= 0: disabled)",
                       SCN(network.links.range_loss_end)));
    v.push_back(number("network.links.latency", "s", Range{0, 10}, "fixed latency",
                       SCN(network.links.latency)));
    v.push_back(number("network.links.jitter", "s", Range{0, 10},
                       "jitter scale (uniform: [0, jitter]; normal: sigma; exponential: "
                       "mean)",
                       SCN(network.links.jitter)));
    v.push_back(Spec{"network.links.jitter_distribution",
                     Kind::kEnum,
                     "-",
                     {},
                     {"uniform", "normal", "exponential"},
                     "jitter distribution",
                     [](Scenario& s, Phase&, const Value& x) {
                         const auto& n = std::get<std::string>(x);
                         s.network.links.jitter_distribution =
                             n == "normal"        ? guidance::LatencyDistribution::kNormal
                             : n == "exponential" ? guidance::LatencyDistribution::kExponential
                                                  : guidance::LatencyDistribution::kUniform;
                     },
                     [](const Scenario& s, const Phase&) -> Value {
                         switch (s.network.links.jitter_distribution) {
                             case guidance::LatencyDistribution::kNormal:
                                 return "normal";
                             case guidance::LatencyDistribution::kExponential:
                                 return "exponential";
                             default:
                                 return "uniform";
                         }
                     },
                     {}});
}

void add_metrics_specs(std::vector<Spec>& v) {
    v.push_back(number("metrics.radius_tol", "m", kPositiveLength,
                       "|rho_i - expected radius| for an agent to be on a ring",
                       SCN(metrics.radius_tol)));
    v.push_back(number("metrics.sigma_tol", "m", kPositiveLength,
                       "|sigma_i| for an agent to be in the ring plane", SCN(metrics.sigma_tol)));
    v.push_back(number("metrics.speed_tol", "m/s", kPositiveLength,
                       "|v_i - u_c| for an agent to be at rest in the moving frame",
                       SCN(metrics.speed_tol)));
    v.push_back(number("metrics.safety_distance", "m", kNonNegative,
                       "separation below which a pair counts as a safety violation "
                       "(default: constraints.min_separation if set, else 1)",
                       SCN(metrics.safety_distance)));
    v.push_back(number("metrics.settle_after", "s", kNonNegative,
                       "min_separation_after_1s ignores the first settle_after seconds",
                       SCN(metrics.settle_after)));
    v.push_back(number("metrics.ring_gap", "m", kPositiveLength,
                       "radius gap that separates two rings", SCN(metrics.ring_gap)));
}

std::vector<Spec> build_specs() {
    std::vector<Spec> v;
    add_general_specs(v);
    add_agents_specs(v);
    add_vehicle_specs(v);
    add_time_specs(v);
    add_phases_specs(v);
    add_perturbation_specs(v);
    add_constraints_specs(v);
    add_network_specs(v);
    add_links_specs(v);
    add_metrics_specs(v);
    return v;
}

#undef SCN
#undef PHS

const std::vector<Spec>& specs() {
    static const std::vector<Spec> s = build_specs();
    return s;
}

const std::map<std::string, const Spec*>& spec_index() {
    static const std::map<std::string, const Spec*> m = [] {
        std::map<std::string, const Spec*> out;
        for (const auto& s : specs()) out[s.path] = &s;
        return out;
    }();
    return m;
}

// Sections: every proper prefix of a field path ("agents", "agents.init", "phases[]", ...).
const std::set<std::string>& sections() {
    static const std::set<std::string> m = [] {
        std::set<std::string> out;
        for (const auto& s : specs()) {
            for (std::size_t pos = s.path.find('.'); pos != std::string::npos;
                 pos = s.path.find('.', pos + 1)) {
                out.insert(s.path.substr(0, pos));
            }
        }
        return out;
    }();
    return m;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            cur[j] = std::min(
                {prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
        }
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

// Steps of one run at most (duration / dt): bounds the in-process engine's and the agents' loops.
constexpr double kMaxSteps = 1e8;

// The parser: walks the YAML tree against the schema.
class Loader {
  public:
    Loader(std::string source, std::filesystem::path base_dir)
        : source_(std::move(source)), base_dir_(std::move(base_dir)) {}

    void add_override(const std::string& path, const std::string& text) { overrides_[path] = text; }

    Scenario load(const YAML::Node& root, const std::string& default_name) {
        Scenario s;
        s.name = default_name;
        s.metrics.safety_distance = -1.0;  // marks "not given" (resolved below)
        if (!root.IsDefined() || root.IsNull()) {
            fail("", root, "scenario is empty (expected a mapping with at least 'phases')");
        }
        if (!root.IsMap()) fail("", root, "scenario must be a YAML mapping");
        Phase scratch;
        bool have_speed = false, have_velocity = false;
        for (const auto& kv : root) {
            const std::string key = kv.first.as<std::string>();
            if (key == "phases") {
                load_phases(s, kv.second);
            } else {
                walk(s, scratch, key, kv.first, kv.second);
            }
        }
        have_speed = seen_.count("agents.init.speed") > 0;
        have_velocity = seen_.count("agents.init.velocity") > 0;
        if (have_speed && have_velocity) {
            fail("agents.init.speed", where_node_.at("agents.init.speed"),
                 "give either 'speed' or 'velocity', not both");
        }
        check(s, root);
        return s;
    }

  private:
    [[noreturn]] void fail(const std::string& path, const YAML::Node& node,
                           const std::string& what) const {
        throw ConfigError(location(path, node.IsDefined() ? node.Mark() : YAML::Mark::null_mark()) +
                          (path.empty() ? "" : "field '" + path + "': ") + what);
    }
    [[noreturn]] void fail_at(const std::string& path, const std::string& what) const {
        auto it = where_node_.find(path);
        if (it != where_node_.end()) fail(path, it->second, what);
        throw ConfigError(source_ + ": field '" + path + "': " + what);
    }

    std::string location(const std::string& path, const YAML::Mark& mark) const {
        for (const auto& [opath, text] : overrides_) {
            if (path == opath ||
                (path.size() > opath.size() && path.compare(0, opath.size(), opath) == 0 &&
                 (path[opath.size()] == '.' || path[opath.size()] == '['))) {
                return "--set " + text + ": ";
            }
        }
        if (mark.is_null()) return source_ + ": ";
        return source_ + ":" + std::to_string(mark.line + 1) + ": ";
    }

    static std::string schema_key(const std::string& concrete) {
        // "phases[3].mu" -> "phases[].mu"
        std::string out;
        for (std::size_t i = 0; i < concrete.size(); ++i) {
            if (concrete[i] == '[') {
                out += "[]";
                while (i < concrete.size() && concrete[i] != ']') ++i;
            } else {
                out += concrete[i];
            }
        }
        return out;
    }

    std::string suggestion(const std::string& schema_path) const {
        const auto dot = schema_path.rfind('.');
        const std::string prefix = dot == std::string::npos ? "" : schema_path.substr(0, dot + 1);
        const std::string leaf = schema_path.substr(prefix.size());
        std::string best;
        std::size_t best_d = 3;  // suggest only close matches
        auto consider = [&](const std::string& full) {
            if (full.compare(0, prefix.size(), prefix) != 0) return;
            std::string rest = full.substr(prefix.size());
            rest = rest.substr(0, rest.find('.'));
            const std::size_t d = edit_distance(leaf, rest);
            if (d < best_d) {
                best_d = d;
                best = rest;
            }
        };
        for (const auto& s : specs()) consider(s.path);
        if (prefix.empty()) consider("phases");
        std::string known;
        std::set<std::string> keys;
        for (const auto& s : specs()) {
            if (s.path.compare(0, prefix.size(), prefix) != 0) continue;
            std::string rest = s.path.substr(prefix.size());
            rest = rest.substr(0, rest.find('.'));
            if (rest.find('[') == std::string::npos) keys.insert(rest);
        }
        if (prefix.empty()) keys.insert("phases");
        for (const auto& k : keys) known += (known.empty() ? "" : ", ") + k;
        return (best.empty() ? std::string() : " (did you mean '" + best + "'?)") +
               "; known keys here: " + known;
    }

    void walk(Scenario& s, Phase& phase, const std::string& concrete, const YAML::Node& key,
              const YAML::Node& node) {
        const std::string skey = schema_key(concrete);
        const auto& idx = spec_index();
        if (auto it = idx.find(skey); it != idx.end()) {
            seen_.insert(concrete);
            where_node_[concrete] = node;
            it->second->set(s, phase, convert(*it->second, concrete, node));
            return;
        }
        if (sections().count(skey)) {
            if (node.IsNull()) return;  // an empty section keeps its defaults
            if (!node.IsMap()) fail(concrete, node, "expected a mapping (section)");
            for (const auto& kv : node) {
                walk(s, phase, concrete + "." + kv.first.as<std::string>(), kv.first, kv.second);
            }
            return;
        }
        fail(concrete, key, "unknown key" + suggestion(skey));
    }

    void load_phases(Scenario& s, const YAML::Node& seq) {
        if (!seq.IsSequence() || seq.size() == 0) {
            fail("phases", seq, "expected a non-empty list of phases");
        }
        for (std::size_t i = 0; i < seq.size(); ++i) {
            const std::string base = "phases[" + std::to_string(i) + "]";
            const YAML::Node el = seq[i];
            if (!el.IsMap()) fail(base, el, "expected a mapping (one phase)");
            Phase p = i == 0 ? Phase{} : s.phases.back();
            p.name = i < 26 ? std::string(1, static_cast<char>('A' + i)) : "P" + std::to_string(i);
            bool has_t = false;
            where_node_[base] = el;
            for (const auto& kv : el) {
                const std::string k = kv.first.as<std::string>();
                if (k == "t_start") has_t = true;
                walk(s, p, base + "." + k, kv.first, kv.second);
            }
            if (i > 0 && !has_t) fail(base, el, "'t_start' is required after the first phase");
            s.phases.push_back(p);
        }
    }

    Value convert(const Spec& spec, const std::string& path, const YAML::Node& node) {
        if (!node.IsDefined() || node.IsNull()) fail(path, node, "missing value");
        switch (spec.kind) {
            case Kind::kNumber: {
                const double d = scalar_number(path, node);
                check_range(spec, path, node, d, node.Scalar());
                return d;
            }
            case Kind::kInteger: {
                if (!node.IsScalar()) fail(path, node, "expected an integer");
                if (yaml_quoted(node)) {
                    fail(path, node,
                         "value \"" + node.Scalar() + "\" is quoted: a string, not an integer");
                }
                const std::string& t = node.Scalar();
                char* end = nullptr;
                errno = 0;
                const long long x = std::strtoll(t.c_str(), &end, 10);
                if (t.empty() || *end != '\0' || errno != 0) {
                    fail(path, node, "value '" + t + "' is not an integer");
                }
                check_range(spec, path, node, static_cast<double>(x), t);
                return static_cast<std::int64_t>(x);
            }
            case Kind::kBool: {
                bool b = false;
                if (!node.IsScalar() || yaml_quoted(node) ||
                    !YAML::convert<bool>::decode(node, b)) {
                    fail(path, node,
                         "value '" + (node.IsScalar() ? node.Scalar() : "") +
                             "' is not a boolean (true/false)");
                }
                return b;
            }
            case Kind::kString:
            case Kind::kPath: {
                if (!node.IsScalar()) fail(path, node, "expected a string");
                std::string t = node.Scalar();
                if (spec.kind == Kind::kPath && !t.empty()) {
                    std::filesystem::path p(t);
                    if (p.is_relative()) p = base_dir_ / p;
                    if (!std::filesystem::exists(p)) {
                        fail(path, node, "file '" + p.string() + "' does not exist");
                    }
                    t = p.lexically_normal().string();
                }
                return t;
            }
            case Kind::kEnum: {
                if (!node.IsScalar()) fail(path, node, "expected a string");
                const std::string& t = node.Scalar();
                if (std::find(spec.choices.begin(), spec.choices.end(), t) == spec.choices.end()) {
                    std::string all;
                    for (const auto& c : spec.choices) all += (all.empty() ? "" : ", ") + c;
                    fail(path, node, "value '" + t + "' is not one of: " + all);
                }
                return t;
            }
            case Kind::kVec3: {
                if (!node.IsSequence() || node.size() != 3) {
                    fail(path, node, "expected a list of 3 numbers [x, y, z]");
                }
                Eigen::Vector3d x;
                for (std::size_t i = 0; i < 3; ++i) {
                    x[static_cast<int>(i)] = scalar_number(path, node[i]);
                    check_range(spec, path, node, x[static_cast<int>(i)], node[i].Scalar(),
                                " (component " + std::to_string(i) + ")");
                }
                return x;
            }
        }
        fail(path, node, "internal: unhandled kind");
    }

    double scalar_number(const std::string& path, const YAML::Node& node) const {
        if (!node.IsScalar()) fail(path, node, "expected a number");
        if (yaml_quoted(node)) {
            fail(path, node, "value \"" + node.Scalar() + "\" is quoted: a string, not a number");
        }
        const std::string& t = node.Scalar();
        std::string lower = t;
        std::transform(lower.begin(), lower.end(), lower.begin(),
                       [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        if (lower == "inf" || lower == ".inf" || lower == "+inf" || lower == "+.inf" ||
            lower == "infinity") {
            return kInf;
        }
        if (lower == "-inf" || lower == "-.inf") return -kInf;
        char* end = nullptr;
        const double d = std::strtod(t.c_str(), &end);
        if (t.empty() || *end != '\0' || std::isnan(d) || lower.find("nan") != std::string::npos ||
            lower.find("inf") != std::string::npos) {
            fail(path, node, "value '" + t + "' is not a number");
        }
        return d;
    }

    void check_range(const Spec& spec, const std::string& path, const YAML::Node& node, double d,
                     const std::string& text, const std::string& what = "") const {
        if (!spec.range.contains(d)) {
            fail(path, node,
                 "value " + text + what + " out of range " + fmt_range(spec.range) +
                     (spec.unit == "-" ? "" : " " + spec.unit));
        }
    }

    // Cross-field consistency.
    void check(Scenario& s, const YAML::Node& root) {
        if (s.phases.empty()) fail("phases", root["phases"], "at least one phase is required");
        if (s.phases[0].t_start != 0.0) {
            fail_at("phases[0].t_start", "the first phase must start at 0");
        }
        for (std::size_t i = 1; i < s.phases.size(); ++i) {
            if (!(s.phases[i].t_start > s.phases[i - 1].t_start)) {
                fail_at("phases[" + std::to_string(i) + "].t_start",
                        "value " + fmt_num(s.phases[i].t_start) +
                            " must be greater than the previous phase's t_start " +
                            fmt_num(s.phases[i - 1].t_start));
            }
        }
        for (int c = 0; c < 3; ++c) {
            if (!(s.agents.init.box_max[c] > s.agents.init.box_min[c])) {
                fail_at(seen_.count("agents.init.box_max") ? "agents.init.box_max"
                                                           : "agents.init.box_min",
                        "box_max must exceed box_min in every component");
            }
        }
        if (s.time.output_interval < s.time.dt) {
            fail_at(seen_.count("time.output_interval") ? "time.output_interval" : "time.dt",
                    "output_interval " + fmt_num(s.time.output_interval) +
                        " s is shorter than dt " + fmt_num(s.time.dt) + " s");
        }
        if (s.time.dt > s.time.duration) {
            fail_at("time.dt", "dt exceeds the duration");
        }
        if (s.time.duration / s.time.dt > kMaxSteps) {
            fail_at(seen_.count("time.dt") ? "time.dt" : "time.duration",
                    "duration " + fmt_num(s.time.duration) + " s / dt " + fmt_num(s.time.dt) +
                        " s is more than " + fmt_num(kMaxSteps) + " steps");
        }
        if (s.metrics.safety_distance < 0.0) {
            s.metrics.safety_distance =
                s.constraints.min_separation > 0.0 ? s.constraints.min_separation : 1.0;
        }
        s.metrics.sensing_radius = s.network.sensing_radius;
        const auto& im = s.network.interest;
        if (im.beacon_rate_hz > s.network.state_rate_hz) {
            fail_at("network.interest.beacon_rate_hz",
                    "beacon rate " + fmt_num(im.beacon_rate_hz) +
                        " Hz exceeds network.state_rate_hz " + fmt_num(s.network.state_rate_hz) +
                        " Hz (beacons are the low-rate channel)");
        }
        if (im.enabled && im.margin < 0.0 && !std::isfinite(s.constraints.max_speed_dev)) {
            fail_at(seen_.count("network.interest.margin") ? "network.interest.margin"
                                                           : "network.interest.enabled",
                    "the automatic margin needs a speed bound: set constraints.max_speed_dev "
                    "or an explicit network.interest.margin >= 0");
        }
    }

    std::string source_;
    std::filesystem::path base_dir_;
    std::map<std::string, std::string> overrides_;  // concrete path -> "FIELD=VALUE"
    std::set<std::string> seen_;
    std::map<std::string, YAML::Node> where_node_;
};

// Applies `FIELD=VALUE` to the YAML tree; returns the concrete path.
std::string apply_override(YAML::Node& root, const std::string& text) {
    const auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0) {
        throw ConfigError("--set " + text + ": expected FIELD=VALUE, e.g. phases[0].mu=0.5");
    }
    const std::string path = text.substr(0, eq);
    const std::string value = text.substr(eq + 1);
    auto bad = [&](const std::string& what) -> ConfigError {
        return ConfigError("--set " + text + ": field '" + path + "': " + what);
    };
    // Tokens: name or name[index], separated by '.'.
    std::vector<std::pair<std::string, long>> tokens;
    std::size_t start = 0;
    while (start <= path.size()) {
        const auto dot = path.find('.', start);
        std::string tok =
            path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
        long index = -1;
        if (const auto lb = tok.find('['); lb != std::string::npos) {
            if (tok.back() != ']') throw bad("malformed index");
            const std::string num_text = tok.substr(lb + 1, tok.size() - lb - 2);
            char* end = nullptr;
            index = std::strtol(num_text.c_str(), &end, 10);
            if (num_text.empty() || *end != '\0' || index < 0) throw bad("malformed index");
            tok = tok.substr(0, lb);
        }
        if (tok.empty()) throw bad("empty field name");
        tokens.emplace_back(tok, index);
        if (dot == std::string::npos) break;
        start = dot + 1;
    }
    YAML::Node value_node;
    try {
        value_node = YAML::Load(value);
    } catch (const YAML::Exception& e) {
        throw bad("cannot parse value '" + value + "': " + e.msg);
    }
    if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    YAML::Node cur;
    cur.reset(root);
    for (std::size_t i = 0; i < tokens.size(); ++i) {
        const auto& [name, index] = tokens[i];
        const bool last = i + 1 == tokens.size();
        if (!cur.IsMap()) throw bad("'" + name + "' is inside a value that is not a section");
        if (index >= 0) {
            YAML::Node seq = cur[name];
            if (!seq.IsDefined() || !seq.IsSequence()) throw bad("'" + name + "' is not a list");
            if (static_cast<std::size_t>(index) >= seq.size()) {
                throw bad("index " + std::to_string(index) + " out of range (the list has " +
                          std::to_string(seq.size()) + " entries)");
            }
            if (last) throw bad("cannot replace a whole list entry; name a field in it");
            YAML::Node next = seq[static_cast<std::size_t>(index)];
            cur.reset(next);
            continue;
        }
        if (last) {
            cur[name] = value_node;
            break;
        }
        YAML::Node child = cur[name];
        if (!child.IsDefined() || child.IsNull()) {
            cur[name] = YAML::Node(YAML::NodeType::Map);
            child.reset(cur[name]);
        }
        cur.reset(child);
    }
    return path;
}

}  // namespace

double Scenario::phase_end(std::size_t i) const {
    return i + 1 < phases.size() ? std::min(phases[i + 1].t_start, time.duration) : time.duration;
}

std::vector<guidance::PhaseWindow> Scenario::phase_windows() const {
    std::vector<guidance::PhaseWindow> out;
    for (std::size_t i = 0; i < phases.size(); ++i) {
        if (phases[i].t_start >= time.duration && i > 0) break;
        out.push_back({phases[i].name, phases[i].t_start, phase_end(i), phases[i].params});
    }
    return out;
}

Scenario parse_scenario(const std::string& yaml_text, const std::string& source_name,
                        const std::vector<std::string>& overrides,
                        const std::filesystem::path& base_dir) {
    YAML::Node root;
    try {
        root = load_yaml_strict(yaml_text, source_name);
    } catch (const YAML::Exception& e) {
        throw ConfigError(source_name + ":" + std::to_string(e.mark.line + 1) +
                          ": YAML syntax error: " + e.msg);
    }
    Loader loader(source_name, base_dir);
    for (const auto& o : overrides) loader.add_override(apply_override(root, o), o);
    std::string stem = std::filesystem::path(source_name).stem().string();
    if (stem.empty()) stem = "scenario";
    return loader.load(root, stem);
}

Scenario load_scenario(const std::filesystem::path& file,
                       const std::vector<std::string>& overrides) {
    Scenario s = parse_scenario(read_config_file(file, "scenario file"), file.string(), overrides,
                                file.has_parent_path() ? file.parent_path() : ".");
    s.source = file;
    return s;
}

const std::vector<FieldInfo>& scenario_schema() {
    static const std::vector<FieldInfo> rows = [] {
        std::vector<FieldInfo> out;
        const Scenario s{};
        Phase p{};
        p.name = "A";
        for (const auto& spec : specs()) {
            FieldInfo f;
            f.path = spec.path;
            switch (spec.kind) {
                case Kind::kNumber:
                    f.type = "number";
                    break;
                case Kind::kInteger:
                    f.type = "integer";
                    break;
                case Kind::kBool:
                    f.type = "bool";
                    break;
                case Kind::kString:
                    f.type = "string";
                    break;
                case Kind::kVec3:
                    f.type = "vec3";
                    break;
                case Kind::kEnum:
                    f.type = "enum";
                    break;
                case Kind::kPath:
                    f.type = "path";
                    break;
            }
            f.unit = spec.unit;
            f.default_value =
                spec.default_override.empty() ? fmt_value(spec.get(s, p)) : spec.default_override;
            if (spec.path == "metrics.safety_distance") {
                f.default_value = "constraints.min_separation or 1";
            }
            if (spec.kind == Kind::kEnum) {
                for (const auto& c : spec.choices) f.range += (f.range.empty() ? "" : ", ") + c;
            } else if (spec.kind == Kind::kNumber || spec.kind == Kind::kInteger ||
                       spec.kind == Kind::kVec3) {
                f.range = fmt_range(spec.range);
                if (spec.kind == Kind::kVec3) f.range += " each";
            } else if (spec.kind == Kind::kBool) {
                f.range = "true, false";
            } else {
                f.range = "any";
            }
            f.description = spec.description;
            out.push_back(std::move(f));
        }
        return out;
    }();
    return rows;
}

std::string schema_markdown() {
    std::string out =
        "| field | type | unit | default | allowed | meaning |\n"
        "|---|---|---|---|---|---|\n";
    auto cell = [](const std::string& text) {  // a '|' would end the Markdown cell
        std::string escaped;
        for (const char c : text) {
            if (c == '|') escaped += '\\';
            escaped += c;
        }
        return escaped;
    };
    for (const auto& f : scenario_schema()) {
        out += "| `" + f.path + "` | " + f.type + " | " + f.unit + " | " + cell(f.default_value) +
               " | " + cell(f.range) + " | " + cell(f.description) + " |\n";
    }
    return out;
}

std::int64_t InterestTiming::beacon_step_for(std::int64_t k) const noexcept {
    if (k < discovery_delay) return 0;
    return ((k - discovery_delay) / beacon_period) * beacon_period;
}

namespace {
// B and D of the interest timing (margin left 0).
InterestTiming grid_timing(const NetworkConfig& n) {
    InterestTiming t;
    const double dt = 1.0 / n.state_rate_hz;
    t.beacon_period =
        std::max<std::int64_t>(1, std::llround(n.state_rate_hz / n.interest.beacon_rate_hz));
    t.discovery_delay =
        static_cast<std::int64_t>(std::ceil(n.interest.discovery_delay / dt - 1e-9));
    return t;
}
}  // namespace

double interest_auto_margin(const Scenario& scenario) {
    const auto& n = scenario.network;
    const double v = scenario.constraints.max_speed_dev;
    if (!std::isfinite(v)) {
        throw ConfigError(
            "network.interest.margin: the automatic margin needs a finite "
            "constraints.max_speed_dev");
    }
    const double lag =
        grid_timing(n).staleness(1.0 / n.state_rate_hz) + n.links.latency + n.links.jitter;
    return 2.0 * v * lag;
}

InterestTiming interest_timing(const Scenario& scenario) {
    InterestTiming t = grid_timing(scenario.network);
    const double m = scenario.network.interest.margin;
    t.margin = m >= 0.0 ? m : interest_auto_margin(scenario);
    return t;
}

}  // namespace swarm::sim
