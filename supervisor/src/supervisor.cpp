#include "swarm/supervisor/supervisor.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <type_traits>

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

/// Waits up to `timeout_s` for every matched reader of the run topic to acknowledge what was
/// written (the stop). Under real UDP loss the stop and its repairs can be lost several times;
/// at 30 % loss a fixed 1 s linger left a Fast DDS agent without its stop (seen once in
/// netloss.sweep; about 1.6 % per agent expected with 100 ms heartbeats). A reader that left
/// (an agent that already stopped) no longer counts;
/// one that died without leaving (SIGKILL) holds the wait until its lease ends or the timeout.
void await_stop_acks(mw::Writer<msg::RunControl>& run_out, double timeout_s) {
    if (!(timeout_s > 0)) return;
    const auto t0 = std::chrono::steady_clock::now();
    const bool acked = run_out.wait_for_acks(
        std::chrono::milliseconds(static_cast<std::int64_t>(std::llround(timeout_s * 1000.0))));
    const double waited =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (acked) {
        logger()->info("stop acknowledged by every matched reader in {:.3f} s", waited);
    } else {
        logger()->warn("stop not acknowledged by every reader within {:.1f} s ({} matched)",
                       timeout_s, run_out.matched());
    }
}

/// The lockstep time master (time_master.hpp): announcements -> members -> grants while the
/// states arrive, the stall policy (decide_stall) when they do not -> stop and result.
class TimeMaster {
  public:
    using Clock = std::chrono::steady_clock;

    TimeMaster(const SupervisorOptions& o, const sim::Scenario& scenario,
               mw::Participant& participant, Endpoints out)
        : o_(o),
          scenario_(scenario),
          out_(out),
          dt_(1.0 / scenario.network.state_rate_hz),
          total_(std::llround(scenario.time.duration / dt_)),
          lead_steps_(static_cast<std::int64_t>(std::llround(o.lead / dt_))),
          secured_(o.security_dir.size() > 0),
          stall_policy_(StallPolicy::for_member_timeout(o.member_timeout)),
          // Every agent's states, whatever partition they are in (interest management).
          states_(participant.reader<msg::AgentState>(std::string(mw::kStateTopic),
                                                      "state_lockstep", mw::kAllPartitions)),
          grants_(participant.writer<msg::ClockGrant>()),
          relay_(open_relay(participant)) {}

    /// Runs the whole lockstep run; the exit code.
    int run() {
        if (!wait_for_members()) return exit_code_;
        start_run();
        while (static_cast<std::int64_t>(done()) < total_) {
            if (!step()) break;
        }
        return finish();
    }

  private:
    static double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

    [[nodiscard]] std::uint64_t done() const { return members_->done(); }

    /// Relays x_k of every member when a step stalls (see step()); with interest management
    /// into every agent's partition, so that each relayed state reaches the agents reading its
    /// sender. DDS Security binds agent i to partition agent/i (docs/security.md): the relay
    /// writes into every agent's partition, and a state whose writer may not speak for its id
    /// is dropped.
    std::unique_ptr<mw::Writer<msg::AgentState>> open_relay(mw::Participant& participant) const {
        std::vector<std::string> relay_partitions;
        if (scenario_.network.interest.enabled || secured_) {
            for (int i = 0; i < scenario_.agents.count; ++i) {
                relay_partitions.push_back(mw::agent_partition(static_cast<std::uint32_t>(i)));
            }
        }
        return participant.writer<msg::AgentState>(
            std::string(mw::kStateTopic),
            scenario_.network.interest.enabled ? "state_lockstep_im" : "state_lockstep",
            relay_partitions);
    }

    void take_states() {
        buf_.clear();
        states_->take(buf_);
        if (secured_) forged_ += mw::drop_forged(buf_);
    }

