#pragma once
// The agent process: binds AgentCore (step logic) and a TimeSource to the middleware seam.
// One process, one participant; topics and QoS profiles as in mw/participant.hpp and qos/.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "swarm/agent/peer_table.hpp"
#include "swarm/mw/messages.hpp"
#include "swarm/mw/participant.hpp"

namespace swarm::agent {

/// When an agent computes a step: free-running on the epoch clock, or on the time master's
/// ClockGrants (lockstep.hpp).
enum class TimeMode { kRealtime, kLockstep };

struct AgentOptions {
    std::uint32_t id = 0;                ///< agent id, [0, agents.count)
    std::string scenario;                ///< scenario YAML
    std::vector<std::string> overrides;  ///< FIELD=VALUE (--set)
    std::optional<std::uint64_t> seed;   ///< run seed override
    std::optional<double> duration;      ///< time.duration override [s]
    mw::Vendor vendor = mw::Vendor::kCycloneDds;
    std::uint32_t domain = 0;     ///< DDS domain id
    std::string network_config;   ///< vendor XML; empty = loopback defaults
    std::string security_dir;     ///< DDS Security keystore (`swarm keys`); empty = off
    std::string identity;         ///< its identity; empty = agent_<id>
    std::string counters_file;    ///< per-link counters JSON (rewritten every report)
    double stats_interval = 1.0;  ///< LinkStats / counters period [s]
    double start_timeout = 60.0;  ///< give up if no RunControl within this [s]
    double stop_grace = 10.0;     ///< wait this long past the duration for "stop" [s]
    TimeMode time = TimeMode::kRealtime;
    /// Realtime: this agent joins a running swarm (late start or restart): it never announces
    /// its t = 0 initial state, it starts where the formation is when the epoch shows.
    bool join = false;
    /// Realtime: agent i steps (i mod S) / S of a period after the epoch grid, S = this (at
    /// most agents.count), instead of every agent at the same instant (RealtimeClock); 1: all
    /// on the grid. Default 1: measured at 30 agents (docs/benchmarks.md), spreading the
    /// instants did not reduce late steps and cost 25-50 % more CPU (a receiver wakes once per
    /// slot instead of once per burst).
    int stagger_slots = 1;
    /// Lockstep: the run stops with an error ("time master lost") if it makes no progress
    /// (no new grant, or a granted step's states or command missing) for this long [s].
    double master_timeout = 30.0;
    /// Polled by the run: true ends it as interrupted (exit 130). The CLI passes its
    /// SIGINT/SIGTERM flag; a library user or test passes its own.
    std::function<bool()> stop = [] { return false; };
};

/// Runs the agent until RunControl stop or SIGINT/SIGTERM. Returns the exit code:
/// 0 stopped by the supervisor, 130 by a signal, 1 no start or no stop (supervisor lost), or
/// (lockstep) time master lost, removed from membership, or a supervisor in the other time mode.
/// Throws ConfigError on a bad scenario or id, RuntimeError if the middleware fails to start.
int run_agent(const AgentOptions& options);

}  // namespace swarm::agent
