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

namespace {

/// What every process of the run agrees on: the scenario with every override, checked against
/// the launch options before anything starts.
struct Plan {
    std::vector<std::string> common;  ///< FIELD=VALUE overrides for every process
    sim::Scenario scenario;
    int n = 0;        ///< agents
    double dt = 0.0;  ///< control period 1 / network.state_rate_hz [s]
    bool lockstep = false;
};

Plan make_plan(const LaunchOptions& o) {
    if (o.out.empty()) throw ConfigError("--out DIR is required");
    if (o.dds != "fastdds" && o.dds != "cyclonedds" && o.dds != "mixed") {
        throw ConfigError("--dds " + o.dds + ": expected fastdds, cyclonedds or mixed");
    }
    // --network: a known name with a file for every vendor of the run (ConfigError otherwise).
    for (const char* v : {"fastdds", "cyclonedds"}) {
        if (o.dds == v || o.dds == "mixed")
            (void)mw::network_config_path(o.network, mw::parse_vendor(v));
    }
    Plan p;
    // One list of overrides for every process, so they all load the same scenario.
    p.common = o.overrides;
    if (o.agents) p.common.push_back("agents.count=" + std::to_string(*o.agents));
    if (o.duration) p.common.push_back("time.duration=" + std::to_string(*o.duration));
    if (o.seed) p.common.push_back("seed=" + std::to_string(*o.seed));
    p.scenario = sim::load_scenario(o.scenario, p.common);
    p.n = p.scenario.agents.count;
    for (const auto& e : o.start_late) {
        if (e.id >= static_cast<std::uint32_t>(p.n))
            throw ConfigError("--start-late: no agent " + std::to_string(e.id));
    }
    for (const auto& e : o.kill) {
        if (e.id >= static_cast<std::uint32_t>(p.n))
            throw ConfigError("--kill: no agent " + std::to_string(e.id));
    }
    p.dt = 1.0 / p.scenario.network.state_rate_hz;
    p.lockstep = o.time == "lockstep";
    if (o.time != "realtime" && !p.lockstep) {
        throw ConfigError("--time " + o.time + ": expected realtime or lockstep");
    }
    if (p.lockstep && !o.start_late.empty()) {
        throw ConfigError(
            "--start-late is not available with --time lockstep: the members of a "
            "lockstep run are fixed when it starts");
    }
    if (p.lockstep && std::abs(p.scenario.time.dt - p.dt) > 1e-12 * p.dt) {
        logger()->warn(
            "time.dt = {} s differs from the control period 1 / network.state_rate_hz = {} "
            "s: lockstep agents step at the control period, so `swarm sim` of this "
            "scenario differs unless it uses the network engine",
            p.scenario.time.dt, p.dt);
    }
    return p;
}

/// Logs one line per phase of a summary.json (rings, max |sigma|, converged).
void log_phases(const nlohmann::json& summary) {
    for (const auto& p : summary["phases"]) {
        std::string rings;
        for (const auto& x : p["rings"]) {
            rings += fmt::format(" {}@{:.2f}m", x["count"].get<int>(), x["radius"].get<double>());
        }
        logger()->info("phase {} [{:g}, {:g}) s: rings{}; max|sigma| {:.3g} m; converged {}",
                       p["name"].get<std::string>(), p["t_start"].get<double>(),
                       p["t_end"].get<double>(), rings,
                       p["max_abs_sigma"].is_null() ? 0.0 : p["max_abs_sigma"].get<double>(),
                       p["converged"].get<bool>() ? "yes" : "no");
    }
}

/// One `swarm launch` run: its child processes, the launcher's own participant, and what the
/// monitoring loop learns (epoch, simulation time, why it ended). run() is the order of phases.
class Launch {
  public:
    Launch(const LaunchOptions& o, Plan plan)
        : o_(o),
          plan_(std::move(plan)),
          dir_(o.out),
          record_file_(dir_ / "record.swrec"),
          logger_vendor_(o.dds == "mixed" ? "cyclonedds" : o.dds),
          supervisor_vendor_(o.dds == "mixed" ? "fastdds" : o.dds),
          // Discovery among N participants on unicast loopback grows with N (60 Cyclone agents
          // under load took over 30 s to see each other): the supervisor waits 1 s per agent,
          // at least 30 s.
          discovery_wait_s_(std::max(30, plan_.n)) {}

