#include "swarm/agent/core.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "swarm/common/error.hpp"
#include "swarm/plant/factory.hpp"
#include "swarm/sim/engine.hpp"
#include "swarm/sim/node.hpp"
#include "swarm/sim/random.hpp"

namespace swarm::agent {

namespace {
Eigen::Vector3d vec(const msg::Vec3& v) { return {v[0], v[1], v[2]}; }
msg::Vec3 arr(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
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

PhaseCommand phase_command(const sim::Scenario& scenario, std::size_t i, std::uint64_t seq) {
    const sim::Phase& ph = scenario.phases.at(i);
    PhaseCommand c;
    c.seq = seq;
    c.phase = static_cast<std::uint32_t>(i);
    c.t_effective = ph.t_start;
    c.params = ph.params;
    return c;
}

msg::FormationCommand to_message(const PhaseCommand& c) noexcept {
    const guidance::PhaseParams& p = c.params;
    return {c.seq,
            c.phase,
            c.t_effective,
            p.mu,
            p.r,
            p.c_r,
            p.l_r,
            p.c_h,
            p.c_e,
            p.l_e,
            {p.k.x(), p.k.y(), p.k.z()},
            p.u_x};
}

PhaseCommand from_message(const msg::FormationCommand& m) noexcept {
    PhaseCommand c;
    c.seq = m.seq;
    c.phase = m.phase;
    c.t_effective = m.t_effective;
    c.params = {m.mu, m.r, m.c_r, m.l_r, m.c_h, m.c_e, m.l_e, {m.k[0], m.k[1], m.k[2]}, m.u_x};
    return c;
}

bool PhaseSchedule::add(const PhaseCommand& c) {
    if (!std::isfinite(c.t_effective) || c.t_effective < 0.0) return false;
    auto same = std::find_if(commands_.begin(), commands_.end(),
                             [&](const PhaseCommand& x) { return x.phase == c.phase; });
    if (same != commands_.end()) {
        if (c.seq <= same->seq) return false;
        commands_.erase(same);
    }
    const auto key = [this](const PhaseCommand& x) { return std::pair(start_step(x), x.phase); };
    commands_.insert(std::upper_bound(commands_.begin(), commands_.end(), c,
                                      [&](const PhaseCommand& a, const PhaseCommand& b) {
                                          return key(a) < key(b);
                                      }),
                     c);
    return true;
}

std::int64_t PhaseSchedule::start_step(const PhaseCommand& c) const noexcept {
    return std::llround(c.t_effective / dt_);
}

const PhaseCommand* PhaseSchedule::in_force(std::int64_t k) const noexcept {
    const PhaseCommand* found = nullptr;
    for (const auto& c : commands_) {
        if (start_step(c) > k) break;
        found = &c;
    }
    return found;
}

Eigen::Vector3d PhaseSchedule::origin(std::int64_t k) const noexcept {
    double x = 0.0;
    for (std::size_t i = 0; i < commands_.size(); ++i) {
        const std::int64_t begin = i == 0 ? 0 : start_step(commands_[i]);
        const std::int64_t end = i + 1 < commands_.size() ? start_step(commands_[i + 1]) : k;
        const std::int64_t steps = std::min(end, k) - begin;
        if (steps <= 0) break;
        x += commands_[i].params.u_x * (static_cast<double>(steps) * dt_);
    }
    return {x, 0.0, 0.0};
}

PeerTableConfig peer_table_config(const sim::Scenario& scenario, std::uint32_t id) {
    PeerTableConfig c;
    c.self_id = id;
    c.agent_count = static_cast<std::uint32_t>(std::max(0, scenario.agents.count));
    c.stale_timeout = scenario.network.stale_timeout;
    // Lockstep members run at most the window (<= 48 steps) ahead of the slowest; a realtime
    // agent's step time trails the wall clock by its lateness.
    const double rate = scenario.network.state_rate_hz;
    if (rate > 0.0 && std::isfinite(rate)) c.max_future = std::max(2.0, 64.0 / rate);
    return c;
}

namespace {

double control_dt(const sim::Scenario& s) {
    const double rate = s.network.state_rate_hz;
    if (!(rate > 0.0 && std::isfinite(rate))) {
        throw ConfigError("network.state_rate_hz = " + std::to_string(rate) + ": must be > 0");
    }
    return 1.0 / rate;
}

std::unique_ptr<plant::Vehicle> initial_vehicle(const sim::Scenario& s, std::uint32_t id) {
    if (id >= static_cast<std::uint32_t>(std::max(0, s.agents.count))) {
        throw ConfigError("--id " + std::to_string(id) + " out of range [0, " +
                          std::to_string(s.agents.count - 1) +
                          "] (agents.count = " + std::to_string(s.agents.count) + ")");
    }
    return plant::make_vehicle(s.vehicle, sim::initial_states(s)[id]);
}

}  // namespace

AgentCore::AgentCore(const sim::Scenario& scenario, std::uint32_t id)
    : id_(id),
      dt_(control_dt(scenario)),
      total_steps_(std::llround(scenario.time.duration / dt_)),
      sensing_radius_(scenario.network.sensing_radius),
      seed_(scenario.seed),
      perturb_(scenario.perturbation.enabled && scenario.perturbation.amplitude > 0.0),
      dead_reckoning_(scenario.network.dead_reckoning),
      amplitude_(scenario.perturbation.amplitude),
      vehicle_config_(scenario.vehicle),
      vehicle_(initial_vehicle(scenario, id)),
      filter_(peer_table_config(scenario, id),
              guidance::LinkModel(scenario.network.links, scenario.seed)),
      schedule_(dt_) {}

LinkFilter::Outcome AgentCore::offer(const PeerState& s, double latency_base, double now) noexcept {
    return filter_.offer(s, latency_base, now, vehicle_->state().position);
}

void AgentCore::start_at(std::int64_t k0) {
    if (k0 <= 0) return;
    plant::VehicleState v = vehicle_->state();
    v.position += schedule_.origin(k0);
    vehicle_ = plant::make_vehicle(vehicle_config_, v);
    k_ = k0;
    // The joiner flies the phase in force from its first step (its state says so; no switch
    // perturbation: it switched no phase).
    if (const PhaseCommand* c = schedule_.in_force(k0)) last_phase_ = c->phase;
}

PeerState AgentCore::state() const noexcept {
    const plant::VehicleState v = vehicle_->state();
    PeerState s;
    s.id = id_;
    s.seq = 0;  // the runtime numbers what it publishes
    s.step = static_cast<std::uint64_t>(std::max<std::int64_t>(0, k_));
    s.t = static_cast<double>(k_) * dt_;
    s.position = v.position;
    s.velocity = v.velocity;
    s.euler = v.euler;
    s.body_rates = v.body_rates;
    s.phase = last_phase_.value_or(0);
    s.neighbours = neighbours_;
    return s;
}

AgentStepResult AgentCore::step(std::int64_t k) noexcept {
    AgentStepResult out;
    const double t = static_cast<double>(k) * dt_;
    filter_.advance(t);
    const Eigen::Vector3d own = vehicle_->state().position;
    selector_.select(filter_.table(), own, sensing_radius_,
                     dead_reckoning_ ? t : std::numeric_limits<double>::quiet_NaN());
    neighbours_ = static_cast<std::uint32_t>(selector_.ids().size());
    out.neighbours = neighbours_;
    for (const Eigen::Vector3d& p : selector_.positions()) {
        out.max_neighbour_distance = std::max(out.max_neighbour_distance, (p - own).norm());
    }

    const PhaseCommand* cmd = schedule_.in_force(k);
    if (cmd) {
        out.phase = cmd->phase;
        out.phase_changed = !last_phase_ || *last_phase_ != cmd->phase;
        sim::StepContext ctx;
        ctx.t = t;
        ctx.dt = dt_;
        ctx.origin = schedule_.origin(k);
        ctx.params = cmd->params;
        // The in-process engine kicks on the first step of every phase > 0; an agent that
        // joins mid-run does not kick on its first step (it switched no phase).
        if (perturb_ && last_phase_ && out.phase_changed && cmd->phase > 0) {
            ctx.kick = sim::switch_perturbation(seed_, id_, cmd->phase, amplitude_) / dt_;
        }
        (void)sim::step_agent(*vehicle_, selector_.positions(), ctx);
        last_phase_ = cmd->phase;
    }
    k_ = k + 1;
    out.state = state();
    return out;
}

}  // namespace swarm::agent
