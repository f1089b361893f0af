// `swarm supervisor`: the run's epoch, the phase schedule and the stop.
#include <spdlog/spdlog.h>

#include <memory>
#include <string>

#include "swarm/app/command.hpp"
#include "swarm/supervisor/supervisor.hpp"
#include "swarm/supervisor/time_master.hpp"

namespace {

struct Cli {
    swarm::supervisor::SupervisorOptions options;
    std::string vendor = "cyclonedds";
    std::string log_level = "info";
    std::string time = "realtime";
};

const swarm::app::CommandRegistrar kRegisterSupervisor{
    "supervisor",
    "Publish a scenario's start epoch (or, lockstep, its clock grants) and phase commands to the "
    "agents, then stop",
    [](CLI::App& cmd) {
        auto cli = std::make_shared<Cli>();
        auto& o = cli->options;
        swarm::app::add_run_member_options(cmd, o, cli->vendor, "supervisor");
        cmd.add_option("--start-delay", o.start_delay, "Epoch = ready time + this [s]")
            ->check(swarm::app::finite_range(0.0, 3600.0))
            ->capture_default_str();
        cmd.add_option("--lead", o.lead, "Publish phase commands this early [s]")
            ->check(swarm::app::finite_range(0.0, 3600.0))
            ->capture_default_str();
        cmd.add_option("--wait-agents", o.wait_agents,
                       "Wait for this many agents to announce themselves before the epoch")
            ->capture_default_str();
        cmd.add_option("--wait-timeout", o.wait_timeout, "Stop waiting for agents after [s]")
            ->check(swarm::app::finite_range(0.0, 1e6))
            ->capture_default_str();
        cmd.add_option("--stop-ack-timeout", o.stop_ack_timeout,
                       "After the stop, wait up to this long for every reader to acknowledge it "
                       "(repairs under packet loss; 0: do not wait) [s]")
            ->check(swarm::app::finite_range(0.0, 3600.0))
            ->capture_default_str();
        cmd.add_option("--time", cli->time,
                       "realtime (publish an epoch; agents step on the wall clock) | lockstep "
                       "(be the time master: grant steps as the members' states arrive)")
            ->check(CLI::IsMember({"realtime", "lockstep"}))
            ->capture_default_str();
        cmd.add_option("--rtf", o.rtf, "Lockstep: pace to this real-time factor (0: max speed)")
            ->check(swarm::app::finite_range(0.0, 1e6))
            ->capture_default_str();
        cmd.add_option("--member-timeout", o.member_timeout,
                       "Lockstep: remove a member that does not answer a grant within this [s]")
            ->check(swarm::app::finite_range(0.0, 3600.0, true))
            ->capture_default_str();
        cmd.add_option("--window", o.window,
                       "Lockstep: the members may run this many steps beyond the step every "
                       "member's state reached the master (1: one grant per step; 0: by swarm "
                       "size, 32 up to 16 agents, 4 up to 40, else 1)")
            ->check(CLI::Range(0, swarm::supervisor::kMaxWindow))
            ->capture_default_str();
        cmd.add_option("--progress-interval", o.progress_interval,
                       "Lockstep: progress line every this many wall seconds (0: none)")
            ->check(swarm::app::finite_range(0.0, 1e6))
            ->capture_default_str();
        cmd.add_option("--result", o.result_file,
                       "Lockstep: write the result (steps, members, removals, state hash) as JSON");
        cmd.add_option("--state", o.state_file,
                       "Realtime: save the run's epoch, run id and published commands here "
                       "(atomically, after each change) for --resume");
        cmd.add_option("--resume", o.resume_file,
                       "Realtime: continue the run saved by --state (same epoch and run id, the "
                       "commands due now republished, no wait for agents)");
        cmd.add_option("--log-level", cli->log_level, "trace|debug|info|warn|error|off")
            ->capture_default_str();
        return [cli] {
            swarm::app::set_log_level(cli->log_level);
            cli->options.vendor = swarm::mw::parse_vendor(cli->vendor);
            cli->options.lockstep = cli->time == "lockstep";
            cli->options.stop = swarm::app::stop_requested;
            return swarm::supervisor::run_supervisor(cli->options);
        };
    }};

}  // namespace