    int run() {
        make_output_dir();
        open_participant();
        exe_ = self_exe();
        start_recorder();
        start_agents();
        wait_for_recorder();
        start_supervisor();
        logger()->info("{}: {} agents over {} on domain {}, {} s -> {}", plan_.scenario.name,
                       plan_.n, o_.dds, o_.domain, plan_.scenario.time.duration, dir_.string());
        monitor();
        stop_children();
        const double wall_time = seconds_since(wall0_);
        bool failed = check_exit_codes();
        sim::RunInfo info = run_info(wall_time);
        if (plan_.lockstep) failed = !read_lockstep_result(info) || failed;
        write_summary(info, wall_time, failed);
        if (interrupted_) return kExitInterrupted;
        return failed ? kExitFailure : kExitOk;
    }

  private:
    using SteadyTime = std::chrono::steady_clock::time_point;

    static double seconds_since(SteadyTime t0) {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }

    [[nodiscard]] std::string vendor_of(std::uint32_t id) const {
        if (o_.dds != "mixed") return o_.dds;
        return id % 2 == 0 ? "cyclonedds" : "fastdds";
    }

    [[nodiscard]] std::filesystem::path agent_file(std::uint32_t id, const char* suffix) const {
        return dir_ / ("agent_" + std::to_string(id) + suffix);
    }

    void make_output_dir() {
        std::error_code ec;
        std::filesystem::create_directories(dir_, ec);
        if (ec) throw RuntimeError(dir_.string() + ": cannot create directory: " + ec.message());
        // A state file of an earlier run in this directory must not be resumed by this one.
        std::filesystem::remove(dir_ / "supervisor.state.json", ec);
    }

    /// The launcher's own participant: the epoch (for --start-late / --kill) and the progress
    /// line's state count. The run's data comes from the recorder.
    void open_participant() {
        mw::ParticipantConfig pc;
        pc.vendor = mw::parse_vendor(logger_vendor_);
        pc.domain = o_.domain;
        pc.name = "launch_logger";
        // DDS Security: every child gets the keystore; each uses its own identity
        // (docs/security.md).
        security_ =
            o_.security.empty() ? std::string() : std::filesystem::absolute(o_.security).string();
        pc.security = mw::maybe_security(security_, mw::kLauncherIdentity);
        pc.network_config = mw::network_config_path(o_.network, pc.vendor);
        participant_ = mw::make_participant(pc);
        // Realtime: states counted for the progress line. Lockstep: the grants say how far the
        // run is, and one reader fewer means 1 / (N + 2) fewer deliveries per step.
        states_in_ = plan_.lockstep
                         ? nullptr
                         : participant_->reader<msg::AgentState>(
                               std::string(mw::kStateTopic), "state_record", mw::kAllPartitions);
        run_in_ = participant_->reader<msg::RunControl>();
        // Lockstep: simulation time is the latest grant's (for --kill and the progress line).
        clock_in_ = plan_.lockstep ? participant_->reader<msg::ClockGrant>() : nullptr;
    }

    [[nodiscard]] std::vector<std::string> base_args(const std::string& cmd,
                                                     const std::string& vendor) const {
        std::vector<std::string> a{
            exe_,          cmd,         "--scenario", o_.scenario,
            "--dds",       vendor,      "--domain",   std::to_string(o_.domain),
            "--log-level", o_.log_level};
        for (const auto& s : plan_.common) {
            a.push_back("--set");
            a.push_back(s);
        }
        if (cmd != "record") a.insert(a.end(), {"--time", o_.time});
        if (!security_.empty()) a.insert(a.end(), {"--security", security_});
        add_network_config(a, vendor);
        return a;
    }

