// `swarm sweep`: expand a sweep file into runs, execute them as child processes of this very
// executable (`swarm sim` or `swarm launch --time lockstep`), a few at a time, and aggregate
// their summary.json files into DIR/results.csv.
//
// Layout of DIR: sweep.yaml (copy), scenario.yaml (copy of the base scenario), command.txt (every
// invocation, appended), runs/<id>/ (one per run: the child's outputs, run.log, and `done`,
// written last), results.csv, timing.csv.
//
// Resume: a run whose directory holds `done` with the same run key (the child's arguments
// without executable and DDS domain) is not redone; any other existing directory is removed and
// the run is redone.
//
// Real transport loss (issue 19): when any run has network.transport_loss > 0, every DDS run of
// the sweep (engines realtime and lockstep) runs under scripts/lossy-netns.sh in a network
// namespace of its own whose loopback drops that fraction of UDP datagrams (0 for the others:
// same setting, counted); the namespace counters go to runs/<id>/transport.json.
#include <fcntl.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "swarm/app/command.hpp"
#include "swarm/common/child.hpp"
#include "swarm/common/error.hpp"
#include "swarm/common/file.hpp"
#include "swarm/common/log.hpp"
#include "swarm/sim/scenario.hpp"
#include "swarm/sweep/results.hpp"
#include "swarm/sweep/sweep.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Options {
    std::string sweep_file;
    std::string out;
    std::string engine = "lockstep";
    int jobs = 0;
    int threads = 0;
    int domain_base = 120;
    std::string vendor;
    double timeout = 0;
    double grace = 10;
    bool progress = true;
    bool dry_run = false;
    std::string netns_wrapper;  ///< scripts/lossy-netns.sh (transport loss)
};

#ifndef SWARM_SOURCE_DIR
#error "SWARM_SOURCE_DIR must be defined by sweep/CMakeLists.txt"
#endif

// The wrapper of runs with transport loss: --netns-wrapper, else $SWARM_LOSSY_NETNS, else the
// source tree's script.
std::string netns_wrapper(const Options& o) {
    if (!o.netns_wrapper.empty()) return o.netns_wrapper;
    if (const char* e = std::getenv("SWARM_LOSSY_NETNS"); e && *e) return e;
    return std::string(SWARM_SOURCE_DIR) + "/scripts/lossy-netns.sh";
}

std::shared_ptr<spdlog::logger> logger() {
    static const auto log = swarm::named_logger("sweep", "%n: %v");
    return log;
}

void write_text(const fs::path& file, const std::string& text) {
    if (!swarm::write_file_atomic(file.string(), text)) {
        throw swarm::RuntimeError(file.string() + ": write failed");
    }
}

std::string format_duration(double s) {
    if (!(s >= 0) || s > 1e7) return "--:--";
    const long t = std::lround(s);
    char buf[32];
    if (t >= 3600) {
        std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
    } else {
        std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
    }
    return buf;
}

struct Job {
    std::size_t run = 0;  ///< index into runs
    pid_t pid = -1;
    int slot = 0;
    Clock::time_point start;
    bool signalled = false;
    Clock::time_point signal_time;
};

// Spawns argv with stdout+stderr to log (truncated), in its own process group, killed if we die
// (so a SIGKILLed sweep leaves no orphan runs writing into run directories; common/child.hpp).
pid_t spawn(const std::vector<std::string>& argv, const fs::path& log) {
    return swarm::spawn_child(argv, log, /*append=*/false);
}

class Progress {
  public:
    Progress(bool enabled, std::size_t total, std::size_t skipped)
        : enabled_(enabled),
          tty_(isatty(STDERR_FILENO) != 0),
          total_(total),
          skipped_(skipped),
          start_(Clock::now()) {}

