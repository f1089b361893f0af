#pragma once
// The supervisor: owns the run's clock origin and the phase schedule. It publishes RunControl
// (the start epoch, then "stop") and each phase's FormationCommand, RELIABLE + TRANSIENT_LOCAL,
// so that a late or restarted agent receives the run and the recent phases at once.
//
// Timeline (wall clock, CLOCK_REALTIME):
//   [optional] wait until --wait-agents distinct agents announce their initial state;
//   epoch = now + start_delay; phase 0's command, then RunControl{running, epoch};
//   phase i > 0: its command is published `lead` seconds before its t_start (effective at
//   t_start, so every agent switches on the same step), and a log line at the switch;
//   at t = duration: RunControl{stop}; linger briefly so reliable delivery completes; exit.
// With `lockstep` the supervisor is the run's time master instead (time_master.hpp): no epoch
// clock; the members may compute up to `window` steps beyond the step the master has
// confirmed (every member's state held), each step once it holds every member's state.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "swarm/mw/messages.hpp"
#include "swarm/mw/participant.hpp"
#include "swarm/sim/scenario.hpp"

namespace swarm::supervisor {

struct SupervisorOptions {
    std::string scenario;                ///< scenario YAML
    std::vector<std::string> overrides;  ///< FIELD=VALUE
    std::optional<std::uint64_t> seed;   ///< run seed override
    std::optional<double> duration;      ///< time.duration override [s]
    mw::Vendor vendor = mw::Vendor::kCycloneDds;
    std::uint32_t domain = 0;
    std::string network_config;
    std::string security_dir;    ///< DDS Security keystore (`swarm keys`); empty = off
    std::string identity;        ///< its identity; empty = "supervisor"
    double start_delay = 1.0;    ///< epoch = (time agents are ready) + this [s]
    double lead = 0.5;           ///< publish a phase's command this long before it applies [s]
    int wait_agents = 0;         ///< wait for this many announced agents before the epoch
    double wait_timeout = 30.0;  ///< give up waiting for agents after this, and start [s]
    double linger = 1.0;         ///< stay this long after "stop" [s]
    /// Before the linger, wait up to this long for every matched reader of the run topic to
    /// acknowledge the stop (RELIABLE): under real packet loss a stop lost on the way must be
    /// repaired before this process exits, or an agent never sees it. Below the agents' 10 s
    /// stop grace. [s]
    double stop_ack_timeout = 8.0;
    /// Realtime: keep the run's epoch, run id and published commands in this file (JSON,
    /// written atomically: write, fsync, rename) after each change, for --resume.
    std::string state_file;
    /// Realtime: continue the run saved in this file (state_file of a supervisor that died):
    /// the same epoch and run id, the commands due now republished with their sequence numbers,
    /// no wait for agents. Keeps updating it (unless state_file names another file).
    std::string resume_file;
    // Lockstep time master -------------------------------------------------------------------
    bool lockstep = false;  ///< be the time master (ClockGrant) instead of an epoch clock
    double rtf = 0.0;       ///< pace grants to this real-time factor (0: as fast as possible)
    double member_timeout =
        10.0;        ///< remove a member silent this long after the others answered [s]
    int window = 0;  ///< steps granted beyond the confirmed one (1: a grant per step; 0: by size)
    double progress_interval = 5.0;  ///< progress line every this many wall seconds (0: none)
    std::string result_file;         ///< lockstep result JSON (steps, members, removals, hash)
    /// Polled by the run: true ends it as interrupted (exit 130). The CLI passes its
    /// SIGINT/SIGTERM flag; a library user or test passes its own.
    std::function<bool()> stop = [] { return false; };
};

/// The FormationCommand of phase i of the scenario.
[[nodiscard]] msg::FormationCommand phase_command(const sim::Scenario& scenario, std::size_t i,
                                                  std::uint64_t seq);

/// What a realtime supervisor saves for a restart (--state, --resume).
struct ResumeState {
    std::uint64_t run_id = 0;
    std::int64_t epoch_ns = 0;
    double duration = 0.0;          ///< the scenario's time.duration [s]
    std::uint64_t seed = 0;         ///< the scenario's seed
    std::size_t phases = 0;         ///< the scenario's number of phases
    std::size_t commands_sent = 0;  ///< phases 0..commands_sent-1 were published
    std::uint64_t seq = 0;          ///< the last command's sequence number
    int restarts = 0;               ///< times the run was resumed
};

/// The JSON text of a state file.
[[nodiscard]] std::string to_json(const ResumeState& s);
/// Parses a state file's text; `file` names it in the ConfigError of a malformed one.
[[nodiscard]] ResumeState parse_resume_state(const std::string& text, const std::string& file);
/// Reads a state file and checks it belongs to this scenario (duration, seed, phases); throws
/// ConfigError naming the file and the field that differs.
[[nodiscard]] ResumeState load_resume_state(const std::string& file, const sim::Scenario& scenario);

/// Runs the supervisor. Returns 0 after a complete run, 130 if interrupted (it still publishes
/// "stop"). Throws ConfigError / RuntimeError.
int run_supervisor(const SupervisorOptions& options);

}  // namespace swarm::supervisor