    /// --network-config of a child of `vendor` (nothing for the default loopback files).
    void add_network_config(std::vector<std::string>& a, const std::string& vendor) const {
        const std::string path = mw::network_config_path(o_.network, mw::parse_vendor(vendor));
        if (!path.empty()) a.insert(a.end(), {"--network-config", path});
    }

    static void start(Child& c, std::string name, const std::vector<std::string>& argv,
                      const std::filesystem::path& log_file) {
        c.name = std::move(name);
        c.pid = spawn(argv, log_file);
        c.running = true;
    }

    /// The recorder (a separate `swarm record` process, the same one a user would run) joins
    /// before the agents so the record holds the whole run; it is stopped after the agents (see
    /// stop_children), not by the run's stop command. It stores the scenario with every
    /// override, and the agents' step (the control period) as time.dt, so `swarm analyze` of
    /// the record reproduces this summary.
    void start_recorder(bool append = false) {
        if (!o_.record) return;
        std::vector<std::string> a{exe_,
                                   "record",
                                   "--out",
                                   record_file_.string(),
                                   append ? "--append" : "--overwrite",
                                   "--dds",
                                   logger_vendor_,
                                   "--domain",
                                   std::to_string(o_.domain),
                                   "--scenario",
                                   o_.scenario,
                                   "--ignore-run-stop"};
        if (o_.seed) a.insert(a.end(), {"--seed", std::to_string(*o_.seed)});
        for (const auto& s : plan_.common) a.insert(a.end(), {"--set", s});
        a.insert(a.end(), {"--set", fmt::format("time.dt={}", plan_.dt)});
        if (!security_.empty()) a.insert(a.end(), {"--security", security_});
        add_network_config(a, logger_vendor_);
        if (plan_.lockstep) {
            // Lockstep states are VOLATILE: the time master starts only once the recorder has
            // matched every agent's writer, or the record would miss the first steps.
            a.insert(a.end(), {"--state-qos", "state_lockstep", "--ready-file",
                               (dir_ / "recorder.ready").string(), "--ready-writers",
                               std::to_string(plan_.n)});
        }
        recorder_.resize(1);
        recorder_[0] = Child{};
        start(recorder_[0],
              append ? fmt::format("recorder (restart {})", restarts_["recorder"])
                     : std::string("recorder"),
              a, dir_ / "recorder.log");
    }

    void start_agent(std::uint32_t id, bool join) {
        auto a = base_args("agent", vendor_of(id));
        if (join) a.push_back("--join");
        a.insert(a.end(), {"--id", std::to_string(id), "--counters",
                           agent_file(id, ".counters.json").string()});
        // Until the RunControl an agent waits for the recorder's readiness (lockstep, up to
        // 60 s) and the discovery wait; unless the user gave an agent --start-timeout.
        const bool own_start_timeout =
            std::any_of(o_.agent_args.begin(), o_.agent_args.end(),
                        [](const std::string& x) { return x.rfind("--start-timeout", 0) == 0; });
        if (!own_start_timeout) {
            a.insert(a.end(), {"--start-timeout", std::to_string(90 + discovery_wait_s_)});
        }
        a.insert(a.end(), o_.agent_args.begin(), o_.agent_args.end());
        start(agents_[id], "agent " + std::to_string(id), a, agent_file(id, ".log"));
    }

    /// Every agent but the --start-late ones, which monitor() starts at their time; one every
    /// --start-spacing seconds (0: all at once).
    void start_agents() {
        agents_.resize(static_cast<std::size_t>(plan_.n));
        for (const auto& e : o_.start_late) late_[e.id] = e.t;
        for (const auto& e : o_.kill) kills_[e.id] = e.t;
        const double spacing = o_.start_spacing;
        const auto t0 = std::chrono::steady_clock::now();
        int started = 0;
        for (std::uint32_t id = 0; id < static_cast<std::uint32_t>(plan_.n); ++id) {
            if (late_.count(id)) continue;
            if (spacing > 0.0 && started > 0) {
                std::this_thread::sleep_until(
                    t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double>(spacing * started)));
            }
            if (o_.stop()) return;
            start_agent(id, false);
            ++started;
        }
        if (spacing > 0.0) {
            logger()->info("{} agents started {:.2f} s apart in {:.1f} s", started, spacing,
                           seconds_since(t0));
        }
    }

