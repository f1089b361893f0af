// `swarm sim`: run a scenario with the in-process engine and write its outputs.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "swarm/agent/network_engine.hpp"
#include "swarm/app/command.hpp"
#include "swarm/common/error.hpp"
#include "swarm/common/log.hpp"
#include "swarm/sim/engine.hpp"
#include "swarm/sim/output.hpp"
#include "swarm/sim/scenario.hpp"

namespace {

struct SimOptions {
    std::string scenario;
    std::optional<std::uint64_t> seed;
    std::string out;
    std::optional<double> duration;
    std::vector<std::string> overrides;
    std::string neighbours = "cells";
    int threads = 1;
    std::string engine = "auto";
};

std::shared_ptr<spdlog::logger> logger() {
    static const auto log = swarm::named_logger("sim", "%n: %v");
    return log;
}

int run_sim(const SimOptions& o) {
    using namespace swarm;
    std::vector<std::string> overrides = o.overrides;
    if (o.duration) overrides.push_back("time.duration=" + std::to_string(*o.duration));
    if (o.seed) overrides.push_back("seed=" + std::to_string(*o.seed));
    sim::Scenario scenario = sim::load_scenario(o.scenario, overrides);

    const std::filesystem::path out_dir =
        o.out.empty() ? std::filesystem::path("results") /
                            (scenario.name + "-seed" + std::to_string(scenario.seed))
                      : std::filesystem::path(o.out);
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    if (ec) throw RuntimeError(out_dir.string() + ": cannot create directory: " + ec.message());

    auto log = logger();
    const bool network =
        o.engine == "network" || (o.engine == "auto" && agent::NetworkEngine::required(scenario));
    std::unique_ptr<sim::Stepper> stepper;
    if (network) {
        // The agents' receive path steps at their control period.
        const sim::Scenario grid = agent::on_control_grid(scenario);
        if (grid.time.dt != scenario.time.dt) {
            log->warn(
                "network engine: dt = 1 / network.state_rate_hz = {} s (time.dt = {} s "
                "is not used)",
                grid.time.dt, scenario.time.dt);
        }
        scenario = grid;
        stepper = std::make_unique<agent::NetworkEngine>(scenario);
    } else {
        const auto search = o.neighbours == "brute"    ? sim::NeighbourSearch::kBruteForce
                            : o.neighbours == "kdtree" ? sim::NeighbourSearch::kKdTree
                                                       : sim::NeighbourSearch::kCellList;
        auto e = std::make_unique<sim::Engine>(scenario, search);
        e->set_threads(o.threads);
        stepper = std::move(e);
    }
    sim::Stepper& engine = *stepper;
    log->info("{}: {} agents, {} s at dt = {} s, seed {}, {} engine -> {}", scenario.name,
              engine.size(), scenario.time.duration, engine.dt(), scenario.seed,
              network ? "network (agents' link model)" : "snapshot", out_dir.string());

    const auto wall0 = std::chrono::steady_clock::now();
    auto last_report = wall0;
    sim::RunHooks hooks;
    hooks.stop = [] { return app::stop_requested(); };
    hooks.progress_interval_steps = 200;
    hooks.progress = [&](double fraction, double t) {
        const auto now = std::chrono::steady_clock::now();
        const double elapsed = std::chrono::duration<double>(now - wall0).count();
        if (elapsed < 2.0 || std::chrono::duration<double>(now - last_report).count() < 2.0) {
            return;
        }
        last_report = now;
        const double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
        log->info("{:5.1f}%  t = {:.1f} / {:.1f} s  elapsed {:.1f} s  ETA {:.1f} s",
                  100.0 * fraction, t, scenario.time.duration, elapsed, eta);
    };
    const sim::RunOutput result = sim::run(engine, scenario, hooks);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

    sim::write_trajectory_csv(out_dir / "trajectory.csv", result.frames);
    if (!result.telemetry_names.empty()) {
        sim::write_telemetry_csv(out_dir / "telemetry.csv", result.frames, result.telemetry_names,
                                 result.telemetry);
    }
    sim::RunInfo info;
    info.engine = network ? "sim-network" : "sim";
    info.command_line = app::command_line();
    info.interrupted = result.interrupted;
    info.wall_time_s = wall;
    info.extra["neighbour_search"] = network ? "kdtree-per-agent" : o.neighbours;
    info.extra["threads"] = network ? 1 : o.threads;
    info.extra["states"] = {{"count", result.state_count}, {"hash", result.state_hash_hex}};
    if (network) {
        const agent::LinkTotals l = static_cast<agent::NetworkEngine&>(engine).totals();
        info.extra["links"] = {{"offered", l.offered},   {"dropped", l.dropped},
                               {"delayed", l.delayed},   {"used", l.used},
                               {"rejected", l.rejected}, {"expired", l.expired}};
    } else {
        // Ideal links: every agent receives every other agent's state at every step.
        const auto n = static_cast<std::uint64_t>(engine.size());
        const auto delivered =
            n * (n > 0 ? n - 1 : 0) * static_cast<std::uint64_t>(engine.step_index());
        info.extra["links"] = {{"offered", delivered}, {"dropped", 0},  {"delayed", 0},
                               {"used", delivered},    {"rejected", 0}, {"expired", 0}};
    }
    const auto summary =
        sim::make_summary(scenario, result.frames, info, result.vehicle_statistics);
    sim::write_json(out_dir / "summary.json", summary);

    const double simulated = result.frames.empty() ? 0.0 : result.frames.back().t;
    log->info("{:.1f} simulated s in {:.2f} wall s ({:.0f}x real time)", simulated, wall,
              wall > 0 ? simulated / wall : 0.0);
    for (const auto& p : summary["phases"]) {
        std::string rings;
        for (const auto& r : p["rings"]) {
            rings += fmt::format(" {}@{:.2f}m", r["count"].get<int>(), r["radius"].get<double>());
        }
        log->info("phase {} [{:g}, {:g}) s: rings{}; max|sigma| {:.3g} m; converged {}",
                  p["name"].get<std::string>(), p["t_start"].get<double>(),
                  p["t_end"].get<double>(), rings,
                  p["max_abs_sigma"].is_null() ? 0.0 : p["max_abs_sigma"].get<double>(),
                  p["converged"].get<bool>() ? "yes" : "no");
    }
    log->info("wrote {}/trajectory.csv{} and summary.json", out_dir.string(),
              result.telemetry_names.empty() ? "" : ", telemetry.csv");
    if (result.interrupted) {
        log->warn("interrupted at t = {:.2f} s; outputs hold the run so far", simulated);
        return kExitInterrupted;
    }
    return kExitOk;
}

const swarm::app::CommandRegistrar kRegisterSim{
    "sim", "Run a scenario with the in-process engine (no DDS) and write its results",
    [](CLI::App& cmd) {
        auto o = std::make_shared<SimOptions>();
        cmd.add_option("scenario", o->scenario, "Scenario YAML file (see docs/scenario-format.md)")
            ->required()
            ->check(CLI::ExistingFile);
        cmd.add_option("--seed", o->seed,
                       "Run seed: initial conditions (unless agents.init.seed is set) and the "
                       "switch perturbations. Default: the scenario's `seed`");
        cmd.add_option("--out", o->out,
                       "Output directory for trajectory.csv, telemetry.csv (6-DOF models) and "
                       "summary.json. Default: results/<scenario>-seed<N>");
        cmd.add_option("--duration", o->duration, "Simulated time [s] (overrides time.duration)")
            ->check(CLI::PositiveNumber);
        cmd.add_option("--set", o->overrides,
                       "Override a scenario field, validated like the file: FIELD=VALUE, e.g. "
                       "--set phases[0].mu=0.5 --set network.sensing_radius=10 "
                       "--set agents.count=20 (repeatable)")
            ->allow_extra_args(false);
        cmd.add_option("--neighbours", o->neighbours,
                       "Neighbour search for a finite sensing radius: cells (default: uniform "
                       "grid), kdtree or brute (linear scan); all give the same result")
            ->check(CLI::IsMember({"cells", "kdtree", "brute"}));
        cmd.add_option("--threads", o->threads,
                       "Threads stepping the agents (snapshot engine; the result is the same for "
                       "any count). Default 1")
            ->check(CLI::Range(1, 256));
        cmd.add_option("--engine", o->engine,
                       "auto (default): the network engine when links are impaired or "
                       "network.dead_reckoning is set, else the snapshot engine | snapshot: one "
                       "cell list per step, every agent sees every state at once | network: the "
                       "distributed agents' receive path in memory (link model, latency queue, "
                       "peer table), equal to `swarm launch --time lockstep`")
            ->check(CLI::IsMember({"auto", "snapshot", "network"}))
            ->capture_default_str();
        cmd.footer(
            "Exit codes: 0 done, 1 run-time failure, 2 bad scenario or command line, 130 "
            "interrupted (Ctrl-C; the outputs then hold the run so far).\n"
            "Progress is logged on stderr for runs longer than 2 s.");
        return [o] { return run_sim(*o); };
    }};

}  // namespace
