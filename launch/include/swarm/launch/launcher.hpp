#pragma once
// `swarm launch`: a whole distributed run on this machine (loopback only): the supervisor and N
// agent processes, each with its log file in the output directory, a `swarm record` process
// (OUT/record.swrec), Ctrl-C forwarding, and summary.json, trajectory.csv, states.csv and
// link_stats.csv computed from the record by recorder::analyze_recording (what `swarm analyze`
// does; its metrics come from the same sim::make_summary as `swarm sim`).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace swarm::launch {

/// A scheduled action on one agent at a simulation time.
struct AgentEvent {
    std::uint32_t id = 0;
    double t = 0.0;  ///< simulation time [s]
};

/// Restarts of one child role (supervisor, recorder) with LaunchOptions::restart.
inline constexpr int kMaxRestarts = 5;

struct LaunchOptions {
    std::string scenario;
    std::optional<int> agents;       ///< agents.count override
    std::string dds = "cyclonedds";  ///< fastdds | cyclonedds | mixed (even ids Cyclone)
    std::optional<std::uint64_t> seed;
    std::optional<double> duration;      ///< [s]
    std::vector<std::string> overrides;  ///< FIELD=VALUE, passed to every process
    std::string out;                     ///< output directory
    std::uint32_t domain = 0;
    std::string log_level = "info";
    /// Network configuration of every process (mw::network_config_path): "loopback" (UDP on
    /// 127.0.0.1, the default) or "fastdds-shm-only" (Fast DDS shared memory only; --dds fastdds).
    std::string network = "loopback";
    /// DDS Security keystore (`swarm keys`), passed to every child; empty = off.
    std::string security;
    double start_delay = 1.0;  ///< supervisor: epoch after the agents announced [s]
    double grace = 5.0;        ///< SIGINT/SIGTERM -> SIGKILL after this [s]
    /// Wall time between two agent process starts [s] (`--start-spacing`; 0: all at once).
    /// Measured at 60 and 100 Cyclone agents (docs/benchmarks.md, "100 agents at 50 Hz"):
    /// spaced 0.1 s apart, the 60-agent start had no UDP receive-buffer drops but took longer
    /// in all (12.6 s against 10.2 s), and the 100-agent start stalled as before, so the
    /// default is 0; the option is there to measure with.
    double start_spacing = 0.0;
    std::vector<AgentEvent> start_late;   ///< start these agents at t instead of at once
    std::vector<AgentEvent> kill;         ///< SIGKILL these agents at t (expected, no failure)
    std::vector<std::string> agent_args;  ///< extra arguments for every agent (tests)
    bool progress = true;                 ///< progress line every 2 s
    /// Run `swarm record` into <out>/record.swrec. false: no states, so summary.json holds the
    /// run's facts (exit codes, killed agents) without pattern metrics.
    bool record = true;
    std::string time = "realtime";  ///< realtime | lockstep (supervisor = time master)
    double rtf = 0.0;               ///< lockstep pacing (0: as fast as possible)
    double member_timeout = 10.0;   ///< lockstep: drop a silent member after this [s]
    int window = 0;  ///< lockstep: steps granted beyond the confirmed one (0: by size)
    std::optional<double> wall_limit;  ///< stop everything after this wall time [s]
    /// Restart a supervisor (realtime: it resumes the schedule from its state file) or a
    /// recorder (it appends to record.swrec) that a signal ended during the run, up to
    /// kMaxRestarts times each. Lockstep: the recorder only (a time master cannot resume).
    bool restart = false;
    /// Polled by the run: true ends it as interrupted (exit 130). The CLI passes its
    /// SIGINT/SIGTERM flag; a library user or test passes its own.
    std::function<bool()> stop = [] { return false; };
    std::string command_line;  ///< recorded in the launch's run info (the CLI passes its own)
};

/// "ID=T" -> AgentEvent; throws ConfigError naming the option.
[[nodiscard]] AgentEvent parse_agent_event(const std::string& text, const std::string& option);

/// Runs everything to the end. Exit code: 0 all agents and the supervisor exited cleanly,
/// 1 any of them failed, 130 interrupted.
int run_launch(const LaunchOptions& options);

}  // namespace swarm::launch