    /// Membership: every agent that announced its x_0. Start once each member holds every
    /// other member's x_0 (its announcement's `neighbours`), so the state topic is fully
    /// matched. False (exit_code_ set) if interrupted or nobody announced.
    bool wait_for_members() {
        using namespace std::chrono_literals;
        const int expected = o_.wait_agents > 0 ? o_.wait_agents : scenario_.agents.count;
        Announcements announced(static_cast<std::uint32_t>(scenario_.agents.count));
        const auto t_wait = Clock::now();
        while (!announced.complete(static_cast<std::size_t>(expected))) {
            if (o_.stop()) {
                exit_code_ = kExitInterrupted;
                return false;
            }
            if (Clock::now() - t_wait > std::chrono::duration<double>(o_.wait_timeout)) {
                logger()->warn(
                    "after {} s: {} of {} agents announced, {} of them do not see every other "
                    "one (non-deterministic start); starting anyway",
                    o_.wait_timeout, announced.states().size(), expected, announced.partial());
                break;
            }
            (void)states_->wait(20ms);
            take_states();
            for (const auto& r : buf_) announced.add(r.data);
        }
        x0_ = announced.states();
        if (x0_.empty()) {
            logger()->error("no agent announced itself within {} s: nothing to run",
                            o_.wait_timeout);
            exit_code_ = kExitFailure;
            return false;
        }
        for (const auto& [id, s] : x0_) ids_.push_back(id);
        members_.emplace(ids_, kMaxWindow + 4);  // a member is at most `window` steps ahead
        logger()->info("lockstep: {} members after {:.2f} s", ids_.size(),
                       seconds(Clock::now() - t_wait));
        return true;
    }

    /// Publishes the command of every phase due by step k (`lead` ahead of its start).
    void publish_due_commands(std::int64_t k) {
        while (next_command_ < scenario_.phases.size()) {
            const auto start = std::llround(scenario_.phases[next_command_].t_start / dt_);
            if (next_command_ > 0 && start - lead_steps_ > k) break;
            if (!out_.cmd_out.write(phase_command(scenario_, next_command_, ++seq_))) {
                throw RuntimeError("command of phase " + std::to_string(next_command_) +
                                   " refused by the middleware");
            }
            ++next_command_;
        }
    }

    /// The first commands and RunControl{running, lockstep}; the stepping state from x_0.
    void start_run() {
        rc_.epoch_ns = realtime_ns();
        rc_.run_id = static_cast<std::uint64_t>(rc_.epoch_ns) ^ (scenario_.seed << 1);
        rc_.duration = scenario_.time.duration;
        rc_.state = 0;
        rc_.time_mode = 1;
        publish_due_commands(0);
        if (!out_.run_out.write(rc_)) throw RuntimeError("RunControl refused by the middleware");
        logger()->info("run {}: lockstep, {} agents, {} steps of {} s, {}", rc_.run_id, ids_.size(),
                       total_, dt_,
                       o_.rtf > 0 ? "paced to " + std::to_string(o_.rtf) + "x real time"
                                  : std::string("as fast as possible"));
        for (const auto& [id, s] : x0_) hash_state(hash_, s);
        window_ = o_.window > 0 ? o_.window : default_window(ids_.size());
        regrant_ = std::max<std::int64_t>(1, window_ / 4);
        wall0_ = Clock::now();
        last_progress_line_ = wall0_;
        last_done_ = wall0_;
        last_arrival_ = wall0_;
        paced_ = total_;
        for (const auto& [id, s] : x0_) last_complete_.push_back(s);
    }

    void grant(std::int64_t h) {
        publish_due_commands(h);
        msg::ClockGrant g;
        g.step = static_cast<std::uint64_t>(h);
        g.t = static_cast<double>(done()) * dt_;  // time every member has reached
        g.run_id = rc_.run_id;
        g.command_seq = seq_;
        g.members = members_->members();
        if (!grants_->write(g)) throw RuntimeError("ClockGrant refused by the middleware");
        horizon_ = h;
        ++grants_sent_;
    }

    /// Grant a horizon `window` steps beyond the confirmed step (every window / 4 steps, so
    /// that grants are rarer than states), or up to the step due by now under --rtf.
    void grant_due() {
        if (o_.rtf > 0) {
            paced_ = static_cast<std::int64_t>(
                std::floor(seconds(Clock::now() - wall0_) * o_.rtf / dt_));
        }
        const std::int64_t cap = std::min(total_ - 1, paced_);
        const std::int64_t target = std::min(cap, static_cast<std::int64_t>(done()) + window_ - 1);
        if (target > horizon_ && (target - horizon_ >= regrant_ || target == cap)) grant(target);
    }