    /// Lockstep: the time master must not start before the recorder matched every agent's
    /// state writer (its ready file); up to 60 s, then the record may miss the first steps.
    void wait_for_recorder() {
        using namespace std::chrono_literals;
        if (!plan_.lockstep || recorder_.empty()) return;
        const auto ready = dir_ / "recorder.ready";
        const auto t0 = std::chrono::steady_clock::now();
        std::error_code rec_ec;
        while (!std::filesystem::exists(ready, rec_ec) && !o_.stop()) {
            reap(recorder_);
            if (!recorder_[0].running || std::chrono::steady_clock::now() - t0 > 60s) {
                logger()->warn(
                    "the recorder did not match the {} agents' state writers; the record "
                    "may miss the first steps",
                    plan_.n);
                break;
            }
            std::this_thread::sleep_for(20ms);
        }
    }

    void start_supervisor(bool resume = false) {
        auto a = base_args("supervisor", supervisor_vendor_);
        if (!plan_.lockstep) {
            // Realtime: the epoch, run id and published commands, for a restart (--restart).
            const auto state = (dir_ / "supervisor.state.json").string();
            a.insert(a.end(), {resume ? "--resume" : "--state", state});
        }
        a.insert(a.end(),
                 {"--wait-agents", std::to_string(plan_.n - static_cast<int>(late_.size())),
                  "--wait-timeout", std::to_string(discovery_wait_s_), "--start-delay",
                  std::to_string(o_.start_delay)});
        if (plan_.lockstep) {
            a.insert(a.end(),
                     {"--rtf", std::to_string(o_.rtf), "--member-timeout",
                      std::to_string(o_.member_timeout), "--window", std::to_string(o_.window),
                      "--result", (dir_ / "lockstep.json").string()});
        }
        supervisor_.resize(1);
        supervisor_[0] = Child{};
        const int restart = restarts_["supervisor"];
        start(supervisor_[0],
              restart > 0 ? fmt::format("supervisor (restart {})", restart)
                          : std::string("supervisor"),
              a, dir_ / "supervisor.log");
    }

    /// --restart: a supervisor or recorder that a signal (not ours) ended during the run is
    /// started again; the dead one is kept for the fault count. Only before the run's end.
    void restart_killed() {
        const auto killed = [](const Child& c) { return !c.running && c.signal != 0 && !c.forced; };
        const bool before_end = sim_time() < plan_.scenario.time.duration;
        if (!recorder_.empty() && killed(recorder_[0]) && restarts_["recorder"] < kMaxRestarts) {
            retired_.push_back(recorder_[0]);
            ++restarts_["recorder"];
            logger()->warn("the recorder was killed (signal {}): restarting it, appending to {}",
                           recorder_[0].signal, record_file_.string());
            start_recorder(true);
        }
        if (!plan_.lockstep && before_end && killed(supervisor_[0]) &&
            restarts_["supervisor"] < kMaxRestarts) {
            // No state file: it died before it chose the epoch, so nobody has one; a fresh
            // start (waiting for the agents again) is the same run.
            std::error_code ec;
            const bool resume = std::filesystem::exists(dir_ / "supervisor.state.json", ec);
            retired_.push_back(supervisor_[0]);
            ++restarts_["supervisor"];
            logger()->warn("the supervisor was killed (signal {}) at t = {:.2f} s: restarting it{}",
                           supervisor_[0].signal, sim_time(),
                           resume ? ", resuming the run from supervisor.state.json"
                                  : " (it had not started the run)");
            start_supervisor(resume);
        }
    }

