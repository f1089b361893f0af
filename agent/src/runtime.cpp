#include "swarm/agent/runtime.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "interest_link.hpp"
#include "swarm/agent/age_stats.hpp"
#include "swarm/agent/core.hpp"
#include "swarm/agent/lockstep.hpp"
#include "swarm/agent/time_source.hpp"
#include "swarm/common/env.hpp"
#include "swarm/common/error.hpp"
#include "swarm/common/file.hpp"
#include "swarm/common/log.hpp"
#include "swarm/sim/scenario.hpp"

namespace swarm::agent {

namespace {

std::shared_ptr<spdlog::logger> logger() {
    static const auto log = swarm::named_logger("agent");
    return log;
}

/// Our own samples come back through the local reader; recognise them exactly (seq and
/// position) so that only a foreign sample claiming our id counts as hostile.
class OwnEcho {
  public:
    void published(const msg::AgentState& s) noexcept { ring_[s.seq % ring_.size()] = s; }
    [[nodiscard]] bool is_echo(const msg::AgentState& s) const noexcept {
        const msg::AgentState& o = ring_[s.seq % ring_.size()];
        return o.seq == s.seq && o.id == s.id && o.position == s.position && o.t == s.t;
    }

  private:
    std::array<msg::AgentState, 256> ring_{};
};

nlohmann::json counters_json(const AgentCore& core, double t, std::int64_t steps,
                             std::uint64_t late_steps, double max_neighbour_distance,
                             const AgeStats& timing) {
    nlohmann::json links = nlohmann::json::array();
    const auto& counters = core.links().counters();
    for (std::uint32_t j = 0; j < counters.size(); ++j) {
        const LinkCounters& c = counters[j];
        nlohmann::json by = nlohmann::json::object();
        for (int r = 0; r < kRejectKinds; ++r) {
            by[std::string(reject_name(static_cast<Reject>(r)))] = c.rejected_by[r];
        }
        links.push_back({{"sender", j},
                         {"offered", c.offered},
                         {"dropped", c.dropped},
                         {"delayed", c.delayed},
                         {"used", c.used},
                         {"rejected", c.rejected},
                         {"rejected_by", by},
                         {"expired", c.expired}});
    }
    return {{"id", core.id()},
            {"t", t},
            {"steps", steps},
            {"late_steps", late_steps},
            {"unknown_sender", core.links().unknown_sender()},
            {"rejected_total", core.links().rejected_total()},
            {"peers_in_table", core.links().table().size()},
            {"max_neighbour_distance", max_neighbour_distance},
            {"links", links},
            {"timing", timing.to_json()}};  // benchmark instrumentation (age_stats.hpp)
}

/// Writes the counters file (atomically: the previous report stays if this one fails). Returns
/// the error, empty on success.
std::string write_counters(const std::string& file, const nlohmann::json& j) {
    if (file.empty()) return {};
    std::string error;
    if (!write_file_atomic(file, j.dump(1) + '\n', &error)) return error;
    return {};
}

}  // namespace

namespace {

/// What both time modes share: the scenario, the step logic, the participant and its endpoints,
/// the own publication and the periodic reports.
struct Session {
    const AgentOptions& o;
    sim::Scenario scenario;
    AgentCore core;
    std::shared_ptr<spdlog::logger> log = logger();
    std::unique_ptr<mw::Participant> participant;
    std::unique_ptr<mw::Writer<msg::AgentState>> state_out;
    std::optional<InterestLink> link;  ///< the state reader(s), beacons (interest management)
    std::unique_ptr<mw::Reader<msg::FormationCommand>> commands;
    std::unique_ptr<mw::Reader<msg::RunControl>> run;
    std::unique_ptr<mw::Writer<msg::LinkStats>> stats_out;
    std::unique_ptr<mw::Reader<msg::ClockGrant>> grants;  // lockstep only
    OwnEcho echo;
    AgeStats timing;        ///< latency / age / CPU instrumentation (realtime benchmark)
    std::uint64_t seq = 0;  ///< realtime: +1 per publication; lockstep: step + 1
    std::int64_t k = 0;     ///< next step to compute
    std::uint64_t late_steps = 0;
    std::uint64_t max_command_seq = 0;
    double max_neighbour_distance = 0.0;
    std::uint64_t counter_write_failures = 0;  ///< counters file writes that failed
    std::string last_counter_error;
    std::uint64_t rejected_reported = 0;
    double next_reject_warning = 0.0;
    double next_stats;
    std::chrono::steady_clock::time_point last_report_wall = std::chrono::steady_clock::now();
    std::string stop_reason;
    std::vector<mw::Received<msg::AgentState>> states;
    std::vector<mw::Received<msg::FormationCommand>> cmds;
    std::vector<mw::Received<msg::RunControl>> runs;

