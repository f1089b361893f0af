#include "swarm/sweep/results.hpp"

#include <cmath>
#include <map>

namespace swarm::sweep {

namespace {

using nlohmann::json;

const json kNull;

const json& get(const json& j, const char* key) {
    if (!j.is_object()) return kNull;
    const auto it = j.find(key);
    return it == j.end() ? kNull : *it;
}

// Per-phase columns: (column suffix, summary.json key of the phase).
const std::vector<std::pair<std::string, std::string>>& phase_columns() {
    static const std::vector<std::pair<std::string, std::string>> c{
        {"converged", "converged"},
        {"t_converge", "t_converge"},
        {"convergence_time", "@convergence_time"},  // computed
        {"energy_end", "energy_end"},
        {"energy_gap", "@energy_gap"},  // computed
        {"pattern_error", "max_radius_error"},
        {"min_separation", "min_separation"},
        {"separation_violations", "separation_violations"},
        {"max_speed_dev", "max_speed_dev"},
        {"mean_neighbours", "mean_neighbours"},
        {"lambda2", "connectivity"},
    };
    return c;
}

const std::vector<std::string> kLinkKeys{"offered", "dropped",  "delayed",
                                         "used",    "rejected", "expired"};

std::string quote(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (const char c : s) {
        if (c == '"') q += '"';
        q += c;
    }
    return q + "\"";
}

const json* find_phase(const json& summary, const std::string& name) {
    const auto& phases = get(summary, "phases");
    if (!phases.is_array()) return nullptr;
    for (const auto& p : phases) {
        if (get(p, "name") == name) return &p;
    }
    return nullptr;
}

}  // namespace

std::string csv_cell(const json& value) {
    if (value.is_null()) return "";
    if (value.is_boolean()) return value.get<bool>() ? "1" : "0";
    if (value.is_number_integer()) {
        return value.is_number_unsigned() ? std::to_string(value.get<std::uint64_t>())
                                          : std::to_string(value.get<std::int64_t>());
    }
    if (value.is_number()) {
        const double v = value.get<double>();
        return std::isnan(v) ? "" : format_number(v);
    }
    if (value.is_string()) return quote(value.get<std::string>());
    return quote(value.dump());
}

std::string results_csv(const SweepSpec& spec, const std::vector<RunSpec>& runs,
                        const std::vector<RunResult>& results, const std::string& engine) {
    // Phase names in order of first appearance.
    std::vector<std::string> phases;
    for (const auto& r : results) {
        if (!r.summary) continue;
        const auto& ps = get(*r.summary, "phases");
        if (!ps.is_array()) continue;
        for (const auto& p : ps) {
            const auto& n = get(p, "name");
            if (!n.is_string()) continue;
            const auto name = n.get<std::string>();
            if (std::find(phases.begin(), phases.end(), name) == phases.end()) {
                phases.push_back(name);
            }
        }
    }
    std::map<std::string, std::size_t> index;
    for (std::size_t i = 0; i < runs.size(); ++i) index[runs[i].id] = i;

    std::string out = "run_id";
    for (const auto& [field, name] : spec.fields) out += "," + name;
    out += ",seed,engine,vendor,status,reference_id";
    for (const auto& p : phases) {
        for (const auto& [col, key] : phase_columns()) out += "," + p + "_" + col;
    }
    out += ",min_separation,t_end";
    for (const auto& k : kLinkKeys) out += ",links_" + k;
    out +=
        ",states_hash,reproducible,udp_received,udp_dropped,udp_drop_fraction,"
        "delivered_fraction,state_age_p50,state_age_p99\n";

    for (std::size_t i = 0; i < runs.size(); ++i) {
        const auto& run = runs[i];
        const RunResult none{"pending", std::nullopt, std::nullopt};
        const RunResult& res = i < results.size() ? results[i] : none;
        out += quote(run.id);
        for (const auto& [field, name] : spec.fields) {
            out += "," + quote(effective_value(spec, run, field));
        }
        out += "," + std::to_string(run.seed) + "," + quote(engine) + "," +
               quote(engine == "sim" ? "" : run.vendor) + "," + quote(res.status) + "," +
               quote(run.reference_id);

        const json* ref = nullptr;
        if (const auto it = index.find(run.reference_id); it != index.end()) {
            const auto& rr = it->second < results.size() ? results[it->second] : none;
            if (rr.summary) ref = &*rr.summary;
        }
        const json& summary = res.summary ? *res.summary : kNull;
        for (const auto& p : phases) {
            const json* ph = res.summary ? find_phase(summary, p) : nullptr;
            const json* rph = ref ? find_phase(*ref, p) : nullptr;
            for (const auto& [col, key] : phase_columns()) {
                out += ",";
                if (!ph) continue;
                if (key == "@energy_gap") {
                    const auto& e = get(*ph, "energy_end");
                    const auto& er = rph ? get(*rph, "energy_end") : kNull;
                    if (e.is_number() && er.is_number()) {
                        out += csv_cell(e.get<double>() - er.get<double>());
                    }
                } else if (key == "@convergence_time") {
                    const auto& tc = get(*ph, "t_converge");
                    const auto& t0 = get(*ph, "t_start");
                    if (tc.is_number() && t0.is_number()) {
                        out += csv_cell(tc.get<double>() - t0.get<double>());
                    }
                } else {
                    out += csv_cell(get(*ph, key.c_str()));
                }
            }
        }
        out += "," + csv_cell(get(get(summary, "global"), "min_separation"));
        out += "," + csv_cell(get(summary, "t_end"));
        const auto& links = get(summary, "links");
        for (const auto& k : kLinkKeys) out += "," + csv_cell(get(links, k.c_str()));
        out += "," + csv_cell(get(get(summary, "states"), "hash"));
        out += engine == "realtime" ? ",0" : ",1";
        const json& tr = res.transport ? *res.transport : kNull;
        const auto& rx = get(tr, "udp_received");
        const auto& dr = get(tr, "udp_dropped");
        out += "," + csv_cell(rx) + "," + csv_cell(dr) + ",";
        if (rx.is_number() && dr.is_number() && rx.get<double>() > 0) {
            out += csv_cell(dr.get<double>() / rx.get<double>());
        }
        out += "," + csv_cell(get(tr, "delivered_fraction"));
        out += "," + csv_cell(get(tr, "state_age_p50"));
        out += "," + csv_cell(get(tr, "state_age_p99"));
        out += "\n";
    }
    return out;
}

std::optional<double> delivered_fraction(const std::vector<json>& counters) {
    if (counters.size() < 2) return std::nullopt;
    double offered = 0, steps = 0;
    for (const auto& c : counters) {
        const auto& id = get(c, "id");
        const auto& st = get(c, "steps");
        if (st.is_number()) steps += st.get<double>();
        const auto& links = get(c, "links");
        if (!links.is_array()) continue;
        for (const auto& l : links) {
            const auto& sender = get(l, "sender");
            const auto& o = get(l, "offered");
            if (!o.is_number() || (sender.is_number() && id.is_number() && sender == id)) continue;
            offered += o.get<double>();
        }
    }
    const double expected = static_cast<double>(counters.size() - 1) * steps;
    if (!(expected > 0)) return std::nullopt;
    return offered / expected;
}

std::optional<double> mean_state_age(const std::vector<json>& counters, const std::string& key) {
    double sum = 0;
    int n = 0;
    for (const auto& c : counters) {
        const auto& v = get(get(get(c, "timing"), "state_age_s"), key.c_str());
        if (v.is_number()) {
            sum += v.get<double>();
            ++n;
        }
    }
    if (n == 0) return std::nullopt;
    return sum / n;
}

}  // namespace swarm::sweep
