#include "swarm/recorder/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "swarm/common/error.hpp"
#include "swarm/recorder/info.hpp"
#include "swarm/recorder/resample.hpp"
#include "swarm/recorder/storage.hpp"
#include "swarm/sim/engine.hpp"
#include "swarm/sim/state_hash.hpp"
#include "typed.hpp"

namespace swarm::recorder {

namespace {

namespace fs = std::filesystem;

std::string get(const std::map<std::string, std::string>& m, const char* key) {
    auto it = m.find(key);
    return it == m.end() ? std::string() : it->second;
}

std::vector<std::string> split_lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
        if (!line.empty()) out.push_back(line);
    }
    return out;
}

sim::Scenario recorded_scenario(const std::string& file,
                                const std::map<std::string, std::string>& md,
                                std::vector<std::string>& warnings) {
    const std::string text = get(md, meta::kScenario);
    if (text.empty()) {
        throw ConfigError("recording '" + file +
                          "' holds no scenario (record with --scenario, or pass --scenario FILE)");
    }
    // Relative paths in the scenario (e.g. the airframe) resolve against its original directory
    // when it still exists, else against the recording's directory.
    fs::path base = fs::path(get(md, meta::kScenarioPath)).parent_path();
    std::error_code ec;
    if (base.empty() || !fs::is_directory(base, ec)) base = fs::path(file).parent_path();
    auto scenario = sim::parse_scenario(text, file + " (recorded scenario)",
                                        split_lines(get(md, meta::kScenarioOverrides)), base);
    if (const std::string seed = get(md, meta::kSeed); !seed.empty()) {
        try {
            scenario.seed = std::stoull(seed);
        } catch (const std::exception&) {
            warnings.push_back("recorded seed '" + seed +
                               "' is not a number; keeping the "
                               "scenario's");
        }
    }
    return scenario;
}

/// The logger records the swarm, not what hostile writers inject (the agents count those).
/// Count and hash of every recorded (step, id) state in canonical order: equal to the engines'
/// "states" for a complete (lockstep) record.
nlohmann::json state_hash_json(
    const std::map<std::pair<std::uint64_t, std::uint32_t>, msg::AgentState>& by_step) {
    sim::StateHash h;
    const auto v = [](const msg::Vec3& a) { return Eigen::Vector3d(a[0], a[1], a[2]); };
    for (const auto& [key, s] : by_step) {
        h.add(s.id, s.step, v(s.position), v(s.velocity), v(s.euler), v(s.body_rates));
    }
    return {{"count", h.count()}, {"hash", h.hex()}};
}

/// The span of simulation time a state of this run can have [s]: from the epoch (t = 0, a
/// little before for clock offsets) to the duration plus the stop's grace. A state outside it
/// (t = 1e7 from a bit flip or a hostile writer) is not of this run, and would otherwise make
/// the frame grid span / dt long.
struct TimeSpan {
    double lo = 0.0;
    double hi = 0.0;
};
TimeSpan plausible_span(const sim::Scenario& scenario) {
    const double d = scenario.time.duration;
    return {-1.0, d + std::max(10.0, 0.1 * d)};
}

bool plausible(const msg::AgentState& s, std::uint32_t agents, const TimeSpan& span) {
    const auto& p = s.position;
    const auto& v = s.velocity;
    return s.id < agents && std::isfinite(s.t) && s.t >= span.lo && s.t <= span.hi &&
           std::isfinite(p[0] + p[1] + p[2]) && std::isfinite(v[0] + v[1] + v[2]) &&
           std::abs(p[0]) + std::abs(p[1]) + std::abs(p[2]) <= 1e6;
}

std::string fmt_span(const TimeSpan& s) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g, %g", s.lo, s.hi);
    return buf;
}

struct Used {
    msg::AgentState s;
    std::int64_t reception_ns = 0;
};