    Session(const AgentOptions& options, sim::Scenario s)
        : o(options),
          scenario(std::move(s)),
          core(scenario, o.id),
          next_stats(first_report_time(o.stats_interval, o.id, scenario.agents.count)) {
        mw::ParticipantConfig pc;
        pc.vendor = o.vendor;
        pc.domain = o.domain;
        pc.name = "agent_" + std::to_string(o.id);
        pc.network_config = o.network_config;
        pc.security = mw::maybe_security(
            o.security_dir, o.identity.empty() ? mw::agent_identity(o.id) : o.identity);
        participant = mw::make_participant(pc);
        const bool lockstep = o.time == TimeMode::kLockstep;
        const bool interest = scenario.network.interest.enabled;
        // With DDS Security the permissions bind agent i to partition agent/i (docs/security.md).
        const bool secured = pc.security.has_value();
        // Lockstep with interest management: a reader subscribed to a new peer's partition
        // must still get the states that peer wrote before the match (TRANSIENT_LOCAL).
        const std::string realtime_qos = scenario.network.state_qos == "best_effort"
                                             ? std::string("state")
                                             : "state_" + scenario.network.state_qos;
        const std::string state_qos = !lockstep  ? realtime_qos
                                      : interest ? "state_lockstep_im"
                                                 : "state_lockstep";
        // With interest management every agent writes its states into a partition of its own
        // and reads the partitions of the agents in its interest set (interest_link.hpp).
        state_out = participant->writer<msg::AgentState>(
            std::string(mw::kStateTopic), state_qos,
            interest || secured ? std::vector<std::string>{mw::agent_partition(o.id)}
                                : std::vector<std::string>{});
        link.emplace(
            scenario, o.id, *participant, "beacon",
            [this, state_qos](const std::vector<std::string>& partitions) {
                return participant->reader<msg::AgentState>(std::string(mw::kStateTopic), state_qos,
                                                            partitions);
            },
            secured);
        commands = participant->reader<msg::FormationCommand>();
        run = participant->reader<msg::RunControl>();
        stats_out = participant->writer<msg::LinkStats>();
        if (lockstep) grants = participant->reader<msg::ClockGrant>();
        log->info("agent {} of {} ({}, domain {}, {}): dt {} s, sensing radius {} m, seed {}", o.id,
                  scenario.agents.count, mw::vendor_name(o.vendor), o.domain,
                  lockstep ? "lockstep" : "realtime", core.dt(), scenario.network.sensing_radius,
                  scenario.seed);
    }

    void publish(PeerState s, std::uint64_t number) {
        s.seq = number;
        const msg::AgentState m = to_message(s);
        echo.published(m);
        (void)state_out->write(m);
    }

    void take_commands() {
        cmds.clear();
        commands->take(cmds);
        for (const auto& c : cmds) {
            max_command_seq = std::max(max_command_seq, c.data.seq);
            if (core.command(from_message(c.data))) {
                log->debug("command seq {}: phase {} from t = {} s", c.data.seq, c.data.phase,
                           c.data.t_effective);
            }
        }
    }

    /// Publishes the link statistics and writes the counters file; false if the file could not
    /// be written (a periodic report warns and the next one retries, the final one fails the
    /// run: a run whose counters are lost must not look complete).
    bool report(double t) {
        const auto& counters = core.links().counters();
        for (std::uint32_t j = 0; j < counters.size(); ++j) {
            const LinkCounters& c = counters[j];
            if (j == o.id && c.offered == 0) continue;
            msg::LinkStats m;
            m.receiver = o.id;
            m.sender = j;
            m.t = t;
            m.offered = c.offered;
            m.dropped = c.dropped;
            m.delayed = c.delayed;
            m.used = c.used;
            m.rejected = c.rejected;
            (void)stats_out->write(m);
        }
        nlohmann::json j = counters_json(core, t, k, late_steps, max_neighbour_distance, timing);
        std::uint64_t used = 0;
        for (const LinkCounters& c : core.links().counters()) used += c.used;
        j["traffic"] = link->json(t, used);
        const std::string error = write_counters(o.counters_file, j);
        if (error.empty()) return true;
        if (++counter_write_failures <= 3) log->warn("cannot write the counters: {}", error);
        last_counter_error = error;
        return false;
    }

