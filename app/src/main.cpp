// `swarm`: the single command-line entry point. Thin: parse, dispatch, map errors to exit codes.
#include <spdlog/spdlog.h>

#include <csignal>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>

#include "swarm/app/command.hpp"
#include "swarm/common/error.hpp"
#include "swarm/common/version.hpp"

namespace swarm::app {
std::string& mutable_command_line();
}

namespace {
extern "C" void on_signal(int /*sig*/) { swarm::app::request_stop(); }
}  // namespace

int main(int argc, char** argv) {
    using namespace swarm;
    for (int i = 0; i < argc; ++i) {
        if (i) app::mutable_command_line() += ' ';
        app::mutable_command_line() += argv[i];
    }
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);

    CLI::App cli{
        "swarmfield: UAV swarm formation flight with bounded bifurcating potential "
        "fields, in-process or distributed over DDS (Fast DDS / Cyclone DDS)",
        "swarm"};
    cli.set_version_flag("--version", std::string(kVersion));
    cli.require_subcommand(1);
    cli.footer("Run 'swarm <command> --help' for the options of a command.");

    std::vector<std::pair<CLI::App*, app::RunFn>> commands;
    for (auto& spec : app::command_registry()) {
        CLI::App* sub = cli.add_subcommand(spec.name, spec.description);
        commands.emplace_back(sub, spec.setup(*sub));
    }
    try {
        cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = cli.exit(e);
        return rc == 0 ? kExitOk : kExitUsage;
    }
    try {
        for (auto& [sub, run] : commands) {
            if (sub->parsed()) return run();
        }
        return kExitUsage;
    } catch (const ConfigError& e) {
        std::fprintf(stderr, "swarm: error: %s\n", e.what());
        return kExitUsage;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "swarm: fatal: %s\n", e.what());
        return kExitFailure;
    }
}