    /// Collect states. The swarm does not wait for us (up to the horizon): poll, so that a
    /// step's nine arrivals cost one wake-up here, not nine.
    void collect() {
        std::this_thread::sleep_for(std::chrono::microseconds(o_.rtf > 0 ? 500 : 1000));
        take_states();
        for (const auto& r : buf_) {
            if (members_->arrive(r.data)) last_arrival_ = Clock::now();
        }
    }

    /// Confirms every step whose states are all held (hash, phase log lines); true if any.
    bool confirm_complete_steps() {
        bool advanced = false;
        while (auto complete = members_->pop_complete()) {
            for (const auto& x : *complete) hash_state(hash_, x);
            last_complete_ = std::move(*complete);
            advanced = true;
            const auto k = static_cast<std::int64_t>(done());
            while (next_switch_ < scenario_.phases.size() &&
                   std::llround(scenario_.phases[next_switch_].t_start / dt_) <= k) {
                const auto& ph = scenario_.phases[next_switch_];
                logger()->info("phase {} ({}) at t = {:.2f} s: mu {} r {} k ({}, {}, {}) u_x {}",
                               next_switch_, ph.name, ph.t_start, ph.params.mu, ph.params.r,
                               ph.params.k.x(), ph.params.k.y(), ph.params.k.z(), ph.params.u_x);
                ++next_switch_;
            }
        }
        return advanced;
    }

    /// A member may die right after its x_k reached us but not every peer, which would leave
    /// the others waiting for it forever: republish what we hold of steps done and done + 1
    /// (the same samples; receivers keep the first copy of a (step, id)).
    void relay_held() {
        for (const auto& x : last_complete_) (void)relay_->write(x);
        for (const auto& x : members_->held(done() + 1)) (void)relay_->write(x);
        relayed_ = true;
        ++relays_;
    }

    /// Removes the members whose x_{done+1} is missing. Every other member is then blocked at
    /// step done + 1, which needs the silent one's state, so none computed it with the old
    /// membership.
    void remove_silent(Clock::time_point now) {
        const double t_stall = static_cast<double>(done() + 1) * dt_;
        if (members_->any_beyond_next()) {
            // A member holds a state of a later step: it computed step done + 1, so it had the
            // silent member's state that never reached us. Counted, not hidden.
            ++raced_;
            logger()->warn(
                "membership change at step {} while a later state is held: that step may have "
                "been computed with a removed member",
                done() + 1);
        }
        for (std::uint32_t id : members_->remove_missing()) {
            logger()->warn(
                "agent {} removed from membership at step {} (t = {:.2f} s): no state for "
                "{:.1f} s",
                id, done() + 1, t_stall, seconds(now - last_done_));
            removed_.push_back({{"id", id}, {"step", done() + 1}, {"t", t_stall}});
        }
    }

    /// Applies decide_stall to a step that did not complete; false if the run must end.
    bool handle_stall(Clock::time_point now) {
        StallInput in;
        in.blocked = static_cast<std::int64_t>(done()) <= horizon_;
        in.since_done_s = seconds(now - last_done_);
        in.since_arrival_s = seconds(now - last_arrival_);
        in.relayed = relayed_;
        in.any_answered = members_->any_answered();
        const StallDecision d = decide_stall(stall_policy_, in);
        if (d.relay) relay_held();
        if (d.action == StallAction::kWait) return true;
        remove_silent(now);
        if (d.action == StallAction::kAbort) {
            logger()->error("every agent left the run at step {} (t = {:.2f} s)", done() + 1,
                            static_cast<double>(done() + 1) * dt_);
            exit_code_ = kExitFailure;
            return false;
        }
        grant(std::max(horizon_, static_cast<std::int64_t>(done()) + 1));
        last_done_ = now;
        last_arrival_ = now;
        return true;
    }

    void progress_line(Clock::time_point now) {
        if (o_.progress_interval <= 0 ||
            now - last_progress_line_ < std::chrono::duration<double>(o_.progress_interval)) {
            return;
        }
        const double wall = seconds(now - wall0_);
        const auto k = done();
        logger()->info("step {} / {} (t = {:.1f} s), {} members, {:.1f}x real time", k, total_,
                       static_cast<double>(k) * dt_, members_->members().size(),
                       static_cast<double>(k) * dt_ / wall);
        last_progress_line_ = now;
    }