    /// Takes what arrived on the launcher's readers: state count, epoch, latest grant.
    void drain() {
        if (states_in_) {
            sbuf_.clear();
            states_in_->take(sbuf_);
            state_samples_ += sbuf_.size();
        }
        rbuf_.clear();
        run_in_->take(rbuf_);
        for (const auto& r : rbuf_) {
            if (r.data.state == 0 && !epoch_) epoch_ = r.data.epoch_ns;
        }
        if (clock_in_) {
            gbuf_.clear();
            clock_in_->take(gbuf_);
            for (const auto& g : gbuf_) granted_t_ = std::max(granted_t_, g.data.t);
            if (!gbuf_.empty() && !first_grant_) first_grant_ = std::chrono::steady_clock::now();
        }
    }

    [[nodiscard]] double wall_limit() const {
        const double duration = plan_.scenario.time.duration;
        return o_.wall_limit     ? *o_.wall_limit
               : !plan_.lockstep ? duration + 120.0
               : o_.rtf > 0      ? duration / o_.rtf + 120.0
                                 : 4.0 * duration + 300.0;
    }

    /// Simulation time as the launcher knows it; -1 before the epoch.
    [[nodiscard]] double sim_time() const {
        if (!epoch_) return -1.0;
        return plan_.lockstep ? granted_t_ : static_cast<double>(realtime_ns() - *epoch_) * 1e-9;
    }

    /// --start-late and --kill events that are due at simulation time t.
    void apply_schedule(double t) {
        for (auto it = late_.begin(); it != late_.end();) {
            if (t >= it->second) {
                logger()->info("starting agent {} late at t = {:.2f} s", it->first, t);
                start_agent(it->first, true);
                it = late_.erase(it);
            } else {
                ++it;
            }
        }
        for (auto it = kills_.begin(); it != kills_.end();) {
            Child& c = agents_[it->first];
            if (t >= it->second && c.running) {
                logger()->info("SIGKILL agent {} at t = {:.2f} s", it->first, t);
                kill(c.pid, SIGKILL);
                c.expected_kill = true;
                killed_at_[it->first] = t;
                it = kills_.erase(it);
            } else {
                ++it;
            }
        }
    }

    void log_progress(std::chrono::steady_clock::time_point now, double t) {
        int alive = 0;
        for (const auto& c : agents_) alive += c.running;
        const double span = std::chrono::duration<double>(now - last_progress_).count();
        const double duration = plan_.scenario.time.duration;
        if (plan_.lockstep) {
            const double stepping =
                first_grant_ ? std::chrono::duration<double>(now - *first_grant_).count() : 0.0;
            logger()->info("t = {:7.2f} / {:.1f} s | agents running {}/{} | {:.1f}x real time",
                           std::max(t, 0.0), duration, alive, plan_.n,
                           stepping > 0.0 ? std::max(t, 0.0) / stepping : 0.0);
        } else {
            logger()->info(
                "t = {:7.2f} / {:.1f} s | agents running {}/{} | states {:.0f}/s ({:.0f}/s "
                "expected)",
                std::max(t, 0.0), duration, alive, plan_.n,
                static_cast<double>(state_samples_ - last_samples_) / span, alive / plan_.dt);
        }
        last_samples_ = state_samples_;
        last_progress_ = now;
    }

