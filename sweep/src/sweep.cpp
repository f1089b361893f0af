#include "swarm/sweep/sweep.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "swarm/common/error.hpp"
#include "swarm/common/file.hpp"
#include "swarm/common/yaml.hpp"
#include "swarm/sim/scenario.hpp"

namespace swarm::sweep {

namespace {

const std::set<std::string> kVendors{"fastdds", "cyclonedds", "mixed"};

// Built-in ideal values of the communication fields (header comment).
const std::map<std::string, std::string>& builtin_ideal() {
    static const std::map<std::string, std::string> m{
        {"network.links.loss", "0"},
        {"network.links.latency", "0"},
        {"network.links.jitter", "0"},
        {"network.links.range_loss_end", "0"},
        {"network.links.ge_p_good_to_bad", "0"},
        {"network.links.ge_p_bad_to_good", "1"},
        {"network.links.range_loss_start", "0"},
        {"network.links.ge_loss_good", "0"},
        {"network.links.ge_loss_bad", "0"},
        {"network.links.gilbert_elliott", "false"},
        {"network.sensing_radius", "inf"},
        {"network.dead_reckoning", "false"},
        {"network.transport_loss", "0"},
        {"network.state_qos", "best_effort"},
    };
    return m;
}

bool parse_double(const std::string& s, double& out) {
    if (s.empty()) return false;
    std::string t = s;
    if (t == ".inf" || t == "+.inf" || t == ".Inf" || t == ".INF") t = "inf";
    if (t == "-.inf" || t == "-.Inf" || t == "-.INF") t = "-inf";
    if (t == ".nan" || t == ".NaN" || t == ".NAN") t = "nan";
    char* end = nullptr;
    out = std::strtod(t.c_str(), &end);
    return end == t.c_str() + t.size();
}

bool valid_name(const std::string& n) {
    if (n.empty() || n[0] < 'a' || n[0] > 'z') return false;
    return std::all_of(n.begin(), n.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
    });
}

class Parser {
  public:
    explicit Parser(std::string source) : source_(std::move(source)) {}

    [[noreturn]] void fail(const YAML::Node& node, const std::string& path,
                           const std::string& what) const {
        const int line = node.IsDefined() && node.Mark().line >= 0 ? node.Mark().line + 1 : 1;
        throw ConfigError(source_ + ":" + std::to_string(line) + ": field '" + path + "': " + what);
    }

    static int line_of(const YAML::Node& node) {
        return node.IsDefined() && node.Mark().line >= 0 ? node.Mark().line + 1 : 1;
    }

    void check_keys(const YAML::Node& map, const std::string& path,
                    const std::set<std::string>& allowed) const {
        if (!map.IsMap()) fail(map, path, "expected a mapping");
        for (const auto& kv : map) {
            const auto key = kv.first.as<std::string>();
            if (!allowed.contains(key)) {
                std::string list;
                for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
                fail(kv.first, path.empty() ? key : path + "." + key,
                     "unknown key (allowed: " + list + ")");
            }
        }
    }

    std::string scalar(const YAML::Node& node, const std::string& path) const {
        if (!node.IsScalar()) fail(node, path, "expected a scalar value");
        return node.Scalar();
    }

    std::string axis_value(const YAML::Node& node, const std::string& path,
                           const std::string& field) const {
        const auto v = canonical_value(scalar(node, path));
        if (field == "vendor" && !kVendors.contains(v)) {
            fail(node, path, "value '" + v + "' is not a vendor (fastdds, cyclonedds, mixed)");
        }
        if (v.find_first_of("+,=/\"' \t\n") != std::string::npos || v.empty()) {
            fail(node, path,
                 "value '" + v + "' may not be empty or hold '+', ',', '=', '/', quotes or spaces");
        }
        return v;
    }