    /// Logging and reports after step k (t = t_k) was computed.
    void after_step(const AgentStepResult& res, double t) {
        link->note_neighbours(core.neighbour_ids());
        link->publish_beacon(res.state);
        max_neighbour_distance = std::max(max_neighbour_distance, res.max_neighbour_distance);
        if (res.phase_changed) {
            const std::string name = res.phase < scenario.phases.size()
                                         ? scenario.phases[res.phase].name
                                         : std::to_string(res.phase);
            log->info("phase {} ({}) from t = {:.2f} s, {} neighbours", res.phase, name, t,
                      res.neighbours);
        }
        // Realtime: every stats_interval of simulation (= wall) time. Lockstep runs many times
        // faster than real time: every stats_interval of wall time (the counters are a
        // monitor; the final report at the end is what analyses use), so that reporting does
        // not cost a tenth of the stepping.
        if (o.time == TimeMode::kLockstep) {
            const auto now = std::chrono::steady_clock::now();
            if (now - last_report_wall >= std::chrono::duration<double>(o.stats_interval)) {
                (void)report(t);
                last_report_wall = now;
            }
        } else if (t >= next_stats) {
            (void)report(t);
            next_stats += o.stats_interval;
        }
        const std::uint64_t rejected = core.links().rejected_total();
        if (rejected > rejected_reported && t >= next_reject_warning) {
            log->warn("rejected {} peer samples since the last warning ({} in total)",
                      rejected - rejected_reported, rejected);
            rejected_reported = rejected;
            next_reject_warning = t + 5.0;
        }
    }
};

/// Runs `body` until it returns an exit code; an exception (anything a peer could cause) is
/// logged and the loop goes on, a persistent failure ends the run.
template <class Body>
int guarded_loop(Session& s, Body&& body) {
    std::uint64_t loop_errors = 0;
    while (true) {
        try {
            if (s.o.stop()) {
                s.stop_reason = "signal";
                return kExitInterrupted;
            }
            if (auto rc = body()) return *rc;
        } catch (const std::exception& e) {
            if (++loop_errors <= 3) s.log->error("step loop: {}", e.what());
            if (loop_errors > 1000) {
                s.stop_reason = "repeated errors";
                return kExitFailure;
            }
        }
    }
}

/// The run's time mode does not match ours: a clear error instead of a hang.
std::optional<int> check_time_mode(Session& s, const msg::RunControl& r) {
    const std::uint8_t ours = s.o.time == TimeMode::kLockstep ? 1 : 0;
    if (r.time_mode == ours) return std::nullopt;
    s.log->error("the supervisor runs run {} in {} mode but this agent was started with --time {}",
                 r.run_id, r.time_mode == 1 ? "lockstep" : "realtime",
                 ours == 1 ? "lockstep" : "realtime");
    s.stop_reason = "time mode mismatch";
    return kExitFailure;
}

int realtime_loop(Session& s) {
    using namespace std::chrono_literals;
    const AgentOptions& o = s.o;
    AgentCore& core = s.core;
    std::optional<RealtimeClock> clock;
    std::optional<std::uint64_t> run_id;
    bool started = false;
    const double dt = core.dt();
    const std::int64_t total = core.total_steps();
    const auto wall0 = std::chrono::steady_clock::now();
    auto last_initial = wall0 - 1s;
    const auto announce_every = announce_interval(100ms, s.scenario.agents.count);
    const auto next_seq = [&] { return ++s.seq; };

    // Distinct peers whose samples arrived (before the link model: the supervisor's start waits
    // for every agent to see every other one, whatever the loss configured).
    std::vector<bool> seen(static_cast<std::size_t>(std::max(0, s.scenario.agents.count)), false);
    std::uint32_t seen_count = 0;
    const auto take_states = [&](double now) {
        s.states.clear();
        s.link->take_states(s.states, now);
        for (const auto& r : s.states) {
            if (r.data.id == o.id && s.echo.is_echo(r.data)) continue;
            if (r.data.id < seen.size() && r.data.id != o.id && !seen[r.data.id]) {
                seen[r.data.id] = true;
                ++seen_count;
            }
            s.timing.on_sample(r.data.t, r.info.source_timestamp_ns, r.info.reception_timestamp_ns);
            const double base =
                clock ? clock->latency_base(r.data.t, r.info.reception_timestamp_ns) : now;
            (void)core.offer(from_message(r.data), base, now);
        }
    };

    return guarded_loop(s, [&]() -> std::optional<int> {
        s.runs.clear();
        s.run->take(s.runs);
        for (const auto& r : s.runs) {
            if (auto rc = check_time_mode(s, r.data)) return rc;
            if (r.data.state == 0 && !clock) {
                const auto slots = static_cast<std::uint32_t>(
                    std::max(1, std::min(o.stagger_slots, s.scenario.agents.count)));
                const double offset =
                    dt * static_cast<double>(o.id % slots) / static_cast<double>(slots);
                clock.emplace(r.data.epoch_ns, dt, offset);
                run_id = r.data.run_id;
                s.log->info("run {}: epoch received, t = {:.3f} s", r.data.run_id, clock->now());
            } else if (r.data.state == 1 && (!run_id || *run_id == r.data.run_id)) {
                s.stop_reason = "supervisor stop";
                return kExitOk;
            }
        }
        s.take_commands();

        // Waiting for the start (the epoch, and a phase in force now, so that a late joiner
        // knows where the formation is).
        const std::int64_t k_now =
            clock ? std::max<std::int64_t>(0,
                                           static_cast<std::int64_t>(std::floor(clock->now() / dt)))
                  : 0;
        const bool joining_late = k_now > static_cast<std::int64_t>(std::lround(1.0 / dt));
        const bool can_start = clock && (started || core.ready(k_now));
        if (!can_start) {
            const auto now_wall = std::chrono::steady_clock::now();
            if (std::chrono::duration<double>(now_wall - wall0).count() > o.start_timeout) {
                s.log->error("no {} from a supervisor within {} s",
                             clock ? "FormationCommand" : "RunControl", o.start_timeout);
                s.stop_reason = "no start";
                return kExitFailure;
            }
            (void)s.link->take_beacons();
            take_states(clock ? std::max(0.0, clock->now()) : 0.0);
            // Announce the initial state so the supervisor can count the agents; not when the
            // run is already under way: a late joiner's t = 0 state would be a lie (it starts
            // where the formation is now, start_at below).
            if (!o.join && !(clock && joining_late) && now_wall - last_initial >= announce_every) {
                // `neighbours` of an announcement: the peers seen so far (the supervisor starts
                // the clock once every agent sees every other one).
                PeerState x0 = core.state();
                x0.neighbours = s.link->enabled() ? s.link->start_seen() : seen_count;
                s.publish(x0, next_seq());
                s.link->publish_beacon(x0);
                last_initial = now_wall;
            }
            // Until the start, wake for the RunControl (or after 50 ms for the rest): polling
            // every 10 ms cost each waiting agent 100 wake-ups a second, which at 100 agents
            // took CPU from the discovery the start waits for (docs/benchmarks.md).
            (void)s.run->wait(50ms);
            return std::nullopt;
        }
        if (!started) {
            started = true;
            if (joining_late) {
                core.start_at(k_now);
                s.k = k_now;
                s.log->info("joining a running swarm at t = {:.2f} s (step {})", k_now * dt, k_now);
                s.publish(core.state(), next_seq());
            }
        }
        if (s.k >= total) {  // the run is over for this agent: wait for the supervisor's stop
            if (clock->now() > static_cast<double>(total) * dt + o.stop_grace) {
                s.log->error("no stop from the supervisor {} s after the end", o.stop_grace);
                s.stop_reason = "no stop";
                return kExitFailure;
            }
            take_states(clock->now());
            std::this_thread::sleep_for(20ms);
            return std::nullopt;
        }
        if (!clock->step_due(s.k)) {
            // Sleep until the step is due: one wake-up of this thread per step (polling every
            // 5 ms woke it about 4 more times per period, for nothing); the cap bounds how late
            // a stop is seen.
            clock->wait_for(s.k, 50ms);
            return std::nullopt;
        }
        const double t = static_cast<double>(s.k) * dt;
        (void)s.link->take_beacons();
        if (s.link->update(s.k, core)) {
            s.log->debug("step {}: interest set of {} agents", s.k,
                         s.link->tracker()->ids().size());
        }
        s.link->housekeeping();
        take_states(t);
        if (!core.ready(s.k) && s.k % 50 == 0)
            s.log->warn("no formation command for t = {:.2f} s", t);
        const AgentStepResult res = core.step(s.k);
        s.timing.on_step(t, clock->now(), core.links().table());
        ++s.k;
        s.publish(res.state, next_seq());
        // Late: step k (due at t_k) finished after t_{k+1}, more than one period after it was
        // due (s.k is already k + 1 here).
        if (clock->now() - clock->offset() > static_cast<double>(s.k) * dt) ++s.late_steps;
        s.after_step(res, t);
        return std::nullopt;
    });
}

/// Serialises the lockstep step logic between the main loop and the state reader's middleware
/// thread without ever blocking that thread (Reader::on_data(): the vendor may hold its locks
/// while it calls us): a notification that finds the gate taken leaves a flag, and the holder
/// runs the logic again before it leaves. So the state that completes a step is stepped on, and
/// the next state written from, the thread that received it: no wake-up of the main loop per
/// step. (The state_lockstep profile has ignore_local: our write does not come back to this
/// reader, which Cyclone would do inside the write, waiting for the running listener first.)
class StepGate {
  public:
    /// Runs `work` under the gate now, or leaves it to the current holder.
    template <class Work>
    void notify(Work&& work) {
        pending_.store(true);
        if (held_here_) return;  // nested in our own write: the holder loops
        while (pending_.load()) {
            if (!mu_.try_lock()) return;  // the holder sees pending_ after it unlocks
            held_here_ = true;
            pending_.store(false);
            if (active_) work();
            held_here_ = false;
            mu_.unlock();
        }
    }
    /// The main loop's hold of the gate (blocking; it holds no middleware lock).
    void lock() {
        mu_.lock();
        held_here_ = true;
        pending_.store(false);
    }
    /// Releases the gate, then runs `work` for what arrived meanwhile.
    template <class Work>
    void unlock(Work&& work) {
        held_here_ = false;
        mu_.unlock();
        if (pending_.load()) notify(work);
    }
    /// No more work after this returns (the reader may still call notify()).
    void close() {
        std::lock_guard<std::mutex> lock(mu_);
        active_ = false;
    }