    /// One pass: grant, collect, confirm, or apply the stall policy; false if the run ends.
    bool step() {
        if (o_.stop()) {
            logger()->warn("interrupted at step {} (t = {:.2f} s)", done(),
                           static_cast<double>(done()) * dt_);
            exit_code_ = kExitInterrupted;
            return false;
        }
        grant_due();
        collect();
        const bool advanced = confirm_complete_steps();
        const auto now = Clock::now();
        if (advanced) {
            last_done_ = now;
            relayed_ = false;
        } else if (!handle_stall(now)) {
            return false;
        }
        progress_line(now);
        return true;
    }

    /// RunControl{stop}, the result file, the linger; the exit code.
    int finish() {
        const std::int64_t k = static_cast<std::int64_t>(done());
        const double wall = seconds(Clock::now() - wall0_);
        const double simulated = static_cast<double>(k) * dt_;
        rc_.state = 1;
        if (!out_.run_out.write(rc_)) logger()->error("stop refused by the middleware");
        logger()->info(
            "stop published after {} steps ({:.1f} simulated s in {:.2f} wall s, {:.1f}x real "
            "time); {} removed; state hash {} over {} states",
            k, simulated, wall, wall > 0 ? simulated / wall : 0.0, removed_.size(), hash_.hex(),
            hash_.count());
        nlohmann::json result = {{"time_mode", "lockstep"},
                                 {"run_id", rc_.run_id},
                                 {"steps", k},
                                 {"total_steps", total_},
                                 {"control_dt", dt_},
                                 {"initial_members", ids_},
                                 {"final_members", members_->members()},
                                 {"removed", removed_},
                                 {"stalled_steps_relayed", relays_},
                                 {"window", window_},
                                 {"grants", grants_sent_},
                                 {"membership_races", raced_},
                                 {"states", {{"count", hash_.count()}, {"hash", hash_.hex()}}},
                                 {"secured", secured_},
                                 {"forged_dropped", forged_},
                                 {"wall_time_s", wall},
                                 {"rtf_target", o_.rtf},
                                 {"rtf_achieved", wall > 0 ? simulated / wall : 0.0},
                                 {"complete", exit_code_ == kExitOk && k == total_}};
        write_result(o_.result_file, result);
        await_stop_acks(out_.run_out, o_.stop_ack_timeout);
        std::this_thread::sleep_for(std::chrono::duration<double>(o_.linger));
        return exit_code_;
    }

    const SupervisorOptions& o_;
    const sim::Scenario& scenario_;
    Endpoints out_;
    const double dt_;
    const std::int64_t total_;
    const std::int64_t lead_steps_;
    const bool secured_;
    const StallPolicy stall_policy_;
    std::unique_ptr<mw::Reader<msg::AgentState>> states_;
    std::unique_ptr<mw::Writer<msg::ClockGrant>> grants_;
    std::unique_ptr<mw::Writer<msg::AgentState>> relay_;
    std::vector<mw::Received<msg::AgentState>> buf_;

    std::map<std::uint32_t, msg::AgentState> x0_;  ///< the announcements, by id
    std::vector<std::uint32_t> ids_;               ///< the initial members
    std::optional<Membership> members_;
    msg::RunControl rc_;
    std::uint64_t seq_ = 0;         ///< the last command's sequence number
    std::size_t next_command_ = 0;  ///< phases whose command is published
    std::size_t next_switch_ = 1;   ///< phases whose switch was logged
    std::int64_t window_ = 1;
    std::int64_t regrant_ = 1;
    std::int64_t horizon_ = -1;                   ///< the last step granted
    std::int64_t paced_ = 0;                      ///< --rtf: the last step due by now
    std::vector<msg::AgentState> last_complete_;  ///< x_done of every member, for relaying
    sim::StateHash hash_;
    nlohmann::json removed_ = nlohmann::json::array();
    std::uint64_t forged_ = 0;
    std::uint64_t relays_ = 0;
    std::uint64_t raced_ = 0;  ///< removals while a later state was held (see remove_silent)
    std::uint64_t grants_sent_ = 0;
    Clock::time_point wall0_{};
    Clock::time_point last_progress_line_{};
    Clock::time_point last_done_{};     ///< `done` last advanced
    Clock::time_point last_arrival_{};  ///< a state was last stored
    bool relayed_ = false;              ///< relayed since `done` last advanced
    int exit_code_ = kExitOk;
};

}  // namespace