    std::vector<Axis> axes(const YAML::Node& list, const std::string& path) const {
        if (!list.IsSequence() || list.size() == 0) {
            fail(list, path, "expected a non-empty list of axes");
        }
        std::vector<Axis> out;
        for (std::size_t i = 0; i < list.size(); ++i) {
            const auto n = list[i];
            const std::string p = path + "[" + std::to_string(i) + "]";
            check_keys(n, p, {"name", "field", "values"});
            if (!n["field"]) fail(n, p, "'field' is required");
            Axis a;
            a.line = line_of(n);
            a.field = scalar(n["field"], p + ".field");
            if (a.field.empty() || a.field == "seed") {
                fail(n["field"], p + ".field",
                     "'" + a.field + "' cannot be an axis (seeds come from `seeds`)");
            }
            const auto dot = a.field.find_last_of('.');
            a.name = n["name"] ? scalar(n["name"], p + ".name")
                               : (dot == std::string::npos ? a.field : a.field.substr(dot + 1));
            if (!valid_name(a.name)) {
                fail(n["name"] ? n["name"] : n["field"], p + ".name",
                     "'" + a.name + "' is not a valid column name ([a-z][a-z0-9_]*)");
            }
            if (a.name == "seed" || a.name == "engine" ||
                (a.name == "vendor" && a.field != "vendor") || a.name == "status" ||
                a.name == "run_id" || a.name == "reference_id" || a.name == "reproducible" ||
                a.name == "udp_received" || a.name == "udp_dropped" ||
                a.name == "udp_drop_fraction" || a.name == "delivered_fraction" ||
                a.name == "state_age_p50" || a.name == "state_age_p99") {
                fail(n, p + ".name", "'" + a.name + "' is a reserved column name");
            }
            const auto values = n["values"];
            if (!values || !values.IsSequence() || values.size() == 0) {
                fail(values ? values : n, p + ".values", "expected a non-empty list of values");
            }
            for (std::size_t k = 0; k < values.size(); ++k) {
                a.values.push_back(
                    axis_value(values[k], p + ".values[" + std::to_string(k) + "]", a.field));
            }
            for (std::size_t k = 0; k < a.values.size(); ++k) {
                for (std::size_t m = 0; m < k; ++m) {
                    if (a.values[k] == a.values[m]) {
                        fail(values[k], p + ".values[" + std::to_string(k) + "]",
                             "duplicate value '" + a.values[k] + "'");
                    }
                }
            }
            for (const auto& b : out) {
                if (b.field == a.field) fail(n, p + ".field", "field repeated in this grid");
            }
            out.push_back(std::move(a));
        }
        return out;
    }