  private:
    std::mutex mu_;
    std::atomic<bool> pending_{false};
    bool active_ = true;
    static thread_local bool held_here_;
};
thread_local bool StepGate::held_here_ = false;

/// The lockstep time mode of one agent: the grants, the inbox of states and the step logic
/// (pump) run from the main loop and from the state reader's thread, serialised by a StepGate.
class LockstepLoop {
  public:
    using Clock = std::chrono::steady_clock;

    explicit LockstepLoop(Session& s)
        : s_(s),
          o_(s.o),
          core_(s.core),
          dt_(s.core.dt()),
          total_(s.core.total_steps()),
          inbox_(s.o.id, static_cast<std::uint32_t>(s.scenario.agents.count)),
          clock_(dt_),
          wall0_(Clock::now()),
          last_progress_(wall0_),
          last_initial_(wall0_ - std::chrono::seconds(1)),
          announce_every_(
              announce_interval(std::chrono::milliseconds(50), s.scenario.agents.count)) {}
    LockstepLoop(const LockstepLoop&) = delete;
    LockstepLoop& operator=(const LockstepLoop&) = delete;
    /// The reader keeps its callback (and so the gate) after we are gone; closed, it does
    /// nothing.
    ~LockstepLoop() { gate_->close(); }

    int run() {
        using namespace std::chrono_literals;
        const auto gate = gate_;
        s_.link->on_data([gate, this] { gate->notify([this] { pump_guarded(); }); });
        s_.link->on_beacon([gate, this] { gate->notify([this] { pump_guarded(); }); });
        return guarded_loop(s_, [&]() -> std::optional<int> {
            gate_->lock();
            std::optional<int> rc;
            try {
                rc = control();
            } catch (...) {
                gate_->unlock([this] { pump_guarded(); });
                throw;
            }
            gate_->unlock([this] { pump_guarded(); });
            if (rc) return rc;
            // The gate is free while we wait: states arriving meanwhile are stepped on the
            // state reader's thread.
            (void)s_.grants->wait(s_.k == 0 ? 5ms : poll_);
            return std::nullopt;
        });
    }

