#include "swarm/agent/network_engine.hpp"

#include "swarm/guidance/link_model.hpp"

namespace swarm::agent {

namespace {

/// Adds the counts of a LinkCounters or of another LinkTotals (the same field names).
template <class Counts>
void add_counts(LinkTotals& to, const Counts& c) noexcept {
    to.offered += c.offered;
    to.dropped += c.dropped;
    to.delayed += c.delayed;
    to.used += c.used;
    to.rejected += c.rejected;
    to.expired += c.expired;
    to.forgotten += c.forgotten;
}

}  // namespace

LinkTotals& LinkTotals::operator+=(const LinkCounters& c) noexcept {
    add_counts(*this, c);
    return *this;
}

LinkTotals& LinkTotals::operator+=(const LinkTotals& t) noexcept {
    add_counts(*this, t);
    return *this;
}

LinkTotals link_totals(const LinkFilter& filter) noexcept {
    LinkTotals t;
    for (const LinkCounters& c : filter.counters()) t += c;
    t.rejected += filter.unknown_sender();
    return t;
}

std::vector<PhaseCommand> scenario_commands(const sim::Scenario& scenario) {
    std::vector<PhaseCommand> out;
    for (std::size_t i = 0; i < scenario.phases.size(); ++i) {
        out.push_back(phase_command(scenario, i, i + 1));
    }
    return out;
}

sim::Scenario on_control_grid(const sim::Scenario& scenario) {
    sim::Scenario s = scenario;
    s.time.dt = 1.0 / scenario.network.state_rate_hz;
    return s;
}

bool NetworkEngine::required(const sim::Scenario& scenario) {
    return scenario.network.dead_reckoning || scenario.network.interest.enabled ||
           !guidance::LinkModel(scenario.network.links, scenario.seed).ideal();
}

NetworkEngine::NetworkEngine(const sim::Scenario& scenario)
    : dt_(1.0 / scenario.network.state_rate_hz), total_(0), schedule_(on_control_grid(scenario)) {
    const auto n = static_cast<std::uint32_t>(std::max(0, scenario.agents.count));
    const auto commands = scenario_commands(scenario);
    cores_.reserve(n);
    for (std::uint32_t i = 0; i < n; ++i) {
        cores_.push_back(std::make_unique<AgentCore>(scenario, i));
        for (const auto& c : commands) (void)cores_.back()->command(c);
    }
    if (!cores_.empty()) {
        dt_ = cores_.front()->dt();
        total_ = cores_.front()->total_steps();
    }
    sent_.resize(n);
    if (scenario.network.interest.enabled) {
        const InterestRule rule = interest_rule(scenario);
        trackers_.reserve(n);
        for (std::uint32_t i = 0; i < n; ++i) trackers_.emplace_back(i, n, rule);
    }
}

void NetworkEngine::step() noexcept {
    if (done()) return;
    const std::size_t n = cores_.size();
    const double t = static_cast<double>(k_) * dt_;
    for (std::size_t j = 0; j < n; ++j) {
        sent_[j] = cores_[j]->state();
        sent_[j].seq = static_cast<std::uint64_t>(k_) + 1;
    }
    if (trackers_.empty()) {
        for (std::size_t i = 0; i < n; ++i) {
            for (std::size_t j = 0; j < n; ++j) {
                if (j != i) (void)cores_[i]->offer(sent_[j], sent_[j].t, t);
            }
        }
    } else {
        if (k_ % trackers_.front().rule().timing.beacon_period == 0) {
            for (auto& tracker : trackers_) {
                for (std::size_t j = 0; j < n; ++j) {
                    (void)tracker.beacon(static_cast<std::uint32_t>(j), k_, sent_[j].position);
                }
            }
        }
        for (std::size_t i = 0; i < n; ++i) {
            if (trackers_[i].update(k_)) cores_[i]->retain_only(trackers_[i].ids());
            for (std::uint32_t j : trackers_[i].ids()) {
                (void)cores_[i]->offer(sent_[j], sent_[j].t, t);
            }
        }
    }
    neighbour_count_ = 0;
    for (std::size_t i = 0; i < n; ++i) neighbour_count_ += cores_[i]->step(k_).neighbours;
    ++k_;
}

LinkTotals NetworkEngine::totals() const noexcept {
    LinkTotals sum;
    for (const auto& c : cores_) sum += link_totals(c->links());
    return sum;
}

}  // namespace swarm::agent