void write_states_csv(const fs::path& path, std::vector<Used>& states) {
    std::stable_sort(states.begin(), states.end(), [](const Used& a, const Used& b) {
        return a.s.id != b.s.id ? a.s.id < b.s.id : a.s.t < b.s.t;
    });
    std::ofstream out(path);
    if (!out) throw RuntimeError(path.string() + ": cannot write");
    out << "t,id,step,seq,phase,neighbours,x,y,z,vx,vy,vz,reception_ns\n";
    char buf[512];
    const Used* prev = nullptr;
    for (const auto& r : states) {
        const auto& s = r.s;
        // A repeated step keeps its first sample (as the resampler does).
        if (prev && prev->s.id == s.id && std::abs(prev->s.t - s.t) < 1e-9) continue;
        prev = &r;
        std::snprintf(buf, sizeof buf,
                      "%.17g,%u,%llu,%llu,%u,%u,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%lld\n", s.t,
                      s.id, static_cast<unsigned long long>(s.step),
                      static_cast<unsigned long long>(s.seq), s.phase, s.neighbours, s.position[0],
                      s.position[1], s.position[2], s.velocity[0], s.velocity[1], s.velocity[2],
                      static_cast<long long>(r.reception_ns));
        out << buf;
    }
    if (!out) throw RuntimeError(path.string() + ": write failed");
}

void write_link_stats_csv(
    const fs::path& path,
    const std::map<std::pair<std::uint32_t, std::uint32_t>, msg::LinkStats>& latest) {
    std::ofstream out(path);
    if (!out) throw RuntimeError(path.string() + ": cannot write");
    out << "receiver,sender,t,offered,dropped,delayed,used,rejected\n";
    for (const auto& [key, m] : latest) {
        out << m.receiver << ',' << m.sender << ',' << m.t << ',' << m.offered << ',' << m.dropped
            << ',' << m.delayed << ',' << m.used << ',' << m.rejected << '\n';
    }
    if (!out) throw RuntimeError(path.string() + ": write failed");
}

}  // namespace

void apply_flights(AnalysisOptions& options, const Flights& flights) {
    options.hold_s = kLaunchHoldS;
    options.partial =
        !flights.killed_at.empty() || !flights.started_late.empty() || !flights.irregular.empty();
    options.end_at = flights.killed_at;
}