msg::FormationCommand phase_command(const sim::Scenario& scenario, std::size_t i,
                                    std::uint64_t seq) {
    return agent::to_message(agent::phase_command(scenario, i, seq));
}

std::string to_json(const ResumeState& s) {
    const nlohmann::json j = {{"format", "swarm-supervisor-state"},
                              {"version", 1},
                              {"run_id", s.run_id},
                              {"epoch_ns", s.epoch_ns},
                              {"duration", s.duration},
                              {"seed", s.seed},
                              {"phases", s.phases},
                              {"commands_sent", s.commands_sent},
                              {"seq", s.seq},
                              {"restarts", s.restarts}};
    return j.dump(1) + '\n';
}

ResumeState parse_resume_state(const std::string& text, const std::string& file) {
    const auto bad = [&](const std::string& what) {
        return ConfigError("--resume " + file + ": " + what);
    };
    const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object()) throw bad("not a JSON object");
    if (j.value("format", std::string()) != "swarm-supervisor-state" ||
        j.value("version", 0) != 1) {
        throw bad("not a supervisor state file (format swarm-supervisor-state, version 1)");
    }
    ResumeState s;
    const auto field = [&](const char* name, auto& out,
                           bool (nlohmann::json::*is)() const noexcept) {
        if (!j.contains(name) || !(j[name].*is)()) {
            throw bad(std::string("field '") + name + "' missing or of the wrong type");
        }
        out = j[name].get<std::remove_reference_t<decltype(out)>>();
    };
    field("run_id", s.run_id, &nlohmann::json::is_number_unsigned);
    field("epoch_ns", s.epoch_ns, &nlohmann::json::is_number_integer);
    field("duration", s.duration, &nlohmann::json::is_number);
    field("seed", s.seed, &nlohmann::json::is_number_unsigned);
    field("phases", s.phases, &nlohmann::json::is_number_unsigned);
    field("commands_sent", s.commands_sent, &nlohmann::json::is_number_unsigned);
    field("seq", s.seq, &nlohmann::json::is_number_unsigned);
    field("restarts", s.restarts, &nlohmann::json::is_number_integer);
    if (s.epoch_ns <= 0 || !std::isfinite(s.duration) || s.commands_sent > s.phases ||
        s.restarts < 0) {
        throw bad("values out of range (epoch_ns > 0, commands_sent <= phases, restarts >= 0)");
    }
    return s;
}

