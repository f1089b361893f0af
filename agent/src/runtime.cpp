#include "swarm/agent/runtime.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>

#include "swarm/agent/age_stats.hpp"
#include "swarm/agent/core.hpp"
#include "swarm/agent/time_source.hpp"
#include "swarm/app/command.hpp"
#include "swarm/common/error.hpp"
#include "swarm/sim/scenario.hpp"

namespace swarm::agent {

namespace {

std::shared_ptr<spdlog::logger> logger() {
    static auto log = [] {
        auto l = spdlog::get("agent");
        if (!l) l = spdlog::stderr_color_mt("agent");
        return l;
    }();
    return log;
}

Eigen::Vector3d vec(const msg::Vec3& v) { return {v[0], v[1], v[2]}; }
msg::Vec3 arr(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

PhaseCommand from_message(const msg::FormationCommand& m) {
    PhaseCommand c;
    c.seq = m.seq;
    c.phase = m.phase;
    c.t_effective = m.t_effective;
    c.params.mu = m.mu;
    c.params.r = m.r;
    c.params.c_r = m.c_r;
    c.params.l_r = m.l_r;
    c.params.c_h = m.c_h;
    c.params.c_e = m.c_e;
    c.params.l_e = m.l_e;
    c.params.k = vec(m.k);
    c.params.u_x = m.u_x;
    return c;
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

void write_counters(const std::string& file, const nlohmann::json& j) {
    if (file.empty()) return;
    const std::string tmp = file + ".tmp";
    {
        std::ofstream out(tmp);
        if (!out) return;
        out << j.dump(1) << '\n';
    }
    std::rename(tmp.c_str(), file.c_str());  // readers never see a partial file
}

}  // namespace

PeerState from_message(const msg::AgentState& m) noexcept {
    PeerState s;
    s.id = m.id;
    s.seq = m.seq;
    s.step = m.step;
    s.t = m.t;
    s.position = vec(m.position);
    s.velocity = vec(m.velocity);
    s.euler = vec(m.euler);
    s.body_rates = vec(m.body_rates);
    s.phase = m.phase;
    s.neighbours = m.neighbours;
    return s;
}

msg::AgentState to_message(const PeerState& s) noexcept {
    msg::AgentState m;
    m.id = s.id;
    m.seq = s.seq;
    m.step = s.step;
    m.t = s.t;
    m.position = arr(s.position);
    m.velocity = arr(s.velocity);
    m.euler = arr(s.euler);
    m.body_rates = arr(s.body_rates);
    m.phase = s.phase;
    m.neighbours = s.neighbours;
    return m;
}

int run_agent(const AgentOptions& o) {
    using namespace std::chrono_literals;
    std::vector<std::string> overrides = o.overrides;
    if (o.duration) overrides.push_back("time.duration=" + std::to_string(*o.duration));
    if (o.seed) overrides.push_back("seed=" + std::to_string(*o.seed));
    const sim::Scenario scenario = sim::load_scenario(o.scenario, overrides);
    AgentCore core(scenario, o.id);
    auto log = logger();

    mw::ParticipantConfig pc;
    pc.vendor = o.vendor;
    pc.domain = o.domain;
    pc.name = "agent_" + std::to_string(o.id);
    pc.network_config = o.network_config;
    auto participant = mw::make_participant(pc);
    auto state_out = participant->state_writer(std::string(mw::kStateTopic), "state");
    auto state_in = participant->state_reader(std::string(mw::kStateTopic), "state");
    auto commands = participant->command_reader(std::string(mw::kCommandTopic), "command");
    auto run = participant->run_reader(std::string(mw::kRunTopic), "run");
    auto stats_out = participant->stats_writer(std::string(mw::kLinkStatsTopic), "stats");
    log->info("agent {} of {} ({}, domain {}): dt {} s, sensing radius {} m, seed {}", o.id,
              scenario.agents.count, mw::vendor_name(o.vendor), o.domain, core.dt(),
              scenario.network.sensing_radius, scenario.seed);

    std::vector<mw::Received<msg::AgentState>> states;
    std::vector<mw::Received<msg::FormationCommand>> cmds;
    std::vector<mw::Received<msg::RunControl>> runs;
    std::optional<RealtimeClock> clock;
    std::optional<std::uint64_t> run_id;
    OwnEcho echo;
    AgeStats timing;  // latency / age / CPU instrumentation for the benchmark
    std::uint64_t seq = 0;
    std::int64_t k = 0;
    bool started = false;
    std::uint64_t late_steps = 0;
    double max_neighbour_distance = 0.0;
    std::uint64_t rejected_reported = 0;
    const double dt = core.dt();
    const std::int64_t total = core.total_steps();
    const auto wall0 = std::chrono::steady_clock::now();
    auto last_initial = wall0 - 1s;
    double next_stats = o.stats_interval;
    double next_reject_warning = 0.0;
    int exit_code = kExitOk;
    std::string stop_reason;

    const auto publish = [&](PeerState s) {
        s.seq = ++seq;
        const msg::AgentState m = to_message(s);
        echo.published(m);
        (void)state_out->write(m);
    };
    const auto take_states = [&](double now) {
        states.clear();
        state_in->take(states);
        for (const auto& r : states) {
            if (r.data.id == o.id && echo.is_echo(r.data)) continue;
            timing.on_sample(r.data.t, r.info.source_timestamp_ns, r.info.reception_timestamp_ns);
            const double base =
                clock ? clock->latency_base(r.data.t, r.info.reception_timestamp_ns) : now;
            (void)core.offer(from_message(r.data), base, now);
        }
    };
    const auto report = [&](double t) {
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
        write_counters(o.counters_file,
                       counters_json(core, t, k, late_steps, max_neighbour_distance, timing));
    };

    std::uint64_t loop_errors = 0;
    while (true) {
        try {
            if (app::stop_requested()) {
                stop_reason = "signal";
                exit_code = kExitInterrupted;
                break;
            }
            runs.clear();
            run->take(runs);
            bool stop = false;
            for (const auto& r : runs) {
                if (r.data.state == 0 && !clock) {
                    clock.emplace(r.data.epoch_ns, dt);
                    run_id = r.data.run_id;
                    log->info("run {}: epoch received, t = {:.3f} s", r.data.run_id, clock->now());
                } else if (r.data.state == 1 && (!run_id || *run_id == r.data.run_id)) {
                    stop = true;
                }
            }
            if (stop) {
                stop_reason = "supervisor stop";
                break;
            }
            cmds.clear();
            commands->take(cmds);
            for (const auto& c : cmds) {
                if (core.command(from_message(c.data))) {
                    log->debug("command seq {}: phase {} from t = {} s", c.data.seq, c.data.phase,
                               c.data.t_effective);
                }
            }

            // Waiting for the start (the epoch, and a phase in force now, so that a late joiner
            // knows where the formation is): announce the initial state.
            const bool can_start =
                clock &&
                (started || core.ready(std::max<std::int64_t>(
                                0, static_cast<std::int64_t>(std::floor(clock->now() / dt)))));
            if (!can_start) {
                const auto now_wall = std::chrono::steady_clock::now();
                if (std::chrono::duration<double>(now_wall - wall0).count() > o.start_timeout) {
                    log->error("no {} from a supervisor within {} s",
                               clock ? "FormationCommand" : "RunControl", o.start_timeout);
                    exit_code = kExitFailure;
                    stop_reason = "no start";
                    break;
                }
                take_states(0.0);
                if (now_wall - last_initial >= 100ms) {
                    publish(core.state());
                    last_initial = now_wall;
                }
                std::this_thread::sleep_for(10ms);
                continue;
            }
            if (!started) {
                started = true;
                const auto k0 = static_cast<std::int64_t>(std::floor(clock->now() / dt));
                if (k0 > static_cast<std::int64_t>(std::lround(1.0 / dt))) {
                    core.start_at(k0);
                    k = k0;
                    log->info("joining a running swarm at t = {:.2f} s (step {})", k0 * dt, k0);
                    publish(core.state());
                }
            }
            if (k >= total) {  // the run is over for this agent: wait for the supervisor's stop
                if (clock->now() > static_cast<double>(total) * dt + o.stop_grace) {
                    log->error("no stop from the supervisor {} s after the end", o.stop_grace);
                    exit_code = kExitFailure;
                    stop_reason = "no stop";
                    break;
                }
                take_states(clock->now());
                std::this_thread::sleep_for(20ms);
                continue;
            }
            if (!clock->step_due(k)) {
                clock->wait_for(k, 5ms);
                continue;
            }
            const double t = static_cast<double>(k) * dt;
            take_states(t);
            if (!core.ready(k) && k % 50 == 0)
                log->warn("no formation command for t = {:.2f} s", t);
            const AgentStepResult res = core.step(k);
            timing.on_step(t, clock->now(), core.links().table());
            ++k;
            publish(res.state);
            if (clock->now() - static_cast<double>(k) * dt > dt) ++late_steps;

            max_neighbour_distance = std::max(max_neighbour_distance, res.max_neighbour_distance);
            if (res.phase_changed) {
                const std::string name = res.phase < scenario.phases.size()
                                             ? scenario.phases[res.phase].name
                                             : std::to_string(res.phase);
                log->info("phase {} ({}) from t = {:.2f} s, {} neighbours", res.phase, name, t,
                          res.neighbours);
            }
            if (t >= next_stats) {
                report(t);
                next_stats += o.stats_interval;
            }
            const std::uint64_t rejected = core.links().rejected_total();
            if (rejected > rejected_reported && t >= next_reject_warning) {
                log->warn("rejected {} peer samples since the last warning ({} in total)",
                          rejected - rejected_reported, rejected);
                rejected_reported = rejected;
                next_reject_warning = t + 5.0;
            }
        } catch (const std::exception& e) {
            // The loop must survive anything a peer can cause; a persistent failure ends the run.
            if (++loop_errors <= 3) log->error("step loop: {}", e.what());
            if (loop_errors > 1000) {
                exit_code = kExitFailure;
                stop_reason = "repeated errors";
                break;
            }
        }
    }

    const double t_end = static_cast<double>(k) * dt;
    report(t_end);
    std::this_thread::sleep_for(300ms);  // let the reliable LinkStats reach their readers
    log->info("stopped ({}) at t = {:.2f} s after {} steps, {} late; rejected {} samples",
              stop_reason, t_end, k, late_steps, core.links().rejected_total());
    return exit_code;
}

}  // namespace swarm::agent