AnalysisResult analyze_recording(const std::string& file, const fs::path& out_dir,
                                 const AnalysisOptions& o) {
    AnalysisResult result;
    auto reader = open_reader(file);
    const auto md = reader->metadata();
    const sim::Scenario scenario =
        o.scenario ? *o.scenario : recorded_scenario(file, md, result.warnings);
    const auto n_agents = static_cast<std::uint32_t>(scenario.agents.count);
    const TimeSpan span = plausible_span(scenario);

    // One pass over the states and the link statistics, in reception order.
    std::vector<StateSample> samples;
    std::vector<Used> used;
    std::map<std::pair<std::uint32_t, std::uint32_t>, msg::LinkStats> latest;
    // Every (step, id) once (the first received), for the trajectory hash of sim/state_hash.hpp.
    std::map<std::pair<std::uint64_t, std::uint32_t>, msg::AgentState> by_step;
    MessageFilter filter;
    filter.topics = {o.state_topic, o.stats_topic};
    auto cursor = reader->read(filter);
    SerializedMessage m;
    msg::AgentState s;
    msg::LinkStats ls;
    const auto undecodable = [&](std::string_view type) {
        return RecordingFormatError("recording '" + file + "': message " +
                                    std::to_string(m.writer_seq) + " of writer " +
                                    guid_to_hex(m.writer_guid) + " on '" + m.topic +
                                    "' does not decode as " + std::string(type));
    };
    while (cursor->next(m)) {
        if (m.topic == o.state_topic) {
            if (m.type != mw::codec::kStateType || !detail::decode(m.payload, s)) {
                throw undecodable(mw::codec::kStateType);
            }
            if (!plausible(s, n_agents, span)) {
                ++result.states_skipped;
                continue;
            }
            samples.push_back({s.id, s.t,
                               Eigen::Vector3d(s.position[0], s.position[1], s.position[2]),
                               Eigen::Vector3d(s.velocity[0], s.velocity[1], s.velocity[2])});
            if (o.write_states_csv) used.push_back({s, m.reception_timestamp_ns});
            by_step.try_emplace({s.step, s.id}, s);
        } else {
            const auto type = detail::type_name_of<msg::LinkStats>();
            if (m.type != type || !detail::decode(m.payload, ls)) throw undecodable(type);
            auto [it, fresh] = latest.try_emplace({ls.receiver, ls.sender}, ls);
            if (!fresh && ls.t >= it->second.t) it->second = ls;
        }
    }
    if (samples.empty()) {
        throw ConfigError(
            "recording '" + file + "' has no usable samples on '" + o.state_topic + "'" +
            (result.states_skipped ? " (" + std::to_string(result.states_skipped) +
                                         " skipped: foreign ids, non-finite states or t outside [" +
                                         fmt_span(span) + "] s)"
                                   : std::string()));
    }
    if (result.states_skipped) {
        result.warnings.push_back(std::to_string(result.states_skipped) +
                                  " state samples skipped (ids outside the scenario's " +
                                  std::to_string(n_agents) + " agents, non-finite, or t outside [" +
                                  fmt_span(span) + "] s)");
    }

    ResampleOptions ro;
    ro.dt = o.frame_dt > 0.0 ? o.frame_dt : scenario.time.output_interval;
    ro.align = true;
    ro.partial = o.partial;
    ro.max_gap_s = o.max_gap_s;
    ro.hold_s = o.hold_s;
    ro.end_at = o.end_at;
    auto rs = resample(std::move(samples), ro);
    sim::assign_origins(rs.frames, scenario);
    if (rs.agents != n_agents) {
        result.warnings.push_back("the recording has states of " + std::to_string(rs.agents) +
                                  " agents, the scenario " + std::to_string(n_agents));
    }
    result.states_used = rs.samples;
    result.agents = rs.agents;
    result.frames = rs.frames.size();
    result.grid_dt_s = rs.dt;
    result.interpolated = rs.interpolated;
    result.held = rs.held;

    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (ec) throw RuntimeError(out_dir.string() + ": cannot create directory: " + ec.message());
    sim::write_trajectory_csv(out_dir / "trajectory.csv", rs.frames);
    if (o.write_states_csv) write_states_csv(out_dir / "states.csv", used);

    nlohmann::json links = nullptr;
    if (!latest.empty()) {
        LinkTotals t;
        t.links = latest.size();
        for (const auto& [key, x] : latest) {
            t.offered += x.offered;
            t.dropped += x.dropped;
            t.delayed += x.delayed;
            t.used += x.used;
            t.rejected += x.rejected;
        }
        result.links = t;
        links = {{"offered", t.offered},
                 {"dropped", t.dropped},
                 {"delayed", t.delayed},
                 {"used", t.used},
                 {"rejected", t.rejected}};
        write_link_stats_csv(out_dir / "link_stats.csv", latest);
    }

    sim::RunInfo info = o.info;
    const double t_last = rs.frames.empty() ? 0.0 : rs.frames.back().t;
    const bool complete = t_last >= scenario.time.duration - 1.5 * rs.dt;
    info.interrupted = info.interrupted || !complete;
    info.extra["links"] = links;
    info.extra["recording"] = {
        {"file", file},
        {"vendor", get(md, meta::kVendor)},
        {"recorded_command_line", get(md, meta::kCommandLine)},
        {"closed_cleanly", get(md, meta::kClosed) == "1"},
        {"agents", rs.agents},
        {"grid_dt_s", rs.dt},
        {"frames", rs.frames.size()},
        {"partial_frames", o.partial},
        {"states_used", rs.samples},
        {"states_skipped", result.states_skipped},
        {"interpolated_values", rs.interpolated},
        {"hold_s", o.hold_s},
        {"held_values", rs.held},
        {"max_state_gap_s", rs.max_gap_s},
        {"directed_links", latest.size()},
        {"states", state_hash_json(by_step)},
    };
    result.summary = sim::make_summary(scenario, rs.frames, info);
    sim::write_json(out_dir / "summary.json", result.summary);
    return result;
}

}  // namespace swarm::recorder