    SweepSpec parse(const std::string& text, const std::filesystem::path& base_dir) const {
        YAML::Node root;
        try {
            root = load_yaml_strict(text, source_);
        } catch (const YAML::Exception& e) {
            throw ConfigError(source_ + ":" + std::to_string(e.mark.line + 1) +
                              ": YAML syntax error: " + e.msg);
        }
        if (!root.IsMap()) throw ConfigError(source_ + ":1: a sweep file is a YAML mapping");
        check_keys(root, "",
                   {"name", "scenario", "seeds", "set", "vendor", "axes", "grids", "reference"});
        SweepSpec s;
        s.name = root["name"] ? scalar(root["name"], "name")
                              : std::filesystem::path(source_).stem().string();
        if (!root["scenario"]) fail(root, "scenario", "required (the base scenario file)");
        s.scenario = scalar(root["scenario"], "scenario");
        if (s.scenario.is_relative() && !base_dir.empty()) s.scenario = base_dir / s.scenario;
        s.scenario = s.scenario.lexically_normal();

        const auto seeds = root["seeds"];
        if (!seeds) fail(root, "seeds", "required (a list, or {first: S, count: N})");
        auto seed_of = [&](const YAML::Node& n, const std::string& p) {
            double v = 0;
            const auto t = scalar(n, p);
            if (!parse_double(t, v) || v < 0 || v > 9.2e18 || v != std::floor(v)) {
                fail(n, p, "value '" + t + "' is not a non-negative integer");
            }
            return static_cast<std::uint64_t>(v);
        };
        if (seeds.IsSequence()) {
            for (std::size_t i = 0; i < seeds.size(); ++i) {
                s.seeds.push_back(seed_of(seeds[i], "seeds[" + std::to_string(i) + "]"));
            }
        } else if (seeds.IsMap()) {
            check_keys(seeds, "seeds", {"first", "count"});
            if (!seeds["first"] || !seeds["count"]) fail(seeds, "seeds", "needs first and count");
            const auto first = seed_of(seeds["first"], "seeds.first");
            const auto count = seed_of(seeds["count"], "seeds.count");
            if (count > 100000) fail(seeds["count"], "seeds.count", "at most 100000");
            for (std::uint64_t i = 0; i < count; ++i) s.seeds.push_back(first + i);
        } else {
            fail(seeds, "seeds", "expected a list or {first, count}");
        }
        if (s.seeds.empty()) fail(seeds, "seeds", "at least one seed is required");
        for (std::size_t i = 0; i < s.seeds.size(); ++i) {
            for (std::size_t k = 0; k < i; ++k) {
                if (s.seeds[i] == s.seeds[k]) {
                    fail(seeds.IsSequence() ? seeds[i] : seeds, "seeds", "duplicate seed");
                }
            }
        }

        if (const auto set = root["set"]) {
            if (!set.IsMap()) fail(set, "set", "expected a mapping FIELD: VALUE");
            for (const auto& kv : set) {
                const auto f = kv.first.as<std::string>();
                if (f == "seed" || f == "vendor") {
                    fail(kv.first, "set." + f, "use `seeds` / `vendor` instead");
                }
                s.set.emplace_back(f, canonical_value(scalar(kv.second, "set." + f)));
            }
        }
        if (const auto v = root["vendor"]) {
            s.vendor = scalar(v, "vendor");
            if (!kVendors.contains(s.vendor)) {
                fail(v, "vendor", "value '" + s.vendor + "' is not fastdds, cyclonedds or mixed");
            }
        }

        if (root["axes"] && root["grids"]) fail(root["grids"], "grids", "give axes or grids");
        if (root["axes"]) {
            s.grids.push_back(Grid{"", axes(root["axes"], "axes")});
        } else if (const auto grids = root["grids"]) {
            if (!grids.IsSequence() || grids.size() == 0) {
                fail(grids, "grids", "expected a non-empty list of {name, axes}");
            }
            for (std::size_t i = 0; i < grids.size(); ++i) {
                const std::string p = "grids[" + std::to_string(i) + "]";
                check_keys(grids[i], p, {"name", "axes"});
                if (!grids[i]["axes"]) fail(grids[i], p + ".axes", "required");
                Grid g;
                g.name = grids[i]["name"] ? scalar(grids[i]["name"], p + ".name") : "";
                g.axes = axes(grids[i]["axes"], p + ".axes");
                s.grids.push_back(std::move(g));
            }
        } else {
            fail(root, "axes", "required (or grids)");
        }
        // One column name per field and one field per column name, over all grids.
        for (const auto& g : s.grids) {
            for (const auto& a : g.axes) {
                bool known = false;
                for (const auto& [field, name] : s.fields) {
                    if (field == a.field && name != a.name) {
                        throw ConfigError(source_ + ":" + std::to_string(a.line) + ": field '" +
                                          a.field + "': named '" + a.name + "' here and '" + name +
                                          "' elsewhere");
                    }
                    if (name == a.name && field != a.field) {
                        throw ConfigError(source_ + ":" + std::to_string(a.line) + ": name '" +
                                          a.name + "' used for '" + a.field + "' and '" + field +
                                          "'");
                    }
                    known = known || field == a.field;
                }
                if (!known) s.fields.emplace_back(a.field, a.name);
            }
        }

        s.ideal = builtin_ideal();
        if (const auto ref = root["reference"]) {
            check_keys(ref, "reference", {"enabled", "set"});
            if (const auto e = ref["enabled"]) {
                const auto t = canonical_value(scalar(e, "reference.enabled"));
                if (t != "true" && t != "false") fail(e, "reference.enabled", "expected a bool");
                s.reference = t == "true";
            }
            if (const auto set = ref["set"]) {
                if (!set.IsMap()) fail(set, "reference.set", "expected a mapping FIELD: VALUE");
                for (const auto& kv : set) {
                    const auto f = kv.first.as<std::string>();
                    s.ideal[f] = canonical_value(scalar(kv.second, "reference.set." + f));
                }
            }
        }
        if (s.reference) {
            for (const auto& g : s.grids) {
                for (const auto& a : g.axes) {
                    if (a.field.rfind("network.", 0) == 0 && !s.ideal.contains(a.field)) {
                        throw ConfigError(source_ + ":" + std::to_string(a.line) + ": field '" +
                                          a.field +
                                          "': no ideal-communication value known; give it in "
                                          "reference.set");
                    }
                }
            }
        }
        return s;
    }

