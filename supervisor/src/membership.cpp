#include <algorithm>

#include "swarm/supervisor/time_master.hpp"

namespace swarm::supervisor {

void Announcements::add(const msg::AgentState& s) {
    if (s.step != 0 || s.id >= agent_count_) return;
    first_.try_emplace(s.id, s);
    auto& n = seen_[s.id];
    n = std::max(n, s.neighbours);
}

std::size_t Announcements::partial() const noexcept {
    std::size_t out = 0;
    for (const auto& [id, n] : seen_) out += static_cast<std::size_t>(n) + 1 < first_.size();
    return out;
}

bool Announcements::complete(std::size_t expected) const noexcept {
    return first_.size() >= expected && partial() == 0;
}

Membership::Membership(std::vector<std::uint32_t> members, std::uint64_t ahead)
    : members_(std::move(members)), ahead_(ahead) {
    std::sort(members_.begin(), members_.end());
    members_.erase(std::unique(members_.begin(), members_.end()), members_.end());
}

bool Membership::arrive(const msg::AgentState& s) {
    if (s.step <= done_ || s.step > done_ + 1 + ahead_ || !contains(s.id)) return false;
    return held_[s.step].try_emplace(s.id, s).second;
}

std::optional<std::vector<msg::AgentState>> Membership::pop_complete() {
    const auto it = held_.find(done_ + 1);
    if (it == held_.end() || it->second.size() < members_.size()) return std::nullopt;
    std::vector<msg::AgentState> out;
    out.reserve(members_.size());
    for (std::uint32_t id : members_) {
        const auto s = it->second.find(id);
        if (s == it->second.end()) return std::nullopt;
        out.push_back(s->second);
    }
    held_.erase(it);
    ++done_;
    return out;
}

std::vector<std::uint32_t> Membership::missing() const {
    const auto it = held_.find(done_ + 1);
    std::vector<std::uint32_t> out;
    for (std::uint32_t id : members_) {
        if (it == held_.end() || it->second.count(id) == 0) out.push_back(id);
    }
    return out;
}

bool Membership::any_answered() const {
    const auto it = held_.find(done_ + 1);
    return it != held_.end() && !it->second.empty();
}

bool Membership::any_beyond_next() const {
    return !held_.empty() && held_.rbegin()->first > done_ + 1;
}

std::vector<msg::AgentState> Membership::held(std::uint64_t step) const {
    std::vector<msg::AgentState> out;
    if (const auto it = held_.find(step); it != held_.end()) {
        for (const auto& [id, s] : it->second) out.push_back(s);
    }
    return out;
}

std::vector<std::uint32_t> Membership::remove_missing() {
    std::vector<std::uint32_t> gone = missing();
    std::vector<std::uint32_t> kept;
    std::set_difference(members_.begin(), members_.end(), gone.begin(), gone.end(),
                        std::back_inserter(kept));
    members_ = std::move(kept);
    for (auto& [step, by_id] : held_) {
        for (std::uint32_t id : gone) by_id.erase(id);
    }
    return gone;
}

bool Membership::contains(std::uint32_t id) const noexcept {
    return std::binary_search(members_.begin(), members_.end(), id);
}

StallPolicy StallPolicy::for_member_timeout(double member_timeout_s) noexcept {
    StallPolicy p;
    p.relay_after_s = std::min(2.5, member_timeout_s / 4);
    p.member_timeout_s = member_timeout_s;
    p.stall_limit_s = std::max(60.0, 10 * member_timeout_s);
    return p;
}

StallDecision decide_stall(const StallPolicy& policy, const StallInput& in) noexcept {
    StallDecision d;
    if (!in.blocked) return d;
    d.relay = !in.relayed && in.since_done_s > policy.relay_after_s;
    const bool silent_member = in.any_answered && in.since_arrival_s > policy.member_timeout_s;
    if (silent_member || in.since_done_s > policy.stall_limit_s) {
        d.action = in.any_answered ? StallAction::kRemoveAndRegrant : StallAction::kAbort;
    }
    return d;
}

}  // namespace swarm::supervisor