    /// One pass of the monitoring loop; false when the run has ended (the reason is in
    /// recorder_died_, interrupted_, timed_out_, or the children's exit codes).
    bool poll() {
        using namespace std::chrono_literals;
        drain();
        reap(agents_);
        reap(supervisor_);
        reap(recorder_);
        if (o_.restart) restart_killed();
        // The run is recorded or it is nothing: summary.json comes from the record. A recorder
        // that exits during the run (disk full, killed) ends it now, with its name, instead of
        // a run that goes on unrecorded to the end.
        if (!recorder_.empty() && !recorder_[0].running) {
            logger()->error(
                "the recorder exited during the run (exit {}): stopping every process, see {}",
                recorder_[0].exit_code, (dir_ / "recorder.log").string());
            recorder_died_ = true;
            return false;
        }
        if (o_.stop()) {
            logger()->warn("interrupted: stopping every process");
            interrupted_ = true;
            return false;
        }
        if (seconds_since(wall0_) > wall_limit_) {
            logger()->error("run did not end within {} s: stopping every process", wall_limit_);
            timed_out_ = true;
            return false;
        }
        const double t = sim_time();
        if (epoch_) apply_schedule(t);
        if (!any_running(agents_) && !any_running(supervisor_) && late_.empty()) return false;
        if (!supervisor_[0].running && supervisor_[0].exit_code != 0) {
            logger()->error("the supervisor failed (exit {}): stopping the agents",
                            supervisor_[0].exit_code);
            return false;
        }
        const auto now = std::chrono::steady_clock::now();
        if (o_.progress && now - last_progress_ >= 2s) log_progress(now, t);
        return true;
    }

    void monitor() {
        using namespace std::chrono_literals;
        wall0_ = std::chrono::steady_clock::now();
        last_progress_ = wall0_;
        wall_limit_ = wall_limit();
        while (poll()) std::this_thread::sleep_for(20ms);
    }

    void stop_children() {
        using namespace std::chrono_literals;
        if (interrupted_ || timed_out_ || recorder_died_ || any_running(agents_) ||
            any_running(supervisor_)) {
            stop_all(supervisor_, o_.grace);
            stop_all(agents_, o_.grace);
        }
        // The recorder keeps going past the run's stop command until every agent has exited
        // (each publishes its final LinkStats and waits for delivery before it exits), so the
        // record holds them all; then SIGTERM (it flushes and exits 130).
        std::this_thread::sleep_for(200ms);
        stop_all(recorder_, o_.grace);
        drain();
    }

    /// Exit 0, or 130 after an interrupt (or the recorder's death) stopped it.
    [[nodiscard]] bool exited_ok(const Child& c) const {
        return c.exit_code == 0 ||
               ((interrupted_ || recorder_died_) && c.exit_code == kExitInterrupted);
    }

    /// What happened to the processes from outside (a fault campaign, an operator): every
    /// child that was stopped, continued or ended by a signal, by name; fills faults_.
    void count_faults() {
        faults_ = nlohmann::json::object();
        faults_seen_ = 0;
        for (const auto* children : {&agents_, &supervisor_, &recorder_, &retired_}) {
            for (const auto& c : *children) {
                // Not exit 130 (the children's own "interrupted"), not our own SIGKILL.
                const int sig = c.forced ? 0 : c.signal;
                if (c.stops == 0 && c.continues == 0 && sig == 0) continue;
                faults_[c.name] = {
                    {"stopped", c.stops},
                    {"continued", c.continues},
                    {"signal", sig == 0 ? nlohmann::json(nullptr) : nlohmann::json(sig)},
                    {"expected", c.expected_kill}};
                faults_seen_ += c.stops + static_cast<int>(sig != 0 && !c.expected_kill);
            }
        }
        if (faults_seen_ > 0) {
            logger()->warn("{} fault(s) seen on the processes: {}", faults_seen_, faults_.dump());
        }
    }

    /// True if any child failed (each failure logged with its log file); fills exits_/killed_.
    bool check_exit_codes() {
        count_faults();
        bool failed = timed_out_ || recorder_died_;
        exits_ = nlohmann::json::object();
        killed_ = nlohmann::json::array();
        for (std::size_t i = 0; i < agents_.size(); ++i) {
            const Child& c = agents_[i];
            exits_[std::to_string(i)] = c.exit_code;
            if (c.expected_kill) {
                killed_.push_back(i);
                continue;
            }
            if (!exited_ok(c)) {
                failed = true;
                logger()->error("{} failed (exit {}), see {}", c.name, c.exit_code,
                                agent_file(static_cast<std::uint32_t>(i), ".log").string());
            }
        }
        if (!exited_ok(supervisor_[0])) {
            failed = true;
            logger()->error("supervisor failed (exit {}), see {}", supervisor_[0].exit_code,
                            (dir_ / "supervisor.log").string());
        }
        // A recorder that had to be stopped by SIGTERM still flushed everything (exit 130).
        if (!recorder_.empty() &&
            !(recorder_[0].exit_code == 0 || recorder_[0].exit_code == kExitInterrupted)) {
            failed = true;
            logger()->error("recorder failed (exit {}), see {}", recorder_[0].exit_code,
                            (dir_ / "recorder.log").string());
        }
        return failed;
    }