  private:
    std::string source_;
};

// The YAML node at a dotted path (no [] parts), or an undefined node.
YAML::Node at_path(YAML::Node node, const std::string& path) {
    std::stringstream ss(path);
    std::string part;
    while (std::getline(ss, part, '.')) {
        if (!node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
        const auto child = node[part];
        if (!child) return YAML::Node(YAML::NodeType::Undefined);
        node.reset(child);
    }
    return node;
}

}  // namespace

std::string format_number(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    if (v == 0) return "0";  // also -0
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    std::string out(buf, r.ptr);
    // "1e+20" -> "1e20": '+' separates the parts of a run id.
    if (const auto plus = out.find('+'); plus != std::string::npos) out.erase(plus, 1);
    return out;
}

std::string canonical_value(const std::string& text) {
    if (text == "true" || text == "True" || text == "TRUE" || text == "yes" || text == "on") {
        return "true";
    }
    if (text == "false" || text == "False" || text == "FALSE" || text == "no" || text == "off") {
        return "false";
    }
    double v = 0;
    if (parse_double(text, v)) return format_number(v);
    return text;
}

SweepSpec parse_sweep(const std::string& yaml_text, const std::string& source_name,
                      const std::filesystem::path& base_dir) {
    SweepSpec s = Parser(source_name).parse(yaml_text, base_dir);
    s.source = source_name;
    return s;
}

SweepSpec load_sweep(const std::filesystem::path& file) {
    SweepSpec s =
        parse_sweep(read_config_file(file, "sweep file"), file.string(), file.parent_path());
    s.source = file;
    std::string scenario_text;
    try {
        scenario_text = read_config_file(s.scenario, "scenario file");
    } catch (const ConfigError& e) {
        throw ConfigError(file.string() + ": field 'scenario': " + e.what());
    }
    std::map<std::string, std::string> defaults;
    for (const auto& f : sim::scenario_schema()) defaults[f.path] = f.default_value;
    resolve_base_values(s, scenario_text, defaults);
    return s;
}

void resolve_base_values(SweepSpec& spec, const std::string& scenario_yaml,
                         const std::map<std::string, std::string>& schema_default) {
    YAML::Node root;
    try {
        root = YAML::Load(scenario_yaml);
    } catch (const YAML::Exception&) {
        root = YAML::Node();  // the scenario's own loader reports it when a run starts
    }
    for (const auto& [field, name] : spec.fields) {
        if (field == "vendor" || field.find('[') != std::string::npos) continue;
        const auto node = at_path(root, field);
        if (node && node.IsScalar()) {
            spec.base[field] = canonical_value(node.Scalar());
        } else if (const auto it = schema_default.find(field); it != schema_default.end()) {
            spec.base[field] = canonical_value(it->second);
        }
    }
    // `set` overrides the scenario for every run, so it is the base of its fields.
    for (const auto& [field, value] : spec.set) {
        if (spec.base.contains(field)) spec.base[field] = value;
    }
}

std::string run_id(const SweepSpec& spec,
                   const std::vector<std::pair<std::string, std::string>>& assignment,
                   std::uint64_t seed) {
    std::string id;
    for (const auto& [field, name] : spec.fields) {
        for (const auto& [f, v] : assignment) {
            if (f == field) {
                id += name + "=" + v + "+";
                break;
            }
        }
    }
    return id + "seed=" + std::to_string(seed);
}

namespace {

// Canonical assignment: spec.fields order, base values dropped, vendor default dropped.
std::vector<std::pair<std::string, std::string>> canonical(
    const SweepSpec& spec, const std::map<std::string, std::string>& values) {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& [field, name] : spec.fields) {
        const auto it = values.find(field);
        if (it == values.end()) continue;
        if (field == "vendor" && it->second == spec.vendor) continue;
        if (const auto b = spec.base.find(field); b != spec.base.end() && b->second == it->second) {
            continue;
        }
        out.emplace_back(field, it->second);
    }
    return out;
}

RunSpec make_run(const SweepSpec& spec, const std::vector<std::pair<std::string, std::string>>& a,
                 std::uint64_t seed) {
    RunSpec r;
    r.assignment = a;
    r.seed = seed;
    r.vendor = spec.vendor;
    for (const auto& [f, v] : a) {
        if (f == "vendor") r.vendor = v;
    }
    r.id = run_id(spec, a, seed);
    return r;
}

}  // namespace

