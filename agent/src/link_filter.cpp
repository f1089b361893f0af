#include "swarm/agent/link_filter.hpp"

namespace swarm::agent {

LinkFilter::LinkFilter(const PeerTableConfig& table, const guidance::LinkModel& model)
    : table_(table), model_(model), counters_(table.agent_count) {}

LinkFilter::Outcome LinkFilter::offer(const PeerState& s, double latency_base, double now,
                                      const Eigen::Vector3d& own_position) noexcept {
    if (s.id >= counters_.size()) {
        ++unknown_sender_;
        return Outcome::kRejected;
    }
    LinkCounters& c = counters_[s.id];
    ++c.offered;
    if (auto r = validate_peer_state(s, table_.config())) {
        ++c.rejected;
        ++c.rejected_by[static_cast<int>(*r)];
        return Outcome::kRejected;
    }
    const double range = (s.position - own_position).norm();
    const guidance::LinkDecision d = model_.decide(s.id, table_.config().self_id, s.seq, range);
    if (d.dropped) {
        ++c.dropped;
        return Outcome::kDropped;
    }
    const double usable_at = latency_base + d.latency;
    if (d.latency > 0.0 && usable_at > now) {
        ++c.delayed;
        queue_.push(Pending{usable_at, arrivals_++, s});
        return Outcome::kQueued;
    }
    insert(s, now);
    return Outcome::kUsed;
}

void LinkFilter::insert(const PeerState& s, double now) noexcept {
    LinkCounters& c = counters_[s.id];
    if (auto r = table_.update(s, now)) {
        ++c.rejected;
        ++c.rejected_by[static_cast<int>(*r)];
    } else {
        ++c.used;
    }
}

void LinkFilter::advance(double now) noexcept {
    while (!queue_.empty() && queue_.top().usable_at <= now) {
        const PeerState s = queue_.top().state;
        queue_.pop();
        insert(s, now);
    }
    for (std::uint32_t id : table_.expire(now)) ++counters_[id].expired;
}

void LinkFilter::retain_only(std::span<const std::uint32_t> keep) noexcept {
    std::vector<bool> kept(counters_.size(), false);
    for (std::uint32_t id : keep) {
        if (id < kept.size()) kept[id] = true;
    }
    for (std::uint32_t id = 0; id < counters_.size(); ++id) {
        if (!kept[id] && table_.erase(id)) ++counters_[id].forgotten;
    }
}

std::uint64_t LinkFilter::rejected_total() const noexcept {
    std::uint64_t n = unknown_sender_;
    for (const auto& c : counters_) n += c.rejected;
    return n;
}

}  // namespace swarm::agent
