#include "swarm/supervisor/supervisor.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "swarm/agent/core.hpp"
#include "swarm/common/clock.hpp"
#include "swarm/common/error.hpp"
#include "swarm/common/file.hpp"
#include "swarm/common/log.hpp"
#include "swarm/sim/state_hash.hpp"
#include "swarm/supervisor/time_master.hpp"

namespace swarm::supervisor {

namespace {

std::shared_ptr<spdlog::logger> logger() {
    static const auto log = swarm::named_logger("supervisor");
    return log;
}

Eigen::Vector3d vec(const msg::Vec3& v) { return {v[0], v[1], v[2]}; }

void hash_state(sim::StateHash& h, const msg::AgentState& s) {
    h.add(s.id, s.step, vec(s.position), vec(s.velocity), vec(s.euler), vec(s.body_rates));
}

struct Endpoints {
    mw::Writer<msg::RunControl>& run_out;
    mw::Writer<msg::FormationCommand>& cmd_out;
};

void write_result(const std::string& file, const nlohmann::json& j) {
    if (file.empty()) return;
    if (!write_file_atomic(file, j.dump(1) + '\n')) {
        throw RuntimeError(file + ": cannot write the lockstep result");
    }
}

/// The lockstep time master (time_master.hpp). Returns the exit code.
int run_time_master(const SupervisorOptions& o, const sim::Scenario& scenario,
                    mw::Participant& participant, Endpoints out) {
    using namespace std::chrono_literals;
    using Clock = std::chrono::steady_clock;
    auto log = logger();
    const double dt = 1.0 / scenario.network.state_rate_hz;
    const std::int64_t total = std::llround(scenario.time.duration / dt);
    const auto lead_steps = static_cast<std::int64_t>(std::llround(o.lead / dt));
    // Every agent's states, whatever partition they are in (interest management).
    auto states = participant.reader<msg::AgentState>(std::string(mw::kStateTopic),
                                                      "state_lockstep", mw::kAllPartitions);
    auto grants = participant.writer<msg::ClockGrant>();
    // Relays x_k of every member when a step stalls (see below); with interest management into
    // every agent's partition, so that each relayed state reaches the agents reading its sender.
    // DDS Security binds agent i to partition agent/i (docs/security.md): the relay writes into
    // every agent's partition, and a state whose writer may not speak for its id is dropped.
    const bool secured = o.security_dir.size() > 0;
    std::vector<std::string> relay_partitions;
    if (scenario.network.interest.enabled || secured) {
        for (int i = 0; i < scenario.agents.count; ++i) {
            relay_partitions.push_back(mw::agent_partition(static_cast<std::uint32_t>(i)));
        }
    }
    auto relay = participant.writer<msg::AgentState>(
        std::string(mw::kStateTopic),
        scenario.network.interest.enabled ? "state_lockstep_im" : "state_lockstep",
        relay_partitions);
    std::vector<mw::Received<msg::AgentState>> buf;
    std::uint64_t forged = 0;
    const auto take_states = [&] {
        buf.clear();
        states->take(buf);
        if (secured) forged += mw::drop_forged(buf);
    };

    // Membership: every agent that announced its x_0. Start once each member holds every
    // other member's x_0 (its announcement's `neighbours`), so the state topic is fully matched.
    const int expected = o.wait_agents > 0 ? o.wait_agents : scenario.agents.count;
    Announcements announced(static_cast<std::uint32_t>(scenario.agents.count));
    const auto t_wait = Clock::now();
    while (!announced.complete(static_cast<std::size_t>(expected))) {
        if (o.stop()) return kExitInterrupted;
        if (Clock::now() - t_wait > std::chrono::duration<double>(o.wait_timeout)) {
            log->warn(
                "after {} s: {} of {} agents announced, {} of them do not see every other "
                "one (non-deterministic start); starting anyway",
                o.wait_timeout, announced.states().size(), expected, announced.partial());
            break;
        }
        (void)states->wait(20ms);
        take_states();
        for (const auto& r : buf) announced.add(r.data);
    }
    const auto& x0 = announced.states();
    if (x0.empty()) {
        log->error("no agent announced itself within {} s: nothing to run", o.wait_timeout);
        return kExitFailure;
    }
    std::vector<std::uint32_t> ids;
    for (const auto& [id, s] : x0) ids.push_back(id);
    Membership members(ids, kMaxWindow + 4);  // a member is at most `window` steps ahead
    log->info("lockstep: {} members after {:.2f} s", ids.size(),
              std::chrono::duration<double>(Clock::now() - t_wait).count());

    msg::RunControl rc;
    rc.epoch_ns = realtime_ns();
    rc.run_id = static_cast<std::uint64_t>(rc.epoch_ns) ^ (scenario.seed << 1);
    rc.duration = scenario.time.duration;
    rc.state = 0;
    rc.time_mode = 1;

    std::uint64_t seq = 0;
    std::size_t next_command = 0;
    const auto publish_due_commands = [&](std::int64_t k) {
        while (next_command < scenario.phases.size()) {
            const auto start = std::llround(scenario.phases[next_command].t_start / dt);
            if (next_command > 0 && start - lead_steps > k) break;
            if (!out.cmd_out.write(phase_command(scenario, next_command, ++seq))) {
                throw RuntimeError("command of phase " + std::to_string(next_command) +
                                   " refused by the middleware");
            }
            ++next_command;
        }
    };
    publish_due_commands(0);
    if (!out.run_out.write(rc)) throw RuntimeError("RunControl refused by the middleware");
    log->info("run {}: lockstep, {} agents, {} steps of {} s, {}", rc.run_id, ids.size(), total, dt,
              o.rtf > 0 ? "paced to " + std::to_string(o.rtf) + "x real time"
                        : std::string("as fast as possible"));

    sim::StateHash hash;
    for (const auto& [id, s] : x0) hash_state(hash, s);
    nlohmann::json removed = nlohmann::json::array();
    std::uint64_t relays = 0;
    std::uint64_t raced = 0;  // removals while a later state was held (see below)
    std::uint64_t grants_sent = 0;
    const std::int64_t window = o.window > 0 ? o.window : default_window(ids.size());
    const std::int64_t regrant = std::max<std::int64_t>(1, window / 4);
    // Relaying is for a member that died mid-write, rare: a short threshold relayed (2 N
    // states to N readers) on most steps of a slow 60-agent run.
    const auto relay_after = std::chrono::duration<double>(std::min(2.5, o.member_timeout / 4));
    const auto member_timeout = std::chrono::duration<double>(o.member_timeout);
    const auto stall_limit = std::chrono::duration<double>(std::max(60.0, 10 * o.member_timeout));
    const auto wall0 = Clock::now();
    auto last_progress_line = wall0;
    auto last_done = wall0;     // `done` last advanced
    auto last_arrival = wall0;  // a state was last stored
    bool relayed = false;       // relayed since `done` last advanced
    std::size_t next_switch = 1;
    int exit_code = kExitOk;
    std::int64_t horizon = -1;                   // the last step granted
    std::int64_t paced = total;                  // --rtf: the last step due by now
    std::vector<msg::AgentState> last_complete;  // x_done of every member, for relaying
    for (const auto& [id, s] : x0) last_complete.push_back(s);

    const auto grant = [&](std::int64_t h) {
        publish_due_commands(h);
        msg::ClockGrant g;
        g.step = static_cast<std::uint64_t>(h);
        g.t = static_cast<double>(members.done()) * dt;  // time every member has reached
        g.run_id = rc.run_id;
        g.command_seq = seq;
        g.members = members.members();
        if (!grants->write(g)) throw RuntimeError("ClockGrant refused by the middleware");
        horizon = h;
        ++grants_sent;
    };

    while (static_cast<std::int64_t>(members.done()) < total) {
        if (o.stop()) {
            log->warn("interrupted at step {} (t = {:.2f} s)", members.done(),
                      static_cast<double>(members.done()) * dt);
            exit_code = kExitInterrupted;
            break;
        }
        const auto done = static_cast<std::int64_t>(members.done());
        // Grant a horizon `window` steps beyond the confirmed step (every window / 4 steps, so
        // that grants are rarer than states), or up to the step due by now under --rtf.
        if (o.rtf > 0) {
            const double elapsed = std::chrono::duration<double>(Clock::now() - wall0).count();
            paced = static_cast<std::int64_t>(std::floor(elapsed * o.rtf / dt));
        }
        const std::int64_t cap = std::min(total - 1, paced);
        const std::int64_t target = std::min(cap, done + window - 1);
        if (target > horizon && (target - horizon >= regrant || target == cap)) grant(target);

        // Collect states. The swarm does not wait for us (up to the horizon): poll, so that
        // a step's nine arrivals cost one wake-up here, not nine.
        std::this_thread::sleep_for(std::chrono::microseconds(o.rtf > 0 ? 500 : 1000));
        take_states();
        for (const auto& r : buf) {
            if (members.arrive(r.data)) last_arrival = Clock::now();
        }
        bool advanced = false;
        while (auto complete = members.pop_complete()) {
            for (const auto& x : *complete) hash_state(hash, x);
            last_complete = std::move(*complete);
            advanced = true;
            const auto k = static_cast<std::int64_t>(members.done());
            while (next_switch < scenario.phases.size() &&
                   std::llround(scenario.phases[next_switch].t_start / dt) <= k) {
                const auto& ph = scenario.phases[next_switch];
                log->info("phase {} ({}) at t = {:.2f} s: mu {} r {} k ({}, {}, {}) u_x {}",
                          next_switch, ph.name, ph.t_start, ph.params.mu, ph.params.r,
                          ph.params.k.x(), ph.params.k.y(), ph.params.k.z(), ph.params.u_x);
                ++next_switch;
            }
        }
        const auto now = Clock::now();
        if (advanced) {
            last_done = now;
            relayed = false;
        } else if (static_cast<std::int64_t>(members.done()) <= horizon) {
            // A member may die right after its x_k reached us but not every peer, which would
            // leave the others waiting for it forever: after a short stall, republish what we
            // hold of steps done and done + 1 (the same samples; receivers keep the first copy
            // of a (step, id)).
            if (!relayed && now - last_done > relay_after) {
                for (const auto& x : last_complete) (void)relay->write(x);
                for (const auto& x : members.held(members.done() + 1)) (void)relay->write(x);
                relayed = true;
                ++relays;
            }
            // Remove a member only when it is silent long after the others answered (a slow
            // machine slows every member; a dead one stays silent alone). Every other member
            // is then blocked at step done + 1, which needs the silent one's state, so none
            // computed it with the old membership. If nobody answers at all, give up only
            // after the stall limit.
            if ((members.any_answered() && now - last_arrival > member_timeout) ||
                now - last_done > stall_limit) {
                const double t_stall = static_cast<double>(members.done() + 1) * dt;
                if (members.any_beyond_next()) {
                    // A member holds a state of a later step: it computed step done + 1, so it
                    // had the silent member's state that never reached us. Counted, not hidden.
                    ++raced;
                    log->warn(
                        "membership change at step {} while a later state is held: that "
                        "step may have been computed with a removed member",
                        members.done() + 1);
                }
                for (std::uint32_t id : members.remove_missing()) {
                    log->warn(
                        "agent {} removed from membership at step {} (t = {:.2f} s): no "
                        "state for {:.1f} s",
                        id, members.done() + 1, t_stall,
                        std::chrono::duration<double>(now - last_done).count());
                    removed.push_back({{"id", id}, {"step", members.done() + 1}, {"t", t_stall}});
                }
                if (members.members().empty()) {
                    log->error("every agent left the run at step {} (t = {:.2f} s)",
                               members.done() + 1, t_stall);
                    exit_code = kExitFailure;
                    break;
                }
                grant(std::max(horizon, static_cast<std::int64_t>(members.done()) + 1));
                last_done = now;
                last_arrival = now;
            }
        }
        if (o.progress_interval > 0 &&
            now - last_progress_line >= std::chrono::duration<double>(o.progress_interval)) {
            const double wall = std::chrono::duration<double>(now - wall0).count();
            const auto k = members.done();
            log->info("step {} / {} (t = {:.1f} s), {} members, {:.1f}x real time", k, total,
                      static_cast<double>(k) * dt, members.members().size(),
                      static_cast<double>(k) * dt / wall);
            last_progress_line = now;
        }
    }
    const std::int64_t k = static_cast<std::int64_t>(members.done());
    const double wall = std::chrono::duration<double>(Clock::now() - wall0).count();
    const double simulated = static_cast<double>(k) * dt;
    rc.state = 1;
    if (!out.run_out.write(rc)) log->error("stop refused by the middleware");
    log->info(
        "stop published after {} steps ({:.1f} simulated s in {:.2f} wall s, {:.1f}x real "
        "time); {} removed; state hash {} over {} states",
        k, simulated, wall, wall > 0 ? simulated / wall : 0.0, removed.size(), hash.hex(),
        hash.count());
    nlohmann::json result = {{"time_mode", "lockstep"},
                             {"run_id", rc.run_id},
                             {"steps", k},
                             {"total_steps", total},
                             {"control_dt", dt},
                             {"initial_members", ids},
                             {"final_members", members.members()},
                             {"removed", removed},
                             {"stalled_steps_relayed", relays},
                             {"window", window},
                             {"grants", grants_sent},
                             {"membership_races", raced},
                             {"states", {{"count", hash.count()}, {"hash", hash.hex()}}},
                             {"secured", secured},
                             {"forged_dropped", forged},
                             {"wall_time_s", wall},
                             {"rtf_target", o.rtf},
                             {"rtf_achieved", wall > 0 ? simulated / wall : 0.0},
                             {"complete", exit_code == kExitOk && k == total}};
    write_result(o.result_file, result);
    std::this_thread::sleep_for(std::chrono::duration<double>(o.linger));
    return exit_code;
}

}  // namespace

msg::FormationCommand phase_command(const sim::Scenario& scenario, std::size_t i,
                                    std::uint64_t seq) {
    return agent::to_message(agent::phase_command(scenario, i, seq));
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
    pc.security = mw::maybe_security(o.security_dir,
                                     o.identity.empty() ? mw::kSupervisorIdentity : o.identity);
    auto participant = mw::make_participant(pc);
    auto run_out = participant->writer<msg::RunControl>();
    auto cmd_out = participant->writer<msg::FormationCommand>();
    if (o.lockstep) {
        if (!(o.rtf >= 0.0) || !(o.member_timeout > 0.0)) {
            throw ConfigError("--rtf must be >= 0 and --member-timeout > 0 s");
        }
        return run_time_master(o, scenario, *participant, {*run_out, *cmd_out});
    }
    auto states = o.wait_agents > 0 ? participant->reader<msg::AgentState>(
                                          std::string(mw::kStateTopic), "state", mw::kAllPartitions)
                                    : nullptr;

    if (states) {
        // The agents announce their initial state until the start, with `neighbours` = the
        // peers they have seen. Start once every expected agent announced and sees every other
        // one: then every pair is discovered and the first steps use the whole swarm (with
        // Fast DDS, discovery of some pairs among 20+ participants took seconds).
        Announcements announced(static_cast<std::uint32_t>(scenario.agents.count));
        std::vector<mw::Received<msg::AgentState>> buf;
        const auto t0 = std::chrono::steady_clock::now();
        while (!announced.complete(static_cast<std::size_t>(o.wait_agents)) && !o.stop()) {
            if (std::chrono::steady_clock::now() - t0 >
                std::chrono::duration<double>(o.wait_timeout)) {
                log->warn(
                    "after {} s: {} of {} agents announced, {} of them do not see every "
                    "other one; starting anyway",
                    o.wait_timeout, announced.states().size(), o.wait_agents, announced.partial());
                break;
            }
            (void)states->wait(50ms);
            buf.clear();
            states->take(buf);
            if (!o.security_dir.empty()) (void)mw::drop_forged(buf);
            for (const auto& r : buf) announced.add(r.data);
        }
        log->info("{} agents announced after {:.2f} s", announced.states().size(),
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
        if (o.stop()) {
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
