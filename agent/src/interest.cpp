#include "swarm/agent/interest.hpp"

#include <cmath>
#include <string>

#include "swarm/common/error.hpp"

namespace swarm::agent {

InterestRule interest_rule(const sim::Scenario& scenario) {
    InterestRule r;
    r.timing = sim::interest_timing(scenario);
    r.enter_radius = scenario.network.sensing_radius + r.timing.margin;
    r.leave_radius = r.enter_radius + scenario.network.interest.hysteresis;
    return r;
}

InterestTracker::InterestTracker(std::uint32_t self, std::uint32_t agent_count,
                                 const InterestRule& rule)
    : self_(self), rule_(rule), beacons_(agent_count), member_(agent_count, false) {
    if (self >= agent_count) {
        throw ConfigError("interest: agent id " + std::to_string(self) + " outside 0.." +
                          std::to_string(agent_count) + ")");
    }
}

bool InterestTracker::beacon(std::uint32_t id, std::int64_t step,
                             const Eigen::Vector3d& position) noexcept {
    if (id >= beacons_.size() || step < 0 || !position.allFinite()) return false;
    auto& ring = beacons_[id];
    // Replace the same step, else the oldest slot.
    Beacon* slot = &ring[0];
    for (auto& b : ring) {
        if (b.step == step) {
            slot = &b;
            break;
        }
        if (b.step < slot->step) slot = &b;
    }
    slot->step = step;
    slot->position = position;
    return true;
}

void InterestTracker::initial(const std::vector<Eigen::Vector3d>& positions) noexcept {
    for (std::size_t j = 0; j < positions.size(); ++j) {
        (void)beacon(static_cast<std::uint32_t>(j), 0, positions[j]);
    }
}

const InterestTracker::Beacon* InterestTracker::at_or_before(std::uint32_t id,
                                                             std::int64_t kb) const noexcept {
    const Beacon* best = nullptr;
    for (const auto& b : beacons_[id]) {
        if (b.step >= 0 && b.step <= kb && (!best || b.step > best->step)) best = &b;
    }
    return best;
}

bool InterestTracker::judge(std::uint32_t j, const Beacon& own, std::int64_t kb) const noexcept {
    const Beacon* b = at_or_before(j, kb);
    if (!b) return false;
    const double d = (b->position - own.position).norm();
    return d <= rule_.enter_radius || (member_[j] && d <= rule_.leave_radius);
}

std::vector<std::uint32_t> InterestTracker::preview(std::int64_t kb) const {
    std::vector<std::uint32_t> out;
    const Beacon* own = at_or_before(self_, kb);
    if (!own) return out;
    for (std::uint32_t j = 0; j < beacons_.size(); ++j) {
        if (j != self_ && judge(j, *own, kb)) out.push_back(j);
    }
    return out;
}

bool InterestTracker::update(std::int64_t k) {
    const std::int64_t kb = rule_.timing.beacon_step_for(k);
    if (kb == evaluated_kb_) return false;
    const Beacon* own = at_or_before(self_, kb);
    if (!own) return false;
    evaluated_kb_ = kb;
    bool changed = false;
    for (std::uint32_t j = 0; j < beacons_.size(); ++j) {
        if (j == self_) continue;
        const bool in = judge(j, *own, kb);
        if (in != member_[j]) {
            member_[j] = in;
            ++changes_;
            changed = true;
        }
    }
    if (changed) {
        ids_.clear();
        for (std::uint32_t j = 0; j < member_.size(); ++j) {
            if (member_[j]) ids_.push_back(j);
        }
    }
    return changed;
}

bool InterestTracker::has(std::uint32_t id, std::int64_t kb) const noexcept {
    for (const auto& b : beacons_[id]) {
        if (b.step == kb) return true;
    }
    return false;
}

bool InterestTracker::complete(std::int64_t kb) const noexcept {
    for (std::uint32_t j = 0; j < beacons_.size(); ++j) {
        if (!has(j, kb)) return false;
    }
    return true;
}

bool InterestTracker::complete(std::int64_t kb, std::span<const std::uint32_t> ids) const noexcept {
    if (!has(self_, kb)) return false;
    for (std::uint32_t j : ids) {
        if (j < beacons_.size() && !has(j, kb)) return false;
    }
    return true;
}

std::vector<std::uint32_t> InterestTracker::missing(std::int64_t kb) const {
    std::vector<std::uint32_t> out;
    for (std::uint32_t j = 0; j < beacons_.size(); ++j) {
        if (!has(j, kb)) out.push_back(j);
    }
    return out;
}

}  // namespace swarm::agent