std::vector<RunSpec> expand(const SweepSpec& spec) {
    std::vector<RunSpec> runs;
    std::set<std::string> seen;
    for (const auto& g : spec.grids) {
        std::vector<std::size_t> index(g.axes.size(), 0);
        while (true) {
            std::map<std::string, std::string> values;
            for (std::size_t i = 0; i < g.axes.size(); ++i) {
                values[g.axes[i].field] = g.axes[i].values[index[i]];
            }
            const auto a = canonical(spec, values);
            for (const auto seed : spec.seeds) {
                RunSpec r = make_run(spec, a, seed);
                if (seen.insert(r.id).second) runs.push_back(std::move(r));
            }
            // Odometer: the last axis varies fastest.
            bool wrapped = true;
            for (std::size_t i = g.axes.size(); i-- > 0;) {
                if (++index[i] < g.axes[i].values.size()) {
                    wrapped = false;
                    break;
                }
                index[i] = 0;
            }
            if (wrapped) break;
        }
    }
    const std::size_t grid_runs = runs.size();
    for (std::size_t k = 0; k < grid_runs; ++k) {
        if (!spec.reference) {
            runs[k].reference_id.clear();
            continue;
        }
        std::map<std::string, std::string> values(runs[k].assignment.begin(),
                                                  runs[k].assignment.end());
        for (const auto& [field, name] : spec.fields) {
            if (const auto it = spec.ideal.find(field); it != spec.ideal.end()) {
                values[field] = it->second;
            }
        }
        RunSpec ref = make_run(spec, canonical(spec, values), runs[k].seed);
        runs[k].reference_id = ref.id;
        if (seen.insert(ref.id).second) {
            ref.grid = false;
            ref.reference_id = ref.id;
            runs.push_back(std::move(ref));
        }
    }
    return runs;
}

std::string effective_value(const SweepSpec& spec, const RunSpec& run, const std::string& field) {
    for (const auto& [f, v] : run.assignment) {
        if (f == field) return v;
    }
    if (field == "vendor") return run.vendor;
    const auto b = spec.base.find(field);
    return b == spec.base.end() ? "" : b->second;
}

std::vector<std::string> run_overrides(const SweepSpec& spec, const RunSpec& run) {
    std::vector<std::string> out;
    for (const auto& [f, v] : spec.set) out.push_back(f + "=" + v);
    for (const auto& [f, v] : run.assignment) {
        if (f != "vendor") out.push_back(f + "=" + v);
    }
    return out;
}

}  // namespace swarm::sweep
