// `swarm analyze FILE --out DIR [--scenario FILE] [--dt S] [--max-gap S] [--hold S]
// [--full-frames] [--states-csv]`: the
// metrics and summary.json of `swarm sim`, computed from the recorded agent states, plus
// trajectory.csv (the format scripts/plot.py reads) and link_stats.csv. The scenario comes from
// the recording's metadata unless given. The work is recorder::analyze_recording(), the same
// function `swarm launch` calls for its summary.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <memory>
#include <string>

#include "swarm/app/command.hpp"
#include "swarm/common/error.hpp"
#include "swarm/common/log.hpp"
#include "swarm/recorder/analysis.hpp"
#include "swarm/sim/scenario.hpp"

namespace {

using namespace swarm;

struct AnalyzeOptions {
    std::string file;
    std::string out;
    std::string scenario;
    double dt = 0.0;
    double max_gap = 0.5;
    double hold = 0.0;
    bool states_csv = false;
    bool full_frames = false;
};

std::shared_ptr<spdlog::logger> logger() {
    static const auto log = swarm::named_logger("recorder");
    return log;
}

int run_analyze(const AnalyzeOptions& o) {
    auto log = logger();
    if (!(o.dt >= 0.0 && o.dt <= 1e4)) {
        throw ConfigError("--dt must be in [0, 1e4] s (0 = the scenario's output_interval)");
    }
    if (!(o.max_gap > 0.0 && o.max_gap <= 1e6))
        throw ConfigError("--max-gap must be in (0, 1e6] s");
    if (!(o.hold >= 0.0 && o.hold <= 1e6)) throw ConfigError("--hold must be in [0, 1e6] s");
    recorder::AnalysisOptions ao;
    if (!o.scenario.empty()) ao.scenario = sim::load_scenario(o.scenario);
    ao.frame_dt = o.dt;
    ao.max_gap_s = o.max_gap;
    ao.hold_s = o.hold;
    ao.partial = !o.full_frames;
    ao.write_states_csv = o.states_csv;
    ao.info.engine = "recording";
    ao.info.command_line = app::command_line();
    const auto r = recorder::analyze_recording(o.file, o.out, ao);
    for (const auto& w : r.warnings) log->warn("{}", w);
    log->info(
        "{} agents, {} frames (dt {} s, {} interpolated values, {} held) -> {}/summary.json, "
        "trajectory.csv",
        r.agents, r.frames, r.grid_dt_s, r.interpolated, r.held, o.out);
    return kExitOk;
}

const app::CommandRegistrar kAnalyze{
    "analyze", "Metrics and summary.json (as swarm sim) from a recording's agent states",
    [](CLI::App& cmd) {
        auto o = std::make_shared<AnalyzeOptions>();
        cmd.add_option("file", o->file, "Recording file")->required();
        cmd.add_option("--out", o->out,
                       "Output directory (summary.json, trajectory.csv, link_stats.csv)")
            ->required();
        cmd.add_option("--scenario", o->scenario,
                       "Scenario file (default: the one stored in the recording)");
        cmd.add_option("--dt", o->dt,
                       "Frame spacing [s] (default: the scenario's time.output_interval)");
        cmd.add_option("--max-gap", o->max_gap,
                       "Leave an agent out of a frame when its states around it are further "
                       "apart [s]")
            ->capture_default_str();
        cmd.add_option("--hold", o->hold,
                       "Keep an agent's latest state in the frames up to this long after it when "
                       "no later state follows within --max-gap [s] (states lost at the end of a "
                       "run; swarm launch uses 0.5)")
            ->capture_default_str();
        cmd.add_flag("--full-frames", o->full_frames,
                     "Every frame holds every agent (the agents' common time span, interpolated "
                     "across lost states): for a run in which no agent joined late or stopped "
                     "early whose recorder lost states, e.g. under real transport loss");
        cmd.add_flag("--states-csv", o->states_csv,
                     "Also write states.csv (every used state sample)");
        return [o] { return run_analyze(*o); };
    }};

}  // namespace