    void update(std::size_t done, std::size_t failed, std::size_t running, bool force = false) {
        if (!enabled_) return;
        const auto now = Clock::now();
        const double since = std::chrono::duration<double>(now - last_).count();
        const bool changed = done != last_done_;
        const bool due = tty_ ? since >= 0.25 : (changed && since >= 1.0) || since >= 10.0;
        if (!force && !due) return;
        last_ = now;
        last_done_ = done;
        const double elapsed = std::chrono::duration<double>(now - start_).count();
        const std::size_t fresh = done - skipped_;  // finished by this invocation
        const double eta =
            fresh > 0 ? elapsed / static_cast<double>(fresh) * static_cast<double>(total_ - done)
                      : -1.0;
        constexpr int kWidth = 30;
        const int filled =
            total_ ? static_cast<int>(kWidth * static_cast<double>(done) / total_) : kWidth;
        std::string bar(static_cast<std::size_t>(filled), '#');
        bar.resize(kWidth, '.');
        std::fprintf(stderr,
                     "%ssweep: [%s] %zu/%zu runs (%zu resumed), %zu failed, %zu running, "
                     "elapsed %s, ETA %s%s",
                     tty_ ? "\r" : "", bar.c_str(), done, total_, skipped_, failed, running,
                     format_duration(elapsed).c_str(),
                     done == total_ ? "0:00" : format_duration(eta).c_str(),
                     tty_ ? "\x1b[K" : "\n");
        std::fflush(stderr);
    }
    void finish() {
        if (enabled_ && tty_) std::fputc('\n', stderr);
    }

  private:
    bool enabled_, tty_;
    std::size_t total_, skipped_;
    Clock::time_point start_, last_{};
    std::size_t last_done_ = static_cast<std::size_t>(-1);
};

/// The sweep's runs, validated: every run's scenario loads before anything starts (bad values
/// exit 2 up front).
struct Plan {
    fs::path sweep_file;
    swarm::sweep::SweepSpec spec;
    std::vector<swarm::sweep::RunSpec> runs;
    std::vector<double> transport_loss;  ///< per run: network.transport_loss
    /// Some run has transport loss > 0: every DDS run goes through `wrapper`, so that its
    /// loss-0 runs are measured the same way (namespace, counters) as the lossy ones.
    bool wrap = false;
    std::string wrapper;
};

Plan make_plan(const Options& o) {
    using namespace swarm;
    Plan p;
    p.sweep_file = fs::absolute(o.sweep_file);
    p.spec = sweep::load_sweep(p.sweep_file);
    if (!o.vendor.empty()) p.spec.vendor = o.vendor;
    p.spec.scenario = fs::absolute(p.spec.scenario);
    p.runs = sweep::expand(p.spec);
    p.transport_loss.assign(p.runs.size(), 0.0);
    for (std::size_t i = 0; i < p.runs.size(); ++i) {
        const auto& r = p.runs[i];
        try {
            p.transport_loss[i] =
                sim::load_scenario(p.spec.scenario, sweep::run_overrides(p.spec, r))
                    .network.transport_loss;
        } catch (const ConfigError& e) {
            throw ConfigError(p.sweep_file.string() + ": run " + r.id + ": " + e.what());
        }
        if (p.transport_loss[i] > 0 && o.engine == "sim") {
            throw ConfigError(
                p.sweep_file.string() + ": run " + r.id +
                ": network.transport_loss = " + sweep::format_number(p.transport_loss[i]) +
                " is real UDP loss under DDS: it needs --engine realtime or "
                "lockstep (swarm sim has no transport)");
        }
    }
    p.wrap = std::any_of(p.transport_loss.begin(), p.transport_loss.end(),
                         [](double x) { return x > 0; });
    if (p.wrap) {
        p.wrapper = netns_wrapper(o);
        if (access(p.wrapper.c_str(), X_OK) != 0) {
            throw ConfigError("network.transport_loss > 0: the namespace wrapper '" + p.wrapper +
                              "' is not an executable file (--netns-wrapper)");
        }
    }
    return p;
}

