// `swarm analyze FILE --out DIR [--scenario FILE] [--dt S]`: the metrics and summary.json of
// `swarm sim`, computed from the recorded agent states, plus trajectory.csv (the format
// scripts/plot.py reads). The scenario comes from the recording's metadata unless given.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "swarm/app/command.hpp"
#include "swarm/common/error.hpp"
#include "swarm/recorder/info.hpp"
#include "swarm/recorder/resample.hpp"
#include "swarm/recorder/storage.hpp"
#include "swarm/sim/engine.hpp"
#include "swarm/sim/output.hpp"
#include "swarm/sim/scenario.hpp"
#include "typed.hpp"

namespace {

using namespace swarm;
namespace fs = std::filesystem;

struct AnalyzeOptions {
    std::string file;
    std::string out;
    std::string scenario;
    double dt = 0.0;
    std::string topic = std::string(mw::kStateTopic);
};

std::shared_ptr<spdlog::logger> logger() {
    auto l = spdlog::get("recorder");
    return l ? l : spdlog::stderr_color_mt("recorder");
}

std::string get(const std::map<std::string, std::string>& m, const char* key) {
    auto it = m.find(key);
    return it == m.end() ? std::string() : it->second;
}

int run_analyze(const AnalyzeOptions& o) {
    auto log = logger();
    if (o.dt < 0.0) throw ConfigError("--dt must be >= 0 s (0 = the scenario's output_interval)");
    auto reader = recorder::open_reader(o.file);
    const auto md = reader->metadata();

    sim::Scenario scenario;
    if (!o.scenario.empty()) {
        scenario = sim::load_scenario(o.scenario);
    } else {
        const std::string text = get(md, recorder::meta::kScenario);
        if (text.empty()) {
            throw ConfigError("recording '" + o.file +
                              "' holds no scenario (record with --scenario, or pass "
                              "--scenario FILE)");
        }
        // Relative paths in the scenario (e.g. the airframe) resolve against its original
        // directory when it still exists, else against the recording's directory.
        fs::path base = fs::path(get(md, recorder::meta::kScenarioPath)).parent_path();
        std::error_code ec;
        if (base.empty() || !fs::is_directory(base, ec)) base = fs::path(o.file).parent_path();
        scenario = sim::parse_scenario(text, o.file + " (recorded scenario)", {}, base);
    }
    if (const std::string seed = get(md, recorder::meta::kSeed); !seed.empty() && o.scenario.empty()) {
        try {
            scenario.seed = std::stoull(seed);
        } catch (const std::exception&) {
            log->warn("recorded seed '{}' is not a number; keeping the scenario's", seed);
        }
    }

    // Decode the states.
    std::vector<recorder::StateSample> samples;
    recorder::MessageFilter filter;
    filter.topics = {o.topic};
    auto cursor = reader->read(filter);
    recorder::SerializedMessage m;
    msg::AgentState s;
    while (cursor->next(m)) {
        if (m.type != mw::codec::kStateType || !recorder::detail::decode(m.payload, s)) {
            throw recorder::RecordingFormatError(
                "recording '" + o.file + "': message " + std::to_string(m.writer_seq) +
                " of writer " + recorder::guid_to_hex(m.writer_guid) + " on '" + m.topic +
                "' does not decode as " + std::string(mw::codec::kStateType));
        }
        samples.push_back({s.id, s.t, Eigen::Vector3d(s.position[0], s.position[1], s.position[2]),
                           Eigen::Vector3d(s.velocity[0], s.velocity[1], s.velocity[2])});
    }
    if (samples.empty()) {
        throw ConfigError("recording '" + o.file + "' has no samples on '" + o.topic + "'");
    }

    const double dt = o.dt > 0.0 ? o.dt : scenario.time.output_interval;
    auto result = recorder::resample(std::move(samples), dt, true);
    const sim::Schedule schedule(scenario);
    for (auto& f : result.frames) {
        f.origin = schedule.formation_origin(std::llround(f.t / schedule.dt()));
    }
    if (static_cast<int>(result.agents) != scenario.agents.count) {
        log->warn("the recording has {} agents, the scenario {}", result.agents,
                  scenario.agents.count);
    }

    const fs::path out_dir(o.out);
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (ec) throw RuntimeError("--out '" + o.out + "': cannot create: " + ec.message());
    sim::write_trajectory_csv(out_dir / "trajectory.csv", result.frames);

    sim::RunInfo info;
    info.engine = "recording";
    info.command_line = app::command_line();
    const double t_last = result.frames.empty() ? 0.0 : result.frames.back().t;
    info.interrupted = t_last < scenario.time.duration - 1.5 * dt;
    info.extra["recording"] = {
        {"file", o.file},
        {"vendor", get(md, recorder::meta::kVendor)},
        {"recorded_command_line", get(md, recorder::meta::kCommandLine)},
        {"closed_cleanly", get(md, recorder::meta::kClosed) == "1"},
        {"agents", result.agents},
        {"grid_dt_s", result.dt},
        {"frames", result.frames.size()},
        {"interpolated_values", result.interpolated},
        {"max_state_gap_s", result.max_gap_s},
    };
    const auto summary = sim::make_summary(scenario, result.frames, info);
    sim::write_json(out_dir / "summary.json", summary);
    log->info("{} agents, {} frames (dt {} s, {} interpolated values) -> {}/summary.json, "
              "trajectory.csv", result.agents, result.frames.size(), result.dt,
              result.interpolated, out_dir.string());
    return kExitOk;
}

const app::CommandRegistrar kAnalyze{
    "analyze", "Metrics and summary.json (as swarm sim) from a recording's agent states",
    [](CLI::App& cmd) {
        auto o = std::make_shared<AnalyzeOptions>();
        cmd.add_option("file", o->file, "Recording file")->required();
        cmd.add_option("--out", o->out, "Output directory (summary.json, trajectory.csv)")
            ->required();
        cmd.add_option("--scenario", o->scenario,
                       "Scenario file (default: the one stored in the recording)");
        cmd.add_option("--dt", o->dt,
                       "Frame spacing [s] (default: the scenario's time.output_interval)");
        return [o] { return run_analyze(*o); };
    }};

}  // namespace
