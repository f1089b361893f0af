// `swarm threshold`: for each seed, where does a run's outcome flip along one scalar field
// (issue 19)? Runs `swarm sim` children (in-process engine: deterministic, cheap) on the grid of
// sweep::find_thresholds (coarse scan, then every grid point around each flip) and writes
//   DIR/runs/seed=S/<name>=<value>/   the child's outputs (summary.json), run.log, command.txt
//   DIR/points.csv                    seed, value, success, <phase>_converged, min_separation
//   DIR/thresholds.csv                per seed: first failure, onset of the final failure, flips
// Outcome of a run (docs/study.md): phase --phase converged and the whole run's minimum
// separation >= --min-separation (default: the scenario's constraints.min_separation).
// A run directory whose command.txt equals the new command and holds summary.json is reused.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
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
#include "swarm/sweep/threshold.hpp"

namespace {

namespace fs = std::filesystem;

struct Options {
    std::string scenario;
    std::string field = "network.links.latency";
    double from = 0.0;
    double to = 1.0;
    double step = 0.02;
    double coarse = 0.1;
    std::vector<std::uint64_t> seeds{1, 2, 3, 4, 5};
    std::vector<std::string> overrides;
    std::string out;
    int jobs = 0;
    std::string phase = "B";
    double min_separation = -1.0;  ///< < 0: the scenario's constraints.min_separation
};

struct Outcome {
    bool success = false;
    bool converged = false;
    double min_separation = 0.0;
};

std::string read_text(const fs::path& file) {
    std::ifstream in(file);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

void write_text(const fs::path& file, const std::string& text) {
    if (!swarm::write_file_atomic(file.string(), text)) {
        throw swarm::RuntimeError(file.string() + ": write failed");
    }
}

class Runner {
  public:
    Runner(const Options& o, double min_sep) : o_(o), min_sep_(min_sep) {
        exe_ = fs::read_symlink("/proc/self/exe").string();
        const auto dot = o.field.rfind('.');
        name_ = dot == std::string::npos ? o.field : o.field.substr(dot + 1);
        jobs_ = o.jobs > 0 ? o.jobs
                           : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    }

    /// Outcomes of the values of one seed, up to `jobs` children at a time.
    std::vector<Outcome> run(std::uint64_t seed, const std::vector<double>& values) {
        struct Job {
            std::size_t k;
            pid_t pid;
        };
        std::vector<Outcome> out(values.size());
        std::vector<Job> running;
        std::size_t next = 0;
        while (next < values.size() || !running.empty()) {
            if (swarm::app::stop_requested()) {
                for (const auto& j : running) kill(-j.pid, SIGKILL);
                for (const auto& j : running) waitpid(j.pid, nullptr, 0);
                throw swarm::RuntimeError("interrupted");
            }
            while (next < values.size() && running.size() < static_cast<std::size_t>(jobs_)) {
                const std::size_t k = next++;
                const fs::path dir = run_dir(seed, values[k]);
                const auto args = child_args(seed, values[k], dir);
                std::string cmd;
                for (const auto& a : args) cmd += (cmd.empty() ? "" : " ") + a;
                cmd += "\n";
                if (fs::exists(dir / "summary.json") && fs::exists(dir / "command.txt") &&
                    read_text(dir / "command.txt") == cmd) {
                    out[k] = outcome(dir);
                    ++reused_;
                    continue;
                }
                fs::remove_all(dir);
                fs::create_directories(dir);
                write_text(dir / "command.txt", cmd);
                running.push_back({k, swarm::spawn_child(args, dir / "run.log", false)});
            }
            bool reaped = false;
            for (auto it = running.begin(); it != running.end();) {
                int status = 0;
                const pid_t r = waitpid(it->pid, &status, WNOHANG);
                if (r == 0) {
                    ++it;
                    continue;
                }
                reaped = true;
                const fs::path dir = run_dir(seed, values[it->k]);
                if (r < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
                    for (const auto& j : running) {
                        if (j.pid != it->pid) kill(-j.pid, SIGKILL);
                    }
                    fs::remove(dir / "command.txt");
                    throw swarm::RuntimeError("run " + dir.string() + " failed; see " +
                                              (dir / "run.log").string());
                }
                out[it->k] = outcome(dir);
                ++runs_;
                it = running.erase(it);
            }
            if (!reaped) std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        return out;
    }

    [[nodiscard]] fs::path run_dir(std::uint64_t seed, double v) const {
        return fs::absolute(o_.out) / "runs" / ("seed=" + std::to_string(seed)) /
               (name_ + "=" + swarm::sweep::format_number(v));
    }
    [[nodiscard]] const std::string& name() const { return name_; }
    [[nodiscard]] std::size_t runs() const { return runs_; }
    [[nodiscard]] std::size_t reused() const { return reused_; }

  private:
    std::vector<std::string> child_args(std::uint64_t seed, double v, const fs::path& dir) const {
        std::vector<std::string> a{exe_,
                                   "sim",
                                   fs::absolute(o_.scenario).string(),
                                   "--out",
                                   dir.string(),
                                   "--seed",
                                   std::to_string(seed),
                                   "--threads",
                                   "1"};
        for (const auto& s : o_.overrides) {
            a.push_back("--set");
            a.push_back(s);
        }
        a.push_back("--set");
        a.push_back(o_.field + "=" + swarm::sweep::format_number(v));
        return a;
    }

    [[nodiscard]] Outcome outcome(const fs::path& dir) const {
        std::ifstream in(dir / "summary.json");
        const auto s = nlohmann::json::parse(in);
        Outcome r;
        for (const auto& p : s.at("phases")) {
            if (p.at("name") == o_.phase) r.converged = p.at("converged").get<bool>();
        }
        r.min_separation = s.at("global").at("min_separation").get<double>();
        r.success = r.converged && r.min_separation >= min_sep_;
        return r;
    }

    const Options& o_;
    double min_sep_;
    std::string exe_, name_;
    int jobs_ = 1;
    std::size_t runs_ = 0, reused_ = 0;
};

int run_threshold(const Options& o) {
    using namespace swarm;
    auto log = named_logger("threshold");
    log->set_pattern("%n: %v");
    // Validate the whole grid's end points (and the field) before running anything.
    const auto base = sim::load_scenario(o.scenario, o.overrides);
    for (const double v : {o.from, o.to}) {
        auto ov = o.overrides;
        ov.push_back(o.field + "=" + sweep::format_number(v));
        (void)sim::load_scenario(o.scenario, ov);
    }
    if (!(o.to > o.from)) throw ConfigError("--to must be greater than --from");
    const double span = (o.to - o.from) / o.step;
    const double stride = o.coarse / o.step;
    if (std::abs(span - std::round(span)) > 1e-6 || std::abs(stride - std::round(stride)) > 1e-6 ||
        std::round(stride) < 1) {
        throw ConfigError("--to - --from and --coarse must be whole multiples of --step");
    }
    bool has_phase = false;
    for (const auto& p : base.phases) has_phase |= p.name == o.phase;
    if (!has_phase) throw ConfigError("--phase " + o.phase + ": the scenario has no such phase");
    const double min_sep =
        o.min_separation >= 0 ? o.min_separation : base.constraints.min_separation;
    const sweep::ThresholdGrid grid{o.from, o.step, static_cast<std::size_t>(std::round(span)),
                                    static_cast<std::size_t>(std::round(stride))};

    fs::create_directories(fs::path(o.out) / "runs");
    {
        std::ofstream cmd(fs::path(o.out) / "command.txt", std::ios::app);
        cmd << app::command_line() << '\n';
    }
    Runner runner(o, min_sep);
    std::string points =
        "seed," + runner.name() + ",success," + o.phase + "_converged,min_separation\n";
    std::string table = "seed,first_failure,final_onset,flips,runs\n";
    for (const auto seed : o.seeds) {
        std::map<std::size_t, Outcome> seen;
        const auto res = sweep::find_thresholds(grid, [&](const std::vector<std::size_t>& idx) {
            std::vector<double> values;
            for (const auto i : idx) values.push_back(grid.value(i));
            const auto got = runner.run(seed, values);
            std::vector<bool> ok;
            for (std::size_t k = 0; k < idx.size(); ++k) {
                seen[idx[k]] = got[k];
                ok.push_back(got[k].success);
            }
            return ok;
        });
        for (const auto& [i, r] : seen) {
            points += std::to_string(seed) + "," + sweep::format_number(grid.value(i)) + "," +
                      (r.success ? "1" : "0") + "," + (r.converged ? "1" : "0") + "," +
                      sweep::format_number(r.min_separation) + "\n";
        }
        std::string flips;
        for (const auto& f : res.flips) {
            flips += (flips.empty() ? "" : " ") + sweep::format_number(grid.value(f.lo)) +
                     (f.outcome_lo ? "ok" : "fail") + ">" + sweep::format_number(grid.value(f.hi)) +
                     (f.outcome_hi ? "ok" : "fail");
        }
        auto cell = [&](const std::optional<std::size_t>& i) {
            return i ? sweep::format_number(grid.value(*i)) : std::string();
        };
        table += std::to_string(seed) + "," + cell(res.first_failure) + "," +
                 cell(res.last_success_to_failure) + "," + flips + "," +
                 std::to_string(res.points.size()) + "\n";
        log->info(
            "seed {}: first failure {}, final onset {}, {} flip(s) [{}], {} points", seed,
            cell(res.first_failure).empty() ? "none" : cell(res.first_failure),
            cell(res.last_success_to_failure).empty() ? "none" : cell(res.last_success_to_failure),
            res.flips.size(), flips, res.points.size());
    }
    write_text(fs::path(o.out) / "points.csv", points);
    write_text(fs::path(o.out) / "thresholds.csv", table);
    std::fputs(table.c_str(), stdout);
    log->info("{} runs ({} reused) -> {}/thresholds.csv", runner.runs(), runner.reused(), o.out);
    return kExitOk;
}

const swarm::app::CommandRegistrar kRegisterThreshold{
    "threshold",
    "Find where a run's outcome (phase converged, separation kept) flips along one field, per "
    "seed",
    [](CLI::App& cmd) {
        auto o = std::make_shared<Options>();
        cmd.add_option("scenario", o->scenario, "Scenario YAML")
            ->required()
            ->check(CLI::ExistingFile);
        cmd.add_option("--field", o->field, "Scenario field scanned")->capture_default_str();
        cmd.add_option("--from", o->from, "First value")
            ->check(swarm::app::finite_range(-1e6, 1e6))
            ->capture_default_str();
        cmd.add_option("--to", o->to, "Last value")
            ->check(swarm::app::finite_range(-1e6, 1e6))
            ->capture_default_str();
        cmd.add_option("--step", o->step, "Resolution (e.g. one control period 0.02 s)")
            ->check(swarm::app::finite_range(0, 1e6, true))
            ->capture_default_str();
        cmd.add_option("--coarse", o->coarse, "Spacing of the coarse scan (a multiple of --step)")
            ->check(swarm::app::finite_range(0, 1e6, true))
            ->capture_default_str();
        cmd.add_option("--seeds", o->seeds, "Seeds (comma separated)")
            ->delimiter(',')
            ->capture_default_str();
        cmd.add_option("--set", o->overrides, "Scenario override FIELD=VALUE (repeatable)");
        cmd.add_option("--out", o->out, "Output directory (reused: equal runs are kept)")
            ->required();
        cmd.add_option("--jobs,-j", o->jobs, "Runs at a time (default: number of cores)")
            ->check(CLI::NonNegativeNumber);
        cmd.add_option("--phase", o->phase, "Phase that must converge")->capture_default_str();
        cmd.add_option("--min-separation", o->min_separation,
                       "Required minimum separation of the whole run [m] (default: the "
                       "scenario's constraints.min_separation)")
            ->check(swarm::app::finite_range(0, 1e6));
        return [o] { return run_threshold(*o); };
    }};

}  // namespace
