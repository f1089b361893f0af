// `swarm agent`: one UAV as one process and one DDS participant (realtime or lockstep time).
#include <spdlog/spdlog.h>

#include <memory>
#include <string>

#include "swarm/agent/runtime.hpp"
#include "swarm/app/command.hpp"
#include "swarm/common/error.hpp"

namespace {

struct Cli {
    swarm::agent::AgentOptions options;
    std::string vendor = "cyclonedds";
    std::string log_level = "info";
    std::string time = "realtime";
};

const swarm::app::CommandRegistrar kRegisterAgent{
    "agent", "Run one agent of a scenario as its own DDS participant", [](CLI::App& cmd) {
        auto cli = std::make_shared<Cli>();
        auto& o = cli->options;
        cmd.add_option("--id", o.id, "Agent id, 0 .. agents.count-1")->required();
        swarm::app::add_run_member_options(cmd, o, cli->vendor, "agent_<id>");
        cmd.add_option("--counters", o.counters_file,
                       "Write the per-link counters as JSON to this file every report");
        cmd.add_option("--stats-interval", o.stats_interval, "LinkStats period [s]")
            ->capture_default_str();
        cmd.add_option("--start-timeout", o.start_timeout,
                       "Give up without a supervisor's start after this [s]")
            ->capture_default_str();
        cmd.add_option("--time", cli->time,
                       "realtime (steps on the supervisor's epoch clock) | lockstep (steps on "
                       "the time master's grants; deterministic)")
            ->check(CLI::IsMember({"realtime", "lockstep"}))
            ->capture_default_str();
        cmd.add_flag("--join", o.join,
                     "Realtime: join a running swarm (late start or restart): never announce the "
                     "t = 0 initial state");
        cmd.add_option("--stagger-slots", o.stagger_slots,
                       "Realtime: spread the agents' step instants over this many slots of the "
                       "period (agent i in slot i mod S), so that N agents do not all wake at "
                       "once; 1 = every agent on the epoch grid (see docs/benchmarks.md)")
            ->check(CLI::Range(1, 1000))
            ->capture_default_str();
        cmd.add_option("--master-timeout", o.master_timeout,
                       "Lockstep: stop with an error after this long without a grant [s]")
            ->capture_default_str();
        cmd.add_option("--log-level", cli->log_level, "trace|debug|info|warn|error|off")
            ->capture_default_str();
        return [cli] {
            swarm::app::set_log_level(cli->log_level);
            cli->options.vendor = swarm::mw::parse_vendor(cli->vendor);
            cli->options.time = cli->time == "lockstep" ? swarm::agent::TimeMode::kLockstep
                                                        : swarm::agent::TimeMode::kRealtime;
            cli->options.stop = swarm::app::stop_requested;
            return swarm::agent::run_agent(cli->options);
        };
    }};

}  // namespace