  private:
    void take_states() {
        s_.states.clear();
        s_.link->take_states(s_.states, clock_.now());
        for (const auto& r : s_.states) {
            if (r.data.id == o_.id && s_.echo.is_echo(r.data)) continue;
            const auto added = inbox_.add(from_message(r.data));
            if (added != LockstepInbox::Added::kStored &&
                added != LockstepInbox::Added::kDuplicate && added != LockstepInbox::Added::kOld) {
                ++refused_;
            }
        }
    }

    /// The members whose x_k step k needs. With interest management those in the interest set
    /// of step k, judged once the beacons it is judged on are held from every member (so the
    /// set is a function of the run, not of arrival times).
    std::span<const std::uint32_t> needed_for(std::int64_t k) {
        if (!s_.link->enabled()) return grant_->members;
        (void)s_.link->update(k, core_, /*defer=*/true);
        const auto& ids = s_.link->tracker()->ids();
        needed_.clear();
        std::set_intersection(grant_->members.begin(), grant_->members.end(), ids.begin(),
                              ids.end(), std::back_inserter(needed_));
        return needed_;
    }

    /// Computes every step that can be computed now: granted, its command held, x_k of every
    /// other member held. Under the gate, on the main loop or on the state reader's thread (the
    /// last state of a step arrives there: the step runs without waking the main loop).
    void pump() {
        take_states();
        (void)s_.link->take_beacons();
        while (grant_ && s_.k < total_ && s_.k <= static_cast<std::int64_t>(grant_->step) &&
               s_.max_command_seq >= grant_->command_seq &&
               s_.link->ready_for(s_.k, grant_->members) &&
               inbox_.complete(static_cast<std::uint64_t>(s_.k), needed_for(s_.k))) {
            const double t = static_cast<double>(s_.k) * dt_;
            clock_.grant(s_.k);
            for (const PeerState& p :
                 inbox_.take(static_cast<std::uint64_t>(s_.k), needed_for(s_.k))) {
                (void)core_.offer(p, clock_.latency_base(p.t, 0), clock_.now());
            }
            const AgentStepResult res = core_.step(s_.k);
            ++s_.k;
            s_.publish(res.state, static_cast<std::uint64_t>(s_.k) + 1);
            last_progress_ = Clock::now();
            s_.after_step(res, t);
            if (s_.k == total_) {
                s_.log->info("all {} steps computed in {:.2f} s wall; {} samples refused", total_,
                             std::chrono::duration<double>(Clock::now() - wall0_).count(),
                             refused_);
            }
        }
    }

