#pragma once
// Subcommand registry of the `swarm` executable.
//
// Each component registers its subcommands from its own translation unit:
//
//   static swarm::app::CommandRegistrar reg{"sim", "Run a scenario in-process",
//       [](CLI::App& cmd) {
//           auto opts = std::make_shared<Options>();
//           cmd.add_option("scenario", opts->scenario, "Scenario YAML")->required();
//           return [opts] { return run_sim(*opts); };   // returns an exit code
//       }};
//
// main() parses the command line, runs the selected command, maps ConfigError to exit code 2,
// any other exception to 1, and SIGINT/SIGTERM to stop_requested().

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace swarm::app {

using RunFn = std::function<int()>;
/// Adds options to the subcommand and returns the function that runs it after parsing.
using SetupFn = std::function<RunFn(CLI::App&)>;

struct CommandSpec {
    std::string name;
    std::string description;
    SetupFn setup;
};

/// All registered commands, in registration order.
std::vector<CommandSpec>& command_registry();

struct CommandRegistrar {
    CommandRegistrar(std::string name, std::string description, SetupFn setup);
};

/// A check for a numeric option: a finite number in [lo, hi] (CLI::Range lets NaN through, and
/// CLI::NonNegativeNumber "nan" and "inf"). `lo_open` excludes lo itself (a value > lo).
CLI::Validator finite_range(double lo, double hi, bool lo_open = false);

/// Sets spdlog's level from --log-level; throws ConfigError for an unknown name.
void set_log_level(const std::string& level);

/// --network-config, --security and --identity of a process with a DDS participant (`Options`
/// has network_config, security_dir and identity); `identity_default` is named in the help.
template <class Options>
void add_security_options(CLI::App& cmd, Options& o, const std::string& identity_default) {
    cmd.add_option("--network-config", o.network_config,
                   "Vendor network XML (default: loopback-only files in qos/)");
    cmd.add_option("--security", o.security_dir,
                   "DDS Security keystore made by `swarm keys` (default: off)");
    cmd.add_option("--identity", o.identity,
                   "Security identity in the keystore (default: " + identity_default + ")");
}

/// The options of a member of a run (`swarm agent`, `swarm supervisor`): --scenario, --dds,
/// --domain, --seed, --duration, --set and the security options. `Options` has scenario,
/// domain, seed, duration and overrides besides those of add_security_options.
template <class Options>
void add_run_member_options(CLI::App& cmd, Options& o, std::string& vendor,
                            const std::string& identity_default) {
    cmd.add_option("--scenario", o.scenario, "Scenario YAML")->required();
    cmd.add_option("--dds", vendor, "Middleware: fastdds | cyclonedds")->capture_default_str();
    cmd.add_option("--domain", o.domain, "DDS domain id")->capture_default_str();
    cmd.add_option("--seed", o.seed, "Run seed (overrides the scenario's)");
    cmd.add_option("--duration", o.duration, "Scenario duration override [s]");
    cmd.add_option("--set", o.overrides, "Scenario override FIELD=VALUE (repeatable)");
    add_security_options(cmd, o, identity_default);
}

/// True once SIGINT or SIGTERM arrived. Long-running commands poll it and stop cleanly.
bool stop_requested() noexcept;
/// Request a stop programmatically (e.g. from a test or a fatal peer condition).
void request_stop() noexcept;
/// The full command line of this process, as typed (recorded with results).
const std::string& command_line();

}  // namespace swarm::app
