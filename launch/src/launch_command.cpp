// `swarm launch`: the supervisor and N agents on this machine, with a state logger.
#include <spdlog/spdlog.h>

#include <memory>
#include <string>

#include "swarm/app/command.hpp"
#include "swarm/common/error.hpp"
#include "swarm/launch/launcher.hpp"

namespace {

struct Cli {
    swarm::launch::LaunchOptions options;
    std::vector<std::string> late, kill;
    std::string interest = "scenario";
};

const swarm::app::CommandRegistrar kRegisterLaunch{
    "launch", "Run a scenario as a distributed swarm of agent processes on this machine",
    [](CLI::App& cmd) {
        auto cli = std::make_shared<Cli>();
        auto& o = cli->options;
        cmd.add_option("scenario", o.scenario, "Scenario YAML")->required();
        cmd.add_option("--agents", o.agents, "Number of agents (overrides agents.count)");
        cmd.add_option("--dds", o.dds, "fastdds | cyclonedds | mixed (half each)")
            ->capture_default_str();
        cmd.add_option("--seed", o.seed, "Run seed");
        cmd.add_option("--duration", o.duration, "Scenario duration override [s]");
        cmd.add_option("--set", o.overrides, "Scenario override FIELD=VALUE (repeatable)");
        cmd.add_option("--security", o.security,
                       "DDS Security keystore made by `swarm keys`, for every process (default: "
                       "off); each uses its own identity (agent_<id>, supervisor, recorder, "
                       "launcher)");
        cmd.add_option("--network", o.network,
                       "Network configuration of every process: loopback (UDP on 127.0.0.1) | "
                       "fastdds-shm-only (Fast DDS shared memory only, discovery included; "
                       "--dds fastdds; no Cyclone or remote peer; segments of killed processes "
                       "stay in /dev/shm: `fastdds shm clean`)")
            ->check(CLI::IsMember({"loopback", "fastdds-shm-only"}))
            ->capture_default_str();
        cmd.add_option("--interest", cli->interest,
                       "Interest management: on | off | scenario (network.interest.enabled of "
                       "the scenario): each agent receives full-rate states only from agents "
                       "within sensing_radius + margin (docs/middleware.md)")
            ->check(CLI::IsMember({"on", "off", "scenario"}))
            ->capture_default_str();
        cmd.add_option("--out", o.out, "Output directory")->required();
        cmd.add_option("--domain", o.domain, "DDS domain id")->capture_default_str();
        cmd.add_option("--log-level", o.log_level, "Log level of the child processes")
            ->capture_default_str();
        cmd.add_option("--start-delay", o.start_delay,
                       "Epoch this long after every agent announced itself [s]")
            ->check(swarm::app::finite_range(0.0, 3600.0))
            ->capture_default_str();
        cmd.add_option("--start-spacing", o.start_spacing,
                       "Wall time between two agent starts [s] (0: all at once)")
            ->check(swarm::app::finite_range(0.0, 10.0))
            ->capture_default_str();
        cmd.add_option("--grace", o.grace, "SIGKILL children this long after SIGTERM [s]")
            ->check(swarm::app::finite_range(0.0, 600.0))
            ->capture_default_str();
        cmd.add_option("--start-late", cli->late, "ID=T: start agent ID at simulation time T");
        cmd.add_option("--kill", cli->kill, "ID=T: SIGKILL agent ID at simulation time T");
        cmd.add_option("--agent-arg", o.agent_args, "Extra argument for every agent");
        cmd.add_option("--time", o.time,
                       "realtime: agents step on the wall clock | lockstep: the supervisor "
                       "grants every step; deterministic, equal to `swarm sim`, faster than "
                       "real time")
            ->check(CLI::IsMember({"realtime", "lockstep"}))
            ->capture_default_str();
        cmd.add_option("--rtf", o.rtf,
                       "Lockstep: pace the run to this real-time factor (default 0: as fast as "
                       "possible)")
            ->check(swarm::app::finite_range(0.0, 1e6))
            ->capture_default_str();
        cmd.add_option("--member-timeout", o.member_timeout,
                       "Lockstep: remove an agent whose state is missing this long after the "
                       "others' arrived [s]")
            ->check(swarm::app::finite_range(0.0, 3600.0, true))
            ->capture_default_str();
        cmd.add_option("--window", o.window,
                       "Lockstep: agents may run this many steps ahead of the step the time "
                       "master has confirmed (1: one grant per step; 0: by swarm size, 32 up to "
                       "16 agents, 4 up to 40, else 1)")
            ->check(CLI::Range(0, 48))
            ->capture_default_str();
        cmd.add_option("--wall-limit", o.wall_limit,
                       "Stop every process after this wall time [s] (default: realtime "
                       "duration + 120 s; lockstep 4 x duration + 300 s, or duration / rtf + "
                       "120 s)")
            ->check(swarm::app::finite_range(0.0, 1e7, true));
        cmd.add_flag("--restart", o.restart,
                     "Restart a supervisor or recorder that a signal ended during the run: the "
                     "supervisor resumes its schedule (realtime), the recorder appends to its "
                     "file");
        cmd.add_flag("!--no-progress", o.progress, "No progress lines");
        cmd.add_flag("!--no-record", o.record,
                     "Do not record the run's topics (default: swarm record -> OUT/record.swrec)");
        return [cli] {
            if (cli->interest != "scenario") {
                cli->options.overrides.push_back(std::string("network.interest.enabled=") +
                                                 (cli->interest == "on" ? "true" : "false"));
            }
            for (const auto& s : cli->late) {
                cli->options.start_late.push_back(
                    swarm::launch::parse_agent_event(s, "--start-late"));
            }
            for (const auto& s : cli->kill) {
                cli->options.kill.push_back(swarm::launch::parse_agent_event(s, "--kill"));
            }
            cli->options.stop = swarm::app::stop_requested;
            cli->options.command_line = swarm::app::command_line();
            return swarm::launch::run_launch(cli->options);
        };
    }};

}  // namespace