    void pump_guarded() {
        try {
            pump();
        } catch (const std::exception& e) {  // anything a peer could cause: log, go on
            if (++callback_errors_ <= 3) s_.log->error("step (state arrival): {}", e.what());
        }
    }

    /// RunControl: the start (run id) or the stop; an exit code ends the run.
    std::optional<int> take_run_control() {
        s_.runs.clear();
        s_.run->take(s_.runs);
        for (const auto& r : s_.runs) {
            if (auto rc = check_time_mode(s_, r.data)) return rc;
            if (r.data.state == 0 && !run_id_) {
                run_id_ = r.data.run_id;
                last_progress_ = Clock::now();  // the master timeout counts from here
                s_.log->info("run {}: lockstep, waiting for grants", r.data.run_id);
            } else if (r.data.state == 1 && (!run_id_ || *run_id_ == r.data.run_id)) {
                s_.stop_reason = "supervisor stop";
                return kExitOk;
            }
        }
        return std::nullopt;
    }

    /// The latest grant in force; removal from its membership ends the run (exit 1).
    std::optional<int> take_grants() {
        // Grants of a run whose RunControl has not arrived yet are kept, not dropped: the
        // master writes RunControl first, but the two topics are separate readers, and a grant
        // taken in the same pass as a RunControl still in flight would be lost (the next one
        // comes only once the swarm has moved on, which it cannot without us).
        gbuf_.clear();
        s_.grants->take(gbuf_);
        if (!run_id_) {
            gbuf_early_.insert(gbuf_early_.end(), gbuf_.begin(), gbuf_.end());
            if (gbuf_early_.size() > 16) {  // bounded whatever is published
                gbuf_early_.erase(gbuf_early_.begin(), gbuf_early_.end() - 16);
            }
            gbuf_.clear();
        } else if (!gbuf_early_.empty()) {
            gbuf_.insert(gbuf_.begin(), gbuf_early_.begin(), gbuf_early_.end());
            gbuf_early_.clear();
        }
        for (const auto& g : gbuf_) {  // in publication order: the last one is in force
            if (g.data.run_id != *run_id_) continue;
            if (grant_ && g.data.step < grant_->step) continue;  // an older copy
            if (std::find(g.data.members.begin(), g.data.members.end(), o_.id) ==
                g.data.members.end()) {
                s_.log->error("removed from the run's membership at step {} (t = {:.2f} s)", s_.k,
                              static_cast<double>(s_.k) * dt_);
                s_.stop_reason = "removed from membership";
                return kExitFailure;
            }
            if (!grant_ || g.data.step > grant_->step || g.data.members != grant_->members) {
                last_progress_ = Clock::now();
            }
            grant_ = g.data;
        }
        return std::nullopt;
    }