    [[nodiscard]] sim::RunInfo run_info(double wall_time) const {
        sim::RunInfo info;
        info.engine = (plan_.lockstep ? "lockstep-" : "dds-") + o_.dds;
        info.command_line = o_.command_line;
        info.interrupted = interrupted_;
        info.wall_time_s = wall_time;
        info.extra["dds"] = {{"vendor", o_.dds},
                             {"domain", o_.domain},
                             {"control_dt", plan_.dt},
                             {"exit_codes", exits_},
                             {"killed", killed_},
                             {"faults", faults_},
                             {"faults_seen", faults_seen_},
                             {"restarts", restarts_},
                             {"states_logged", 0},
                             {"record", o_.record ? record_file_.string() : ""},
                             {"states_skipped", 0}};
        return info;
    }

    /// The time master's result (steps, membership changes, the hash of every state) into
    /// info; false if it is missing or the run did not complete without an interrupt.
    bool read_lockstep_result(sim::RunInfo& info) const {
        std::ifstream in(dir_ / "lockstep.json");
        nlohmann::json result = nlohmann::json::parse(in, nullptr, false);
        if (result.is_discarded() || !result.is_object()) {
            logger()->error("{}: no lockstep result from the supervisor",
                            (dir_ / "lockstep.json").string());
            return false;
        }
        info.extra["lockstep"] = result;
        info.extra["states"] = result["states"];
        if (!result.value("complete", false) && !interrupted_) {
            logger()->error("the lockstep run did not complete ({} of {} steps)",
                            result.value("steps", 0), result.value("total_steps", 0));
            return false;
        }
        return true;
    }

    void write_summary(const sim::RunInfo& info, double wall_time, bool& failed) const {
        std::error_code exists_ec;
        if (o_.record && std::filesystem::exists(record_file_, exists_ec)) {
            write_summary_from_record(info, wall_time, failed);
        } else {
            write_summary_without_record(info, wall_time, failed);
        }
    }

    /// Who flew the whole run, for the frames of the summary (recorder::apply_flights).
    [[nodiscard]] recorder::Flights flights() const {
        recorder::Flights f;
        f.killed_at = killed_at_;
        for (const auto& e : o_.start_late) f.started_late.insert(e.id);
        for (std::size_t i = 0; i < agents_.size(); ++i) {
            const Child& c = agents_[i];
            if (c.expected_kill) continue;
            if (!exited_ok(c) || (c.signal != 0 && !c.forced) || c.stops > 0) {
                f.irregular.insert(static_cast<std::uint32_t>(i));
            }
        }
        return f;
    }

    /// Results from the record, through the same analysis as `swarm analyze OUT/record.swrec`:
    /// summary.json, trajectory.csv, states.csv, link_stats.csv (recorder/analysis.hpp).
    void write_summary_from_record(const sim::RunInfo& info, double wall_time, bool& failed) const {
        sim::Scenario on_grid = plan_.scenario;  // the agents' step is the control period
        on_grid.time.dt = plan_.dt;
        recorder::AnalysisOptions ao;
        ao.scenario = on_grid;
        ao.frame_dt = std::max(plan_.dt, plan_.scenario.time.output_interval);
        ao.write_states_csv = true;
        ao.info = info;
        recorder::apply_flights(ao, flights());
        try {
            auto r = recorder::analyze_recording(record_file_.string(), dir_, ao);
            for (const auto& w : r.warnings) logger()->warn("record: {}", w);
            r.summary["dds"]["states_logged"] = r.states_used;
            r.summary["dds"]["states_skipped"] = r.states_skipped;
            sim::write_json(dir_ / "summary.json", r.summary);
            log_phases(r.summary);
            logger()->info("{} states recorded in {:.1f} s; wrote {}/summary.json{}", r.states_used,
                           wall_time, dir_.string(), failed ? " (run FAILED)" : "");
        } catch (const std::exception& e) {
            failed = true;
            logger()->error("cannot analyse the record {}: {}", record_file_.string(), e.what());
        }
    }

