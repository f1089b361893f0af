#include "swarm/app/command.hpp"

#include <atomic>

namespace swarm::app {

namespace {
std::atomic<bool> g_stop{false};
}

std::vector<CommandSpec>& command_registry() {
    static std::vector<CommandSpec> registry;  // function-local: safe across static init order
    return registry;
}

CommandRegistrar::CommandRegistrar(std::string name, std::string description, SetupFn setup) {
    command_registry().push_back({std::move(name), std::move(description), std::move(setup)});
}

bool stop_requested() noexcept { return g_stop.load(std::memory_order_relaxed); }
void request_stop() noexcept { g_stop.store(true, std::memory_order_relaxed); }

std::string& mutable_command_line() {
    static std::string line;
    return line;
}
const std::string& command_line() { return mutable_command_line(); }

}  // namespace swarm::app
