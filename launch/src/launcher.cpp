#include "swarm/launch/launcher.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "swarm/common/child.hpp"
#include "swarm/common/clock.hpp"
#include "swarm/common/error.hpp"
#include "swarm/common/log.hpp"
#include "swarm/mw/participant.hpp"
#include "swarm/recorder/analysis.hpp"
#include "swarm/sim/engine.hpp"
#include "swarm/sim/output.hpp"
#include "swarm/sim/scenario.hpp"

namespace swarm::launch {

namespace {

std::shared_ptr<spdlog::logger> logger() {
    static const auto log = swarm::named_logger("launch");
    return log;
}

std::string self_exe() {
    std::error_code ec;
    auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) throw RuntimeError("cannot resolve /proc/self/exe: " + ec.message());
    return p.string();
}

struct Child {
    std::string name;
    pid_t pid = -1;
    bool running = false;
    int exit_code = -1;  ///< exit status, or 128 + signal
    bool expected_kill = false;
    int signal = 0;       ///< the signal that ended it (0: it exited)
    bool forced = false;  ///< SIGKILLed by stop_all after its grace period
    int stops = 0;        ///< times waitpid saw it stopped (SIGSTOP, SIGTSTP, ...)
    int continues = 0;    ///< times waitpid saw it continued (SIGCONT)
};

/// Spawns argv with stdout and stderr appended to log_file; it dies with the launcher, even a
/// SIGKILLed one (common/child.hpp).
pid_t spawn(const std::vector<std::string>& argv, const std::filesystem::path& log_file) {
    return spawn_child(argv, log_file, /*append=*/true);
}

void reap(std::vector<Child>& children) {
    for (auto& c : children) {
        if (!c.running) continue;
        int status = 0;
        // Stops and continues are seen too (a fault campaign's SIGSTOP / SIGCONT, a debugger):
        // counted for the summary, the child still runs. Two events between two calls are
        // one here (the kernel reports the child's latest state change).
        const pid_t r = waitpid(c.pid, &status, WNOHANG | WUNTRACED | WCONTINUED);
        if (r == c.pid && WIFSTOPPED(status)) {
            ++c.stops;
        } else if (r == c.pid && WIFCONTINUED(status)) {
            ++c.continues;
        } else if (r == c.pid) {
            c.running = false;
            c.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
            c.exit_code = WIFEXITED(status) ? WEXITSTATUS(status)
                                            : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
        }
    }
}

bool any_running(const std::vector<Child>& children) {
    for (const auto& c : children) {
        if (c.running) return true;
    }
    return false;
}

/// SIGTERM to every running child, SIGKILL after the grace period.
void stop_all(std::vector<Child>& children, double grace) {
    for (auto& c : children) {
        if (c.running) kill(c.pid, SIGTERM);
    }
    const auto t0 = std::chrono::steady_clock::now();
    while (any_running(children)) {
        reap(children);
        if (std::chrono::steady_clock::now() - t0 > std::chrono::duration<double>(grace)) {
            for (auto& c : children) {
                if (c.running) {
                    logger()->warn("{} did not stop within {} s: SIGKILL", c.name, grace);
                    kill(c.pid, SIGKILL);
                    c.forced = true;
                }
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
            reap(children);
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
}

}  // namespace

AgentEvent parse_agent_event(const std::string& text, const std::string& option) {
    const auto eq = text.find('=');
    try {
        if (eq == std::string::npos) throw std::invalid_argument("no '='");
        AgentEvent e;
        e.id = static_cast<std::uint32_t>(std::stoul(text.substr(0, eq)));
        e.t = std::stod(text.substr(eq + 1));
        if (!(e.t >= 0.0)) throw std::invalid_argument("negative time");
        return e;
    } catch (const std::exception&) {
        throw ConfigError(option + " " + text + ": expected ID=T (agent id, time >= 0 s)");
    }
}

int run_launch(const LaunchOptions& o) {
    using namespace std::chrono_literals;
    auto log = logger();
    if (o.out.empty()) throw ConfigError("--out DIR is required");
    if (o.dds != "fastdds" && o.dds != "cyclonedds" && o.dds != "mixed") {
        throw ConfigError("--dds " + o.dds + ": expected fastdds, cyclonedds or mixed");
    }
    // One list of overrides for every process, so they all load the same scenario.
    std::vector<std::string> common = o.overrides;
    if (o.agents) common.push_back("agents.count=" + std::to_string(*o.agents));
    if (o.duration) common.push_back("time.duration=" + std::to_string(*o.duration));
    if (o.seed) common.push_back("seed=" + std::to_string(*o.seed));
    const sim::Scenario scenario = sim::load_scenario(o.scenario, common);
    const int n = scenario.agents.count;
    for (const auto& e : o.start_late) {
        if (e.id >= static_cast<std::uint32_t>(n))
            throw ConfigError("--start-late: no agent " + std::to_string(e.id));
    }
    for (const auto& e : o.kill) {
        if (e.id >= static_cast<std::uint32_t>(n))
            throw ConfigError("--kill: no agent " + std::to_string(e.id));
    }
    const double dt = 1.0 / scenario.network.state_rate_hz;
    const bool lockstep = o.time == "lockstep";
    if (o.time != "realtime" && !lockstep) {
        throw ConfigError("--time " + o.time + ": expected realtime or lockstep");
    }
    if (lockstep && !o.start_late.empty()) {
        throw ConfigError(
            "--start-late is not available with --time lockstep: the members of a "
            "lockstep run are fixed when it starts");
    }
    if (lockstep && std::abs(scenario.time.dt - dt) > 1e-12 * dt) {
        log->warn(
            "time.dt = {} s differs from the control period 1 / network.state_rate_hz = {} "
            "s: lockstep agents step at the control period, so `swarm sim` of this "
            "scenario differs unless it uses the network engine",
            scenario.time.dt, dt);
    }

    const std::filesystem::path dir(o.out);
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw RuntimeError(dir.string() + ": cannot create directory: " + ec.message());

    const auto vendor_of = [&](std::uint32_t id) -> std::string {
        if (o.dds != "mixed") return o.dds;
        return id % 2 == 0 ? "cyclonedds" : "fastdds";
    };
    const std::string logger_vendor = o.dds == "mixed" ? "cyclonedds" : o.dds;
    const std::string supervisor_vendor = o.dds == "mixed" ? "fastdds" : o.dds;

    // The launcher's own participant: the epoch (for --start-late / --kill) and the progress
    // line's state count. The run's data comes from the recorder.
    mw::ParticipantConfig pc;
    pc.vendor = mw::parse_vendor(logger_vendor);
    pc.domain = o.domain;
    pc.name = "launch_logger";
    // DDS Security: every child gets the keystore; each uses its own identity (docs/security.md).
    const std::string security =
        o.security.empty() ? std::string() : std::filesystem::absolute(o.security).string();
    pc.security = mw::maybe_security(security, mw::kLauncherIdentity);
    auto participant = mw::make_participant(pc);
    // Realtime: states counted for the progress line. Lockstep: the grants say how far the run
    // is, and one reader fewer means 1 / (N + 2) fewer deliveries per step.
    auto states_in = lockstep
                         ? nullptr
                         : participant->reader<msg::AgentState>(std::string(mw::kStateTopic),
                                                                "state_record", mw::kAllPartitions);
    auto run_in = participant->reader<msg::RunControl>();
    // Lockstep: simulation time is the latest grant's (for --kill and the progress line).
    auto clock_in = lockstep ? participant->reader<msg::ClockGrant>() : nullptr;

    const std::string exe = self_exe();
    const auto base_args = [&](const std::string& cmd, const std::string& vendor) {
        std::vector<std::string> a{
            exe,           cmd,        "--scenario", o.scenario,
            "--dds",       vendor,     "--domain",   std::to_string(o.domain),
            "--log-level", o.log_level};
        for (const auto& s : common) {
            a.push_back("--set");
            a.push_back(s);
        }
        if (cmd != "record") a.insert(a.end(), {"--time", o.time});
        if (!security.empty()) a.insert(a.end(), {"--security", security});
        return a;
    };
    // The recorder (a separate `swarm record` process, the same one a user would run) joins
    // before the agents so the record holds the whole run; it is stopped after the agents (see
    // below), not by the run's stop command. It stores the scenario with every override, and
    // the agents' step (the control period) as time.dt, so `swarm analyze` of the record
    // reproduces this summary.
    std::vector<Child> recorder;
    const std::filesystem::path record_file = dir / "record.swrec";
    if (o.record) {
        std::vector<std::string> a{
            exe,        "record",           "--out",    record_file.string(),     "--overwrite",
            "--dds",    logger_vendor,      "--domain", std::to_string(o.domain), "--scenario",
            o.scenario, "--ignore-run-stop"};
        if (o.seed) a.insert(a.end(), {"--seed", std::to_string(*o.seed)});
        for (const auto& s : common) a.insert(a.end(), {"--set", s});
        a.insert(a.end(), {"--set", fmt::format("time.dt={}", dt)});
        if (!security.empty()) a.insert(a.end(), {"--security", security});
        if (lockstep) {
            // Lockstep states are VOLATILE: the time master starts only once the recorder has
            // matched every agent's writer, or the record would miss the first steps.
            a.insert(a.end(),
                     {"--state-qos", "state_lockstep", "--ready-file",
                      (dir / "recorder.ready").string(), "--ready-writers", std::to_string(n)});
        }
        recorder.resize(1);
        recorder[0].name = "recorder";
        recorder[0].pid = spawn(a, dir / "recorder.log");
        recorder[0].running = true;
    }
    // Discovery among N participants on unicast loopback grows with N (60 Cyclone agents under
    // load took over 30 s to see each other): the supervisor waits 1 s per agent, at least 30 s.
    const int discovery_wait_s = std::max(30, n);
    // Until the RunControl an agent waits for the recorder's readiness (lockstep, up to 60 s)
    // and that discovery wait; unless the user gave an agent --start-timeout.
    const bool agents_own_start_timeout =
        std::any_of(o.agent_args.begin(), o.agent_args.end(),
                    [](const std::string& x) { return x.rfind("--start-timeout", 0) == 0; });
    std::vector<Child> agents(static_cast<std::size_t>(n));
    const auto start_agent = [&](std::uint32_t id, bool join) {
        auto a = base_args("agent", vendor_of(id));
        if (join) a.push_back("--join");
        a.insert(a.end(), {"--id", std::to_string(id), "--counters",
                           (dir / ("agent_" + std::to_string(id) + ".counters.json")).string()});
        if (!agents_own_start_timeout) {
            a.insert(a.end(), {"--start-timeout", std::to_string(90 + discovery_wait_s)});
        }
        a.insert(a.end(), o.agent_args.begin(), o.agent_args.end());
        Child& c = agents[id];
        c.name = "agent " + std::to_string(id);
        c.pid = spawn(a, dir / ("agent_" + std::to_string(id) + ".log"));
        c.running = true;
    };
    std::map<std::uint32_t, double> late;
    for (const auto& e : o.start_late) late[e.id] = e.t;
    for (std::uint32_t id = 0; id < static_cast<std::uint32_t>(n); ++id) {
        if (!late.count(id)) start_agent(id, false);
    }
    if (lockstep && !recorder.empty()) {
        const auto ready = dir / "recorder.ready";
        const auto t0 = std::chrono::steady_clock::now();
        std::error_code rec_ec;
        while (!std::filesystem::exists(ready, rec_ec) && !o.stop()) {
            reap(recorder);
            if (!recorder[0].running ||
                std::chrono::steady_clock::now() - t0 > std::chrono::seconds(60)) {
                log->warn(
                    "the recorder did not match the {} agents' state writers; the record "
                    "may miss the first steps",
                    n);
                break;
            }
            std::this_thread::sleep_for(20ms);
        }
    }
    std::vector<Child> supervisor(1);
    {
        auto a = base_args("supervisor", supervisor_vendor);
        a.insert(a.end(), {"--wait-agents", std::to_string(n - static_cast<int>(late.size())),
                           "--wait-timeout", std::to_string(discovery_wait_s), "--start-delay",
                           std::to_string(o.start_delay)});
        if (lockstep) {
            a.insert(a.end(),
                     {"--rtf", std::to_string(o.rtf), "--member-timeout",
                      std::to_string(o.member_timeout), "--window", std::to_string(o.window),
                      "--result", (dir / "lockstep.json").string()});
        }
        supervisor[0].name = "supervisor";
        supervisor[0].pid = spawn(a, dir / "supervisor.log");
        supervisor[0].running = true;
    }
    log->info("{}: {} agents over {} on domain {}, {} s -> {}", scenario.name, n, o.dds, o.domain,
              scenario.time.duration, dir.string());

    std::size_t state_samples = 0;  // received by the launcher (progress line only)
    std::vector<mw::Received<msg::AgentState>> sbuf;
    std::vector<mw::Received<msg::RunControl>> rbuf;
    std::optional<std::int64_t> epoch;
    std::map<std::uint32_t, double> kills;
    for (const auto& e : o.kill) kills[e.id] = e.t;
    const auto wall0 = std::chrono::steady_clock::now();
    auto last_progress = wall0;
    const double wall_limit = o.wall_limit ? *o.wall_limit
                              : !lockstep  ? scenario.time.duration + 120.0
                              : o.rtf > 0  ? scenario.time.duration / o.rtf + 120.0
                                           : 4.0 * scenario.time.duration + 300.0;
    std::vector<mw::Received<msg::ClockGrant>> gbuf;
    double granted_t = -1.0;  // lockstep: t every member has reached (the latest grant's t)
    std::optional<std::chrono::steady_clock::time_point> first_grant;  // lockstep: stepping began
    bool interrupted = false;
    bool timed_out = false;
    std::size_t last_samples = 0;

    const auto drain = [&] {
        if (states_in) {
            sbuf.clear();
            states_in->take(sbuf);
            state_samples += sbuf.size();
        }
        rbuf.clear();
        run_in->take(rbuf);
        for (const auto& r : rbuf) {
            if (r.data.state == 0 && !epoch) epoch = r.data.epoch_ns;
        }
        if (clock_in) {
            gbuf.clear();
            clock_in->take(gbuf);
            for (const auto& g : gbuf) granted_t = std::max(granted_t, g.data.t);
            if (!gbuf.empty() && !first_grant) first_grant = std::chrono::steady_clock::now();
        }
    };

    bool recorder_died = false;
    while (true) {
        drain();
        reap(agents);
        reap(supervisor);
        reap(recorder);
        // The run is recorded or it is nothing: summary.json comes from the record. A recorder
        // that exits during the run (disk full, killed) ends it now, with its name, instead of
        // a run that goes on unrecorded to the end.
        if (!recorder.empty() && !recorder[0].running) {
            log->error(
                "the recorder exited during the run (exit {}): stopping every process, see {}",
                recorder[0].exit_code, (dir / "recorder.log").string());
            recorder_died = true;
            break;
        }
        if (o.stop()) {
            log->warn("interrupted: stopping every process");
            interrupted = true;
            break;
        }
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
        if (wall > wall_limit) {
            log->error("run did not end within {} s: stopping every process", wall_limit);
            timed_out = true;
            break;
        }
        const double t = lockstep ? (epoch ? granted_t : -1.0)
                         : epoch  ? static_cast<double>(realtime_ns() - *epoch) * 1e-9
                                  : -1.0;
        if (epoch) {
            for (auto it = late.begin(); it != late.end();) {
                if (t >= it->second) {
                    log->info("starting agent {} late at t = {:.2f} s", it->first, t);
                    start_agent(it->first, true);
                    it = late.erase(it);
                } else {
                    ++it;
                }
            }
            for (auto it = kills.begin(); it != kills.end();) {
                Child& c = agents[it->first];
                if (t >= it->second && c.running) {
                    log->info("SIGKILL agent {} at t = {:.2f} s", it->first, t);
                    kill(c.pid, SIGKILL);
                    c.expected_kill = true;
                    it = kills.erase(it);
                } else {
                    ++it;
                }
            }
        }
        if (!any_running(agents) && !any_running(supervisor) && late.empty()) break;
        if (!supervisor[0].running && supervisor[0].exit_code != 0) {
            log->error("the supervisor failed (exit {}): stopping the agents",
                       supervisor[0].exit_code);
            break;
        }
        const auto now = std::chrono::steady_clock::now();
        if (o.progress && now - last_progress >= 2s) {
            int alive = 0;
            for (const auto& c : agents) alive += c.running;
            const double span = std::chrono::duration<double>(now - last_progress).count();
            if (lockstep) {
                const double stepping =
                    first_grant ? std::chrono::duration<double>(now - *first_grant).count() : 0.0;
                log->info("t = {:7.2f} / {:.1f} s | agents running {}/{} | {:.1f}x real time",
                          std::max(t, 0.0), scenario.time.duration, alive, n,
                          stepping > 0.0 ? std::max(t, 0.0) / stepping : 0.0);
            } else {
                log->info(
                    "t = {:7.2f} / {:.1f} s | agents running {}/{} | states {:.0f}/s ({:.0f}/s "
                    "expected)",
                    std::max(t, 0.0), scenario.time.duration, alive, n,
                    static_cast<double>(state_samples - last_samples) / span, alive / dt);
            }
            last_samples = state_samples;
            last_progress = now;
        }
        std::this_thread::sleep_for(20ms);
    }
    if (interrupted || timed_out || recorder_died || any_running(agents) ||
        any_running(supervisor)) {
        stop_all(supervisor, o.grace);
        stop_all(agents, o.grace);
    }
    // The recorder keeps going past the run's stop command until every agent has exited (each
    // publishes its final LinkStats and waits for delivery before it exits), so the record holds
    // them all; then SIGTERM (it flushes and exits 130).
    std::this_thread::sleep_for(200ms);
    stop_all(recorder, o.grace);
    drain();
    const double wall_time =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

    bool failed = timed_out || recorder_died;
    // What happened to the processes from outside (a fault campaign, an operator): every
    // child that was stopped, continued or ended by a signal, by name.
    nlohmann::json faults = nlohmann::json::object();
    int faults_seen = 0;
    const auto count_faults = [&](const std::vector<Child>& children) {
        for (const auto& c : children) {
            // Not exit 130 (the children's own "interrupted"), not our own SIGKILL.
            const int sig = c.forced ? 0 : c.signal;
            if (c.stops == 0 && c.continues == 0 && sig == 0) continue;
            faults[c.name] = {{"stopped", c.stops},
                              {"continued", c.continues},
                              {"signal", sig == 0 ? nlohmann::json(nullptr) : nlohmann::json(sig)},
                              {"expected", c.expected_kill}};
            faults_seen += c.stops + (sig != 0 && !c.expected_kill);
        }
    };
    count_faults(agents);
    count_faults(supervisor);
    count_faults(recorder);
    if (faults_seen > 0)
        log->warn("{} fault(s) seen on the processes: {}", faults_seen, faults.dump());
    nlohmann::json exits = nlohmann::json::object();
    nlohmann::json killed = nlohmann::json::array();
    for (std::size_t i = 0; i < agents.size(); ++i) {
        const Child& c = agents[i];
        exits[std::to_string(i)] = c.exit_code;
        if (c.expected_kill) {
            killed.push_back(i);
            continue;
        }
        const bool ok =
            c.exit_code == 0 || ((interrupted || recorder_died) && c.exit_code == kExitInterrupted);
        if (!ok) {
            failed = true;
            log->error("{} failed (exit {}), see {}", c.name, c.exit_code,
                       (dir / ("agent_" + std::to_string(i) + ".log")).string());
        }
    }
    if (!(supervisor[0].exit_code == 0 ||
          ((interrupted || recorder_died) && supervisor[0].exit_code == kExitInterrupted))) {
        failed = true;
        log->error("supervisor failed (exit {}), see {}", supervisor[0].exit_code,
                   (dir / "supervisor.log").string());
    }

    // A recorder that had to be stopped by SIGTERM still flushed everything (exit 130).
    if (!recorder.empty() &&
        !(recorder[0].exit_code == 0 || recorder[0].exit_code == kExitInterrupted)) {
        failed = true;
        log->error("recorder failed (exit {}), see {}", recorder[0].exit_code,
                   (dir / "recorder.log").string());
    }

    // Results from the record, through the same analysis as `swarm analyze OUT/record.swrec`:
    // summary.json, trajectory.csv, states.csv, link_stats.csv (recorder/analysis.hpp).
    sim::Scenario on_grid = scenario;  // the agents' step is the control period
    on_grid.time.dt = dt;
    sim::RunInfo info;
    info.engine = "dds-" + o.dds;
    info.command_line = o.command_line;
    info.interrupted = interrupted;
    info.wall_time_s = wall_time;
    info.extra["dds"] = {{"vendor", o.dds},
                         {"domain", o.domain},
                         {"control_dt", dt},
                         {"exit_codes", exits},
                         {"killed", killed},
                         {"faults", faults},
                         {"faults_seen", faults_seen},
                         {"states_logged", 0},
                         {"record", o.record ? record_file.string() : ""},
                         {"states_skipped", 0}};
    if (lockstep) {
        // The time master's result: steps, membership changes and the hash of every state.
        info.engine = "lockstep-" + o.dds;
        std::ifstream in(dir / "lockstep.json");
        nlohmann::json result = nlohmann::json::parse(in, nullptr, false);
        if (result.is_discarded() || !result.is_object()) {
            failed = true;
            log->error("{}: no lockstep result from the supervisor",
                       (dir / "lockstep.json").string());
        } else {
            info.extra["lockstep"] = result;
            info.extra["states"] = result["states"];
            if (!result.value("complete", false) && !interrupted) {
                failed = true;
                log->error("the lockstep run did not complete ({} of {} steps)",
                           result.value("steps", 0), result.value("total_steps", 0));
            }
        }
    }
    std::error_code exists_ec;
    if (o.record && std::filesystem::exists(record_file, exists_ec)) {
        recorder::AnalysisOptions ao;
        ao.scenario = on_grid;
        ao.frame_dt = std::max(dt, scenario.time.output_interval);
        ao.write_states_csv = true;
        ao.info = info;
        try {
            auto r = recorder::analyze_recording(record_file.string(), dir, ao);
            for (const auto& w : r.warnings) log->warn("record: {}", w);
            r.summary["dds"]["states_logged"] = r.states_used;
            r.summary["dds"]["states_skipped"] = r.states_skipped;
            sim::write_json(dir / "summary.json", r.summary);
            for (const auto& p : r.summary["phases"]) {
                std::string rings;
                for (const auto& x : p["rings"]) {
                    rings += fmt::format(" {}@{:.2f}m", x["count"].get<int>(),
                                         x["radius"].get<double>());
                }
                log->info("phase {} [{:g}, {:g}) s: rings{}; max|sigma| {:.3g} m; converged {}",
                          p["name"].get<std::string>(), p["t_start"].get<double>(),
                          p["t_end"].get<double>(), rings,
                          p["max_abs_sigma"].is_null() ? 0.0 : p["max_abs_sigma"].get<double>(),
                          p["converged"].get<bool>() ? "yes" : "no");
            }
            log->info("{} states recorded in {:.1f} s; wrote {}/summary.json{}", r.states_used,
                      wall_time, dir.string(), failed ? " (run FAILED)" : "");
        } catch (const std::exception& e) {
            failed = true;
            log->error("cannot analyse the record {}: {}", record_file.string(), e.what());
        }
    } else {
        // Without a record there are no states: summary.json holds the run's facts (exit codes,
        // killed agents) but no pattern metrics.
        if (o.record) {
            failed = true;
            log->error("the recorder left no {}", record_file.string());
        } else {
            log->warn("--no-record: summary.json has no pattern metrics (no states recorded)");
        }
        nlohmann::json summary = {{"scenario", scenario.name},  {"seed", scenario.seed},
                                  {"engine", info.engine},      {"command_line", info.command_line},
                                  {"interrupted", interrupted}, {"wall_time_s", wall_time},
                                  {"links", nullptr},           {"metrics", nullptr}};
        for (const auto& [key, value] : info.extra.items()) summary[key] = value;
        sim::write_json(dir / "summary.json", summary);
        log->info("wrote {}/summary.json without metrics{}", dir.string(),
                  failed ? " (run FAILED)" : "");
    }
    if (interrupted) return kExitInterrupted;
    return failed ? kExitFailure : kExitOk;
}

}  // namespace swarm::launch