    /// Without a record there are no states: summary.json holds the run's facts (exit codes,
    /// killed agents) but no pattern metrics.
    void write_summary_without_record(const sim::RunInfo& info, double wall_time,
                                      bool& failed) const {
        if (o_.record) {
            failed = true;
            logger()->error("the recorder left no {}", record_file_.string());
        } else {
            logger()->warn("--no-record: summary.json has no pattern metrics (no states recorded)");
        }
        nlohmann::json summary = {{"scenario", plan_.scenario.name},
                                  {"seed", plan_.scenario.seed},
                                  {"engine", info.engine},
                                  {"command_line", info.command_line},
                                  {"interrupted", interrupted_},
                                  {"wall_time_s", wall_time},
                                  {"links", nullptr},
                                  {"metrics", nullptr}};
        for (const auto& [key, value] : info.extra.items()) summary[key] = value;
        sim::write_json(dir_ / "summary.json", summary);
        logger()->info("wrote {}/summary.json without metrics{}", dir_.string(),
                       failed ? " (run FAILED)" : "");
    }

    const LaunchOptions& o_;
    const Plan plan_;
    const std::filesystem::path dir_;
    const std::filesystem::path record_file_;
    const std::string logger_vendor_;
    const std::string supervisor_vendor_;
    const int discovery_wait_s_;
    std::string security_;  ///< absolute keystore path, empty = off
    std::string exe_;

    std::unique_ptr<mw::Participant> participant_;
    std::unique_ptr<mw::Reader<msg::AgentState>> states_in_;
    std::unique_ptr<mw::Reader<msg::RunControl>> run_in_;
    std::unique_ptr<mw::Reader<msg::ClockGrant>> clock_in_;
    std::vector<mw::Received<msg::AgentState>> sbuf_;
    std::vector<mw::Received<msg::RunControl>> rbuf_;
    std::vector<mw::Received<msg::ClockGrant>> gbuf_;

    std::vector<Child> recorder_;  ///< empty with --no-record
    std::vector<Child> retired_;   ///< children that --restart replaced (for the fault count)
    std::map<std::string, int> restarts_{{"supervisor", 0}, {"recorder", 0}};
    std::vector<Child> agents_;
    std::vector<Child> supervisor_;
    std::map<std::uint32_t, double> late_;       ///< agents still to start late, at t [s]
    std::map<std::uint32_t, double> kills_;      ///< agents still to SIGKILL, at t [s]
    std::map<std::uint32_t, double> killed_at_;  ///< agents SIGKILLed by --kill, at t [s]

    std::size_t state_samples_ = 0;  ///< received by the launcher (progress line only)
    std::size_t last_samples_ = 0;
    std::optional<std::int64_t> epoch_;
    double granted_t_ = -1.0;  ///< lockstep: t every member has reached (the latest grant's t)
    std::optional<SteadyTime> first_grant_;  ///< lockstep: stepping began
    SteadyTime wall0_{};
    SteadyTime last_progress_{};
    double wall_limit_ = 0.0;
    bool interrupted_ = false;
    bool timed_out_ = false;
    bool recorder_died_ = false;
    nlohmann::json exits_;
    nlohmann::json killed_;
    nlohmann::json faults_;
    int faults_seen_ = 0;
};

}  // namespace

int run_launch(const LaunchOptions& o) {
    Launch launch(o, make_plan(o));
    return launch.run();
}

}  // namespace swarm::launch
