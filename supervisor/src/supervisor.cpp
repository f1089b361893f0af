#include "swarm/supervisor/supervisor.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <set>
#include <thread>

#include "swarm/app/command.hpp"
#include "swarm/common/clock.hpp"
#include "swarm/common/error.hpp"

namespace swarm::supervisor {

namespace {

std::shared_ptr<spdlog::logger> logger() {
    static auto log = [] {
        auto l = spdlog::get("supervisor");
        if (!l) l = spdlog::stderr_color_mt("supervisor");
        return l;
    }();
    return log;
}

}  // namespace

msg::FormationCommand phase_command(const sim::Scenario& scenario, std::size_t i,
                                    std::uint64_t seq) {
    const sim::Phase& ph = scenario.phases.at(i);
    msg::FormationCommand c;
    c.seq = seq;
    c.phase = static_cast<std::uint32_t>(i);
    c.t_effective = ph.t_start;
    c.mu = ph.params.mu;
    c.r = ph.params.r;
    c.c_r = ph.params.c_r;
    c.l_r = ph.params.l_r;
    c.c_h = ph.params.c_h;
    c.c_e = ph.params.c_e;
    c.l_e = ph.params.l_e;
    c.k = {ph.params.k.x(), ph.params.k.y(), ph.params.k.z()};
    c.u_x = ph.params.u_x;
    return c;
}

int run_supervisor(const SupervisorOptions& o) {
    using namespace std::chrono_literals;
    std::vector<std::string> overrides = o.overrides;
    if (o.duration) overrides.push_back("time.duration=" + std::to_string(*o.duration));
    if (o.seed) overrides.push_back("seed=" + std::to_string(*o.seed));
    const sim::Scenario scenario = sim::load_scenario(o.scenario, overrides);
    if (!(o.start_delay >= 0.0) || !(o.lead >= 0.0)) {
        throw ConfigError("--start-delay and --lead must be >= 0 s");
    }
    auto log = logger();

    mw::ParticipantConfig pc;
    pc.vendor = o.vendor;
    pc.domain = o.domain;
    pc.name = "supervisor";
    pc.network_config = o.network_config;
    auto participant = mw::make_participant(pc);
    auto run_out = participant->run_writer(std::string(mw::kRunTopic), "run");
    auto cmd_out = participant->command_writer(std::string(mw::kCommandTopic), "command");
    auto states = o.wait_agents > 0
                      ? participant->state_reader(std::string(mw::kStateTopic), "state")
                      : nullptr;

    if (states) {  // the agents announce their initial state until the start
        std::set<std::uint32_t> seen;
        std::vector<mw::Received<msg::AgentState>> buf;
        const auto t0 = std::chrono::steady_clock::now();
        while (static_cast<int>(seen.size()) < o.wait_agents && !app::stop_requested()) {
            if (std::chrono::steady_clock::now() - t0 >
                std::chrono::duration<double>(o.wait_timeout)) {
                log->warn("only {} of {} agents announced after {} s; starting anyway", seen.size(),
                          o.wait_agents, o.wait_timeout);
                break;
            }
            (void)states->wait(50ms);
            buf.clear();
            states->take(buf);
            for (const auto& r : buf) seen.insert(r.data.id);
        }
        log->info("{} agents announced after {:.2f} s", seen.size(),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }

    const std::int64_t epoch = realtime_ns() + static_cast<std::int64_t>(o.start_delay * 1e9);
    const auto sim_now = [&] { return static_cast<double>(realtime_ns() - epoch) * 1e-9; };
    msg::RunControl rc;
    rc.run_id = static_cast<std::uint64_t>(epoch) ^ (scenario.seed << 1);
    rc.epoch_ns = epoch;
    rc.duration = scenario.time.duration;
    rc.state = 0;

    std::uint64_t seq = 0;
    std::size_t next_command = 0;  // phases whose command is published
    std::size_t next_switch = 0;   // phases whose switch was logged
    const auto publish_due_commands = [&](double t) {
        while (next_command < scenario.phases.size() &&
               (next_command == 0 || scenario.phases[next_command].t_start - o.lead <= t) &&
               scenario.phases[next_command].t_start < scenario.time.duration) {
            if (!cmd_out->write(phase_command(scenario, next_command, ++seq))) {
                log->warn("command of phase {} refused by the middleware", next_command);
            }
            ++next_command;
        }
    };
    publish_due_commands(sim_now());
    if (!run_out->write(rc)) throw RuntimeError("RunControl refused by the middleware");
    log->info("run {}: {} agents, {} phases, {} s; epoch in {:.2f} s ({})", rc.run_id,
              scenario.agents.count, scenario.phases.size(), scenario.time.duration, o.start_delay,
              mw::vendor_name(o.vendor));

    int exit_code = kExitOk;
    while (true) {
        if (app::stop_requested()) {
            log->warn("interrupted at t = {:.2f} s", sim_now());
            exit_code = kExitInterrupted;
            break;
        }
        const double t = sim_now();
        publish_due_commands(t);
        while (next_switch < next_command && scenario.phases[next_switch].t_start <= t) {
            const auto& ph = scenario.phases[next_switch];
            log->info("phase {} ({}) at t = {:.2f} s: mu {} r {} k ({}, {}, {}) u_x {}",
                      next_switch, ph.name, ph.t_start, ph.params.mu, ph.params.r, ph.params.k.x(),
                      ph.params.k.y(), ph.params.k.z(), ph.params.u_x);
            ++next_switch;
        }
        if (t >= scenario.time.duration) break;
        std::this_thread::sleep_for(10ms);
    }
    rc.state = 1;
    if (!run_out->write(rc)) log->error("stop refused by the middleware");
    log->info("stop published at t = {:.2f} s", sim_now());
    std::this_thread::sleep_for(std::chrono::duration<double>(o.linger));
    return exit_code;
}

}  // namespace swarm::supervisor