ResumeState load_resume_state(const std::string& file, const sim::Scenario& scenario) {
    const ResumeState s = parse_resume_state(read_config_file(file, "--resume file"), file);
    const auto differs = [&](const std::string& what, const std::string& saved,
                             const std::string& now) {
        return ConfigError("--resume " + file + ": " + what + " " + saved +
                           " differs from the scenario's " + now + " (another run)");
    };
    if (std::abs(s.duration - scenario.time.duration) > 1e-9) {
        throw differs("duration", std::to_string(s.duration),
                      std::to_string(scenario.time.duration));
    }
    if (s.seed != scenario.seed) {
        throw differs("seed", std::to_string(s.seed), std::to_string(scenario.seed));
    }
    if (s.phases != scenario.phases.size()) {
        throw differs("phases", std::to_string(s.phases), std::to_string(scenario.phases.size()));
    }
    return s;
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
    if (o.lockstep && !o.resume_file.empty()) {
        // The time master's state is the membership and the states of the step in progress,
        // held in memory and on VOLATILE topics: a new master cannot continue it
        // (docs/robustness.md).
        throw ConfigError("--resume is for --time realtime: a lockstep time master cannot resume");
    }
    std::optional<ResumeState> resumed;
    if (!o.resume_file.empty()) resumed = load_resume_state(o.resume_file, scenario);
    const std::string state_file = o.state_file.empty() ? o.resume_file : o.state_file;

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
        TimeMaster master(o, scenario, *participant, {*run_out, *cmd_out});
        return master.run();
    }
    auto states = o.wait_agents > 0 && !resumed
                      ? participant->reader<msg::AgentState>(std::string(mw::kStateTopic), "state",
                                                             mw::kAllPartitions)
                      : nullptr;

    if (states) {
        // The agents announce their initial state until the start, with `neighbours` = the
        // peers they have seen. Start once every expected agent announced and sees every other
        // one: then every pair is discovered and the first steps use the whole swarm (with
        // Fast DDS, discovery of some pairs among 20+ participants took seconds).
        Announcements announced(static_cast<std::uint32_t>(scenario.agents.count));
        std::vector<mw::Received<msg::AgentState>> buf;
        const auto t0 = std::chrono::steady_clock::now();
        auto next_progress = t0 + 5s;
        while (!announced.complete(static_cast<std::size_t>(o.wait_agents)) && !o.stop()) {
            if (const auto now = std::chrono::steady_clock::now(); now >= next_progress) {
                // Discovery progress (docs/benchmarks.md measures the start time vs N from it).
                log->info(
                    "after {:.0f} s: {} of {} agents announced, {} of them do not see every "
                    "other one yet",
                    std::chrono::duration<double>(now - t0).count(), announced.states().size(),
                    o.wait_agents, announced.partial());
                next_progress += 5s;
            }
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

    // Resumed: the saved epoch and run id, so the agents (which keep their first epoch and
    // stop only for their run's id) take the republished commands and the stop.
    const std::int64_t epoch = resumed
                                   ? resumed->epoch_ns
                                   : realtime_ns() + static_cast<std::int64_t>(o.start_delay * 1e9);
    const auto sim_now = [&] { return static_cast<double>(realtime_ns() - epoch) * 1e-9; };
    msg::RunControl rc;
    rc.run_id =
        resumed ? resumed->run_id : static_cast<std::uint64_t>(epoch) ^ (scenario.seed << 1);
    rc.epoch_ns = epoch;
    rc.duration = scenario.time.duration;
    rc.state = 0;

    std::uint64_t seq = 0;
    std::size_t next_command = 0;  // phases whose command is published
    std::size_t next_switch = 0;   // phases whose switch was logged
    ResumeState saved = resumed.value_or(ResumeState{});
    saved.run_id = rc.run_id;
    saved.epoch_ns = epoch;
    saved.duration = scenario.time.duration;
    saved.seed = scenario.seed;
    saved.phases = scenario.phases.size();
    if (resumed) ++saved.restarts;
    const auto save = [&] {
        if (state_file.empty()) return;
        saved.commands_sent = next_command;
        saved.seq = seq;
        std::string err;
        if (!write_file_atomic(state_file, to_json(saved), &err)) {
            throw RuntimeError("--state " + state_file + ": cannot be written: " + err);
        }
    };
    // Phase i's command always has seq i + 1, so a resumed supervisor republishes the same
    // commands (the agents ignore a sequence number they hold) and continues the schedule.
    const auto publish_due_commands = [&](double t) {
        const std::size_t before = next_command;
        while (next_command < scenario.phases.size() &&
               (next_command == 0 || scenario.phases[next_command].t_start - o.lead <= t) &&
               scenario.phases[next_command].t_start < scenario.time.duration) {
            if (!cmd_out->write(phase_command(scenario, next_command, ++seq))) {
                log->warn("command of phase {} refused by the middleware", next_command);
            }
            ++next_command;
        }
        if (next_command != before) save();
    };
    save();
    publish_due_commands(sim_now());
    if (!run_out->write(rc)) throw RuntimeError("RunControl refused by the middleware");
    if (resumed) {
        // The phases that began before the restart were logged by the supervisor that died.
        const double t = sim_now();
        while (next_switch < next_command && scenario.phases[next_switch].t_start <= t) {
            ++next_switch;
        }
        log->info(
            "run {}: resumed (restart {}) at t = {:.2f} s from {}: {} of {} phase commands "
            "republished ({})",
            rc.run_id, saved.restarts, t, o.resume_file, next_command, scenario.phases.size(),
            mw::vendor_name(o.vendor));
    } else {
        log->info("run {}: {} agents, {} phases, {} s; epoch in {:.2f} s ({})", rc.run_id,
                  scenario.agents.count, scenario.phases.size(), scenario.time.duration,
                  o.start_delay, mw::vendor_name(o.vendor));
    }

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
    await_stop_acks(*run_out, o.stop_ack_timeout);
    std::this_thread::sleep_for(std::chrono::duration<double>(o.linger));
    return exit_code;
}

}  // namespace swarm::supervisor