    /// Before the first grant: announce x_0 (with the peers seen) and wait for the master.
    std::optional<int> announce(Clock::time_point now, double idle) {
        if (now - last_initial_ >= announce_every_) {
            PeerState x0 = core_.state();
            x0.neighbours = s_.link->enabled()
                                ? s_.link->start_seen()
                                : static_cast<std::uint32_t>(inbox_.count(0));  // peers seen
            s_.publish(x0, 1);
            s_.link->publish_beacon(x0);
            last_initial_ = now;
        }
        const double limit = run_id_ ? o_.master_timeout : o_.start_timeout;
        if (idle > limit) {
            s_.log->error("no {} from a time master within {} s",
                          run_id_ ? "ClockGrant" : "RunControl", limit);
            s_.stop_reason = "no start";
            return kExitFailure;
        }
        return std::nullopt;
    }

    /// Past the horizon: only a time master that stopped granting (or stopping) ends it.
    std::optional<int> wait_for_master(double idle) {
        if (idle > (s_.k >= total_ ? o_.stop_grace : o_.master_timeout)) {
            s_.log->error("time master lost: no {} for {:.1f} s at step {} (t = {:.2f} s)",
                          s_.k >= total_ ? "stop" : "ClockGrant", idle, s_.k,
                          static_cast<double>(s_.k) * dt_);
            s_.stop_reason = "time master lost";
            return kExitFailure;
        }
        return std::nullopt;
    }

    /// Step k is granted but its command or some member's x_k is missing. Every x_k is on its
    /// way (reliable; the time master relays what it holds after a stall) or its member is dead
    /// and the master removes it, so waiting is right; only a time master that stopped
    /// answering ends it. (Members do not relay: each stall then cost N^2 sends, and under load
    /// a 60-agent swarm fed on its own relay storms.)
    std::optional<int> wait_blocked_step(double idle) {
        const bool commands_held = s_.max_command_seq >= grant_->command_seq;
        // (Interest management: the set is judged only once its beacons are all held.)
        const bool beacons_held = s_.link->ready_for(s_.k, grant_->members);
        const auto missing =
            beacons_held ? inbox_.missing(static_cast<std::uint64_t>(s_.k), needed_for(s_.k))
                         : s_.link->tracker()->missing(
                               s_.link->tracker()->rule().timing.beacon_step_for(s_.k));
        if (idle > o_.master_timeout) {
            if (!commands_held || missing.empty()) {
                s_.log->error(
                    "time master lost: FormationCommand {} of step {} not received for {:.1f} s",
                    grant_->command_seq, s_.k, idle);
            } else {
                s_.log->error(
                    "time master lost: step {} waits {:.1f} s for the {} of {} member(s) "
                    "(first: agent {})",
                    s_.k, idle, beacons_held ? "state" : "beacon", missing.size(), missing.front());
            }
            s_.stop_reason = "time master lost";
            return kExitFailure;
        }
        if (reported_at_ != s_.k) {
            std::string ids;
            for (std::size_t i = 0; i < missing.size() && i < 8; ++i) {
                ids += (i ? ", " : "") + std::to_string(missing[i]);
            }
            s_.log->warn(
                "step {} blocked for {:.1f} s: {}{}", s_.k, idle,
                commands_held
                    ? std::string()
                    : "FormationCommand " + std::to_string(grant_->command_seq) + " not received; ",
                missing.empty() ? std::string("every state held")
                                : std::string("waiting for the ") +
                                      (beacons_held ? "state" : "beacon") + " of agent(s) " + ids);
            reported_at_ = s_.k;
        }
        return std::nullopt;
    }