/// One `swarm sweep` invocation over DIR: resume what is done, run the rest `jobs` at a time,
/// write results.csv and timing.csv. run() is the order of phases.
class Sweep {
  public:
    Sweep(const Options& o, Plan plan)
        : o_(o),
          plan_(std::move(plan)),
          spec_(plan_.spec),
          runs_(plan_.runs),
          dir_(fs::absolute(o.out)),
          jobs_(o.jobs > 0 ? o.jobs
                           : std::max(1, static_cast<int>(std::thread::hardware_concurrency()))),
          results_(runs_.size(), swarm::sweep::RunResult{"pending", std::nullopt, std::nullopt}),
          wall_(runs_.size(), -1.0),
          slot_busy_(static_cast<std::size_t>(jobs_), false) {
        // Threads per `swarm sim` child: the cores shared out among the runs at a time (so 1 per
        // child whenever jobs >= cores, the default); lockstep children are DDS processes, no
        // option.
        const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
        threads_ = o.threads > 0 ? o.threads : std::max(1, cores / jobs_);
    }

    int run() {
        using namespace swarm;
        prepare_dir();
        resume();
        logger()->info("{}: {} runs ({} resumed, {} to do), engine {}, {} at a time -> {}",
                       spec_.name, runs_.size(), skipped_, pending_.size(), o_.engine, jobs_,
                       dir_.string());
        Progress progress(o_.progress, runs_.size(), skipped_);
        done_ = skipped_;
        while (!pending_.empty() || !running_.empty()) {
            if (app::stop_requested() && !stopping_) stop_all();
            start_jobs();
            const bool reaped = reap_jobs();
            progress.update(done_, failed_, running_.size());
            if (!reaped) std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        progress.update(done_, failed_, 0, true);
        progress.finish();
        write_results();
        if (stopping_) {
            logger()->warn("interrupted: {} of {} runs done; rerun the same command to resume",
                           done_, runs_.size());
            return kExitInterrupted;
        }
        logger()->info("wrote {}/results.csv ({} runs, {} failed)", dir_.string(), runs_.size(),
                       failed_);
        return failed_ > 0 ? kExitFailure : kExitOk;
    }

  private:
    [[nodiscard]] fs::path run_dir(std::size_t i) const { return dir_ / "runs" / runs_[i].id; }

    void prepare_dir() {
        fs::create_directories(dir_ / "runs");
        fs::copy_file(plan_.sweep_file, dir_ / "sweep.yaml", fs::copy_options::overwrite_existing);
        fs::copy_file(spec_.scenario, dir_ / "scenario.yaml", fs::copy_options::overwrite_existing);
        {
            std::ofstream cmd(dir_ / "command.txt", std::ios::app);
            cmd << swarm::app::command_line() << '\n';
        }
        exe_ = fs::read_symlink("/proc/self/exe").string();
    }

    /// The child's arguments; `key` leaves out what may differ between resumes (exe, domain).
    std::vector<std::string> child_args(const swarm::sweep::RunSpec& r, int slot,
                                        std::string* key) const {
        const fs::path rundir = dir_ / "runs" / r.id;
        std::vector<std::string> a;
        std::vector<std::string> k;
        auto both = [&](const std::string& s) {
            a.push_back(s);
            k.push_back(s);
        };
        if (plan_.wrap) {
            const auto i = static_cast<std::size_t>(&r - runs_.data());
            a.insert(a.end(),
                     {plan_.wrapper, "--loss", swarm::sweep::format_number(plan_.transport_loss[i]),
                      "--stats", (rundir / "transport.json").string(), "--"});
            k.push_back("lossy-netns");
        }
        a.push_back(exe_);
        if (o_.engine == "sim") {
            both("sim");
            both(spec_.scenario.string());
            // Not in the key: the result does not depend on the thread count.
            a.push_back("--threads");
            a.push_back(std::to_string(threads_));
        } else {
            both("launch");
            both(spec_.scenario.string());
            both("--time");
            both(o_.engine);
            both("--dds");
            both(r.vendor);
            a.push_back("--domain");
            a.push_back(std::to_string(o_.domain_base + slot));
        }
        both("--out");
        both(rundir.string());
        both("--seed");
        both(std::to_string(r.seed));
        for (const auto& s : swarm::sweep::run_overrides(spec_, r)) {
            both("--set");
            both(s);
        }
        if (o_.engine != "sim") both("--no-progress");
        if (key) {
            key->clear();
            for (const auto& s : k) *key += s + '\n';
        }
        return a;
    }

    [[nodiscard]] std::string run_key(std::size_t i) const {
        std::string key;
        child_args(runs_[i], 0, &key);
        return key;
    }

    void load_result(std::size_t i) {
        try {
            std::ifstream in(run_dir(i) / "summary.json");
            results_[i] = {"ok", nlohmann::json::parse(in), std::nullopt};
        } catch (const std::exception&) {
            results_[i] = {"failed", std::nullopt, std::nullopt};
            return;
        }
        load_transport(i);
    }

    /// Measured transport facts: namespace counters and the agents' received states.
    void load_transport(std::size_t i) {
        const fs::path rundir = run_dir(i);
        nlohmann::json t = nlohmann::json::object();
        try {
            if (fs::exists(rundir / "transport.json")) {
                std::ifstream in(rundir / "transport.json");
                const auto j = nlohmann::json::parse(in);
                t["udp_received"] = j.at("udp_received");
                t["udp_dropped"] = j.at("udp_dropped");
            }
            std::vector<nlohmann::json> counters;
            for (const auto& e : fs::directory_iterator(rundir)) {
                const auto name = e.path().filename().string();
                if (name.starts_with("agent_") && name.ends_with(".counters.json")) {
                    std::ifstream in(e.path());
                    counters.push_back(nlohmann::json::parse(in));
                }
            }
            if (const auto f = swarm::sweep::delivered_fraction(counters)) {
                t["delivered_fraction"] = *f;
            }
            for (const char* k : {"p50", "p99"}) {
                if (const auto a = swarm::sweep::mean_state_age(counters, k)) {
                    t[std::string("state_age_") + k] = *a;
                }
            }
        } catch (const std::exception& e) {
            logger()->warn("run {}: unreadable transport counters ({})", runs_[i].id, e.what());
        }
        if (!t.empty()) results_[i].transport = t;
    }

    /// A run whose `done` holds its key and whose summary.json loads is kept (with its wall
    /// time); true then.
    bool resume_run(std::size_t i) {
        const fs::path rundir = run_dir(i);
        if (!fs::exists(rundir / "done")) return false;
        std::istringstream done(swarm::read_config_file(rundir / "done", "run's done file"));
        std::string stored_key, line;
        while (std::getline(done, line) && line != "--") stored_key += line + '\n';
        std::getline(done, line);
        if (stored_key != run_key(i) || !fs::exists(rundir / "summary.json")) return false;
        load_result(i);
        if (results_[i].status != "ok") return false;
        wall_[i] = std::atof(line.c_str());
        return true;
    }

    /// Resume: what is done stays; anything else is redone from an empty directory. Reference
    /// runs first, so partial results already have their energy gaps.
    void resume() {
        std::vector<std::size_t> order(runs_.size());
        for (std::size_t i = 0; i < runs_.size(); ++i) order[i] = i;
        std::stable_partition(order.begin(), order.end(),
                              [&](std::size_t i) { return runs_[i].reference_id == runs_[i].id; });
        for (const std::size_t i : order) {
            if (resume_run(i)) {
                ++skipped_;
                continue;
            }
            if (fs::exists(run_dir(i))) fs::remove_all(run_dir(i));
            pending_.push_back(i);
        }
    }

    void write_results() const {
        write_text(dir_ / "results.csv",
                   swarm::sweep::results_csv(spec_, runs_, results_, o_.engine));
        std::string t = "run_id,status,wall_time_s\n";
        for (std::size_t i = 0; i < runs_.size(); ++i) {
            t += runs_[i].id + "," + results_[i].status + "," +
                 (wall_[i] >= 0 ? swarm::sweep::format_number(wall_[i]) : "") + "\n";
        }
        write_text(dir_ / "timing.csv", t);
    }

    /// Interrupted: nothing new starts, every running child gets SIGINT.
    void stop_all() {
        stopping_ = true;
        pending_.clear();
        for (auto& j : running_) {
            kill(j.pid, SIGINT);
            j.signalled = true;
            j.signal_time = Clock::now();
        }
    }

    /// Starts pending runs in free slots up to `jobs` at a time.
    void start_jobs() {
        while (!stopping_ && !pending_.empty() &&
               running_.size() < static_cast<std::size_t>(jobs_)) {
            Job j;
            j.run = pending_.front();
            pending_.pop_front();
            j.slot = static_cast<int>(std::find(slot_busy_.begin(), slot_busy_.end(), false) -
                                      slot_busy_.begin());
            slot_busy_[static_cast<std::size_t>(j.slot)] = true;
            const fs::path rundir = run_dir(j.run);
            fs::create_directories(rundir);
            std::string key;
            const auto args = child_args(runs_[j.run], j.slot, &key);
            std::string cmd;
            for (const auto& a : args) cmd += (cmd.empty() ? "" : " ") + a;
            write_text(rundir / "command.txt", cmd + "\n");
            j.start = Clock::now();
            j.pid = spawn(args, rundir / "run.log");
            running_.push_back(j);
        }
    }

    /// A running child past --timeout gets SIGINT; past the grace after that, SIGKILL.
    void enforce_timeout(Job& j, Clock::time_point now, double age) const {
        if (!j.signalled && o_.timeout > 0 && age > o_.timeout) {
            logger()->warn("run {} exceeded --timeout {} s; stopping it", runs_[j.run].id,
                           o_.timeout);
            kill(j.pid, SIGINT);
            j.signalled = true;
            j.signal_time = now;
        } else if (j.signalled &&
                   std::chrono::duration<double>(now - j.signal_time).count() > o_.grace) {
            kill(-j.pid, SIGKILL);
            kill(j.pid, SIGKILL);
        }
    }

    /// Records a finished child: its result, `done` with its key, or a failure.
    void finish_job(const Job& j, int rc, double age) {
        const std::size_t i = j.run;
        const fs::path rundir = run_dir(i);
        wall_[i] = age;
        slot_busy_[static_cast<std::size_t>(j.slot)] = false;
        if (rc == 0) {
            load_result(i);
        } else {
            results_[i] = {stopping_ ? "pending" : "failed", std::nullopt, std::nullopt};
        }
        if (results_[i].status == "ok") {
            write_text(rundir / "done",
                       run_key(i) + "--\n" + swarm::sweep::format_number(age) + "\n");
            ++done_;
        } else if (!stopping_) {
            ++failed_;
            ++done_;
            logger()->warn("run {} failed (exit code {}); see {}", runs_[i].id, rc,
                           (rundir / "run.log").string());
        }
    }

    /// Reaps finished children; true if any finished.
    bool reap_jobs() {
        bool reaped = false;
        for (auto it = running_.begin(); it != running_.end();) {
            int status = 0;
            const pid_t r = waitpid(it->pid, &status, WNOHANG);
            const auto now = Clock::now();
            const double age = std::chrono::duration<double>(now - it->start).count();
            if (r == 0) {
                enforce_timeout(*it, now, age);
                ++it;
                continue;
            }
            reaped = true;
            const int rc = r < 0               ? -1
                           : WIFEXITED(status) ? WEXITSTATUS(status)
                                               : 128 + WTERMSIG(status);
            finish_job(*it, rc, age);
            it = running_.erase(it);
        }
        return reaped;
    }

    const Options& o_;
    const Plan plan_;
    const swarm::sweep::SweepSpec& spec_;
    const std::vector<swarm::sweep::RunSpec>& runs_;
    const fs::path dir_;
    const int jobs_;
    int threads_ = 1;
    std::string exe_;

    std::vector<swarm::sweep::RunResult> results_;
    std::vector<double> wall_;  ///< wall time per run [s], -1 = not run
    std::deque<std::size_t> pending_;
    std::vector<Job> running_;
    std::vector<bool> slot_busy_;
    std::size_t skipped_ = 0;  ///< resumed
    std::size_t done_ = 0;
    std::size_t failed_ = 0;
    bool stopping_ = false;
};

int run_sweep(const Options& o) {
    Plan plan = make_plan(o);
    if (o.dry_run) {
        for (const auto& r : plan.runs) {
            std::printf("%s%s\n", r.id.c_str(), r.grid ? "" : "  (reference)");
        }
        return swarm::kExitOk;
    }
    Sweep sweep(o, std::move(plan));
    return sweep.run();
}

const swarm::app::CommandRegistrar kRegisterSweep{
    "sweep", "Run a parameter sweep (sweep file: base scenario + axes) and aggregate results.csv",
    [](CLI::App& cmd) {
        auto o = std::make_shared<Options>();
        cmd.add_option("sweep", o->sweep_file, "Sweep YAML file (see docs/study.md)")
            ->required()
            ->check(CLI::ExistingFile);
        cmd.add_option("--out", o->out, "Output directory (reused to resume)")->required();
        cmd.add_option("--engine", o->engine,
                       "lockstep: `swarm launch --time lockstep` over DDS (default); sim: "
                       "`swarm sim` in-process runs (same numbers, much faster); realtime: "
                       "`swarm launch --time realtime` (wall clock, not bit-reproducible; the "
                       "engine for network.transport_loss)")
            ->check(CLI::IsMember({"sim", "lockstep", "realtime"}))
            ->capture_default_str();
        cmd.add_option("--jobs,-j", o->jobs, "Runs at a time (default: number of cores)")
            ->check(CLI::NonNegativeNumber);
        cmd.add_option("--threads", o->threads,
                       "Threads per `swarm sim` run (--engine sim; same results for any count). "
                       "Default 0: cores / jobs, at least 1 (so 1 per run when --jobs is the "
                       "number of cores)")
            ->check(CLI::Range(0, 256));
        cmd.add_option("--domain-base", o->domain_base,
                       "DDS domain of lockstep slot 0; slot i uses base + i")
            ->check(CLI::Range(0, 232))
            ->capture_default_str();
        cmd.add_option("--vendor", o->vendor,
                       "Lockstep vendor when the sweep has no vendor axis (overrides `vendor`)")
            ->check(CLI::IsMember({"fastdds", "cyclonedds", "mixed"}));
        cmd.add_option("--timeout", o->timeout, "Stop a run after this many wall seconds (0: none)")
            ->check(CLI::NonNegativeNumber);
        cmd.add_option("--grace", o->grace, "SIGKILL a run this long after SIGINT [s]")
            ->capture_default_str();
        cmd.add_option("--netns-wrapper", o->netns_wrapper,
                       "Runs with network.transport_loss > 0: the namespace wrapper (default "
                       "$SWARM_LOSSY_NETNS, else scripts/lossy-netns.sh of the source tree)");
        cmd.add_flag("!--no-progress", o->progress, "No progress line on stderr");
        cmd.add_flag("--dry-run", o->dry_run, "Validate and list the run ids, run nothing");
        cmd.footer(
            "Exit codes: 0 all runs ok, 1 some run failed, 2 bad sweep file or command line, 130 "
            "interrupted (rerun the same command to resume; finished runs are kept).");
        return [o] { return run_sweep(*o); };
    }};

}  // namespace
