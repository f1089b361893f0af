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

/// True once SIGINT or SIGTERM arrived. Long-running commands poll it and stop cleanly.
bool stop_requested() noexcept;
/// Request a stop programmatically (e.g. from a test or a fatal peer condition).
void request_stop() noexcept;
/// The full command line of this process, as typed (recorded with results).
const std::string& command_line();

}  // namespace swarm::app