    /// The main loop's pass: control topics, the start, the horizon, stalls; under the gate.
    std::optional<int> control() {
        s_.link->housekeeping();
        if (auto rc = take_run_control()) return rc;
        s_.take_commands();
        if (auto rc = take_grants()) return rc;
        pump();  // a grant or a command may have unblocked a step
        const auto now = Clock::now();
        const double idle = std::chrono::duration<double>(now - last_progress_).count();
        if (s_.k == 0 && !grant_) return announce(now, idle);  // until the first grant
        if (!grant_ || s_.k > static_cast<std::int64_t>(grant_->step)) {
            return wait_for_master(idle);
        }
        if (idle > 2.0) return wait_blocked_step(idle);
        return std::nullopt;
    }

    Session& s_;
    const AgentOptions& o_;
    AgentCore& core_;
    const double dt_;
    const std::int64_t total_;
    LockstepInbox inbox_;
    LockstepClock clock_;
    std::optional<std::uint64_t> run_id_;
    std::optional<msg::ClockGrant> grant_;  ///< the latest grant: horizon, members, command_seq
    std::vector<mw::Received<msg::ClockGrant>> gbuf_;
    std::vector<mw::Received<msg::ClockGrant>> gbuf_early_;  ///< taken before the RunControl
    std::vector<std::uint32_t> needed_;                      ///< needed_for's result
    const Clock::time_point wall0_;
    Clock::time_point last_progress_;  ///< last grant or step that moved the run on
    Clock::time_point last_initial_;   ///< last announcement of x_0
    const std::chrono::milliseconds announce_every_;
    std::int64_t reported_at_ = -1;  ///< the step whose blocking was last logged
    std::uint64_t refused_ = 0;
    std::uint64_t callback_errors_ = 0;
    const std::shared_ptr<StepGate> gate_ = std::make_shared<StepGate>();
    /// The main loop's wait for a grant once stepping. States are stepped on the reader's
    /// thread and a grant ends the wait, so the timeout only bounds how late a command that
    /// arrives after its grant is seen. 2 ms woke 9 agents 4500 times a second, contending
    /// with the reader threads: 20 ms is 8 % faster over Cyclone (issue 15, docs/benchmarks.md).
    /// SWARM_LOCKSTEP_POLL_MS overrides it (comparison runs).
    const std::chrono::milliseconds poll_{[] {
        const std::optional<double> ms = env_number("SWARM_LOCKSTEP_POLL_MS", 1, 1000);
        return ms ? static_cast<int>(std::lround(*ms)) : 20;
    }()};
};

int lockstep_loop(Session& s) {
    LockstepLoop loop(s);
    return loop.run();
}

}  // namespace

int run_agent(const AgentOptions& o) {
    std::vector<std::string> overrides = o.overrides;
    if (o.duration) overrides.push_back("time.duration=" + std::to_string(*o.duration));
    if (o.seed) overrides.push_back("seed=" + std::to_string(*o.seed));
    Session s(o, sim::load_scenario(o.scenario, overrides));
    int exit_code = o.time == TimeMode::kLockstep ? lockstep_loop(s) : realtime_loop(s);

    const double t_end = static_cast<double>(s.k) * s.core.dt();
    if (!s.report(t_end)) {
        s.log->error("the final counters could not be written to {}: {}", o.counters_file,
                     s.last_counter_error);
        if (exit_code == kExitOk) exit_code = kExitFailure;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // reliable LinkStats delivery
    s.log->info("stopped ({}) at t = {:.2f} s after {} steps, {} late; rejected {} samples",
                s.stop_reason, t_end, s.k, s.late_steps, s.core.links().rejected_total());
    return exit_code;
}

}  // namespace swarm::agent
