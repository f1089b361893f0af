#include "swarm/agent/peer_table.hpp"

#include <cmath>
#include <string>

#include "swarm/common/error.hpp"

namespace swarm::agent {

std::string_view reject_name(Reject r) noexcept {
    switch (r) {
        case Reject::kUnknownId:
            return "unknown_id";
        case Reject::kOwnId:
            return "own_id";
        case Reject::kNonFinite:
            return "non_finite";
        case Reject::kOutOfBounds:
            return "out_of_bounds";
        case Reject::kOlder:
            return "older";
        case Reject::kFuture:
            return "future";
    }
    return "?";
}

std::optional<Reject> validate_peer_state(const PeerState& s,
                                          const PeerTableConfig& config) noexcept {
    if (s.id >= config.agent_count) return Reject::kUnknownId;
    if (s.id == config.self_id) return Reject::kOwnId;
    if (!std::isfinite(s.t) || !s.position.allFinite() || !s.velocity.allFinite() ||
        !s.euler.allFinite() || !s.body_rates.allFinite()) {
        return Reject::kNonFinite;
    }
    if (s.t < 0.0 || s.position.norm() > config.max_position ||
        s.velocity.norm() > config.max_velocity) {
        return Reject::kOutOfBounds;
    }
    return std::nullopt;
}

PeerTable::PeerTable(const PeerTableConfig& config) : config_(config) {
    if (config_.agent_count == 0) throw ConfigError("peer table: agent count must be > 0");
    if (config_.self_id >= config_.agent_count) {
        throw ConfigError("--id " + std::to_string(config_.self_id) + " out of range [0, " +
                          std::to_string(config_.agent_count - 1) +
                          "] (agents.count = " + std::to_string(config_.agent_count) + ")");
    }
    if (!(config_.max_future >= 0.0)) {
        throw ConfigError("peer table: max_future must be >= 0 s");
    }
    if (!(config_.stale_timeout >= 0.0)) {
        throw ConfigError("network.stale_timeout = " + std::to_string(config_.stale_timeout) +
                          ": must be >= 0 s");
    }
    slots_.resize(config_.agent_count);
}

std::optional<Reject> PeerTable::update(const PeerState& s, double now) noexcept {
    if (auto r = validate_peer_state(s, config_)) return r;
    if (s.t > now + config_.max_future) return Reject::kFuture;
    std::optional<Entry>& slot = slots_[s.id];
    if (slot) {
        if (s.seq <= slot->state.seq || s.t < slot->state.t) return Reject::kOlder;
    } else {
        ++size_;
    }
    slot = Entry{s, now};
    return std::nullopt;
}

bool PeerTable::erase(std::uint32_t id) noexcept {
    if (id >= slots_.size() || !slots_[id]) return false;
    slots_[id].reset();
    --size_;
    return true;
}

std::vector<std::uint32_t> PeerTable::expire(double now) noexcept {
    std::vector<std::uint32_t> removed;
    for (std::uint32_t id = 0; id < slots_.size(); ++id) {
        auto& slot = slots_[id];
        if (slot && now - slot->state.t > config_.stale_timeout) {
            slot.reset();
            --size_;
            removed.push_back(id);
        }
    }
    return removed;
}

const PeerTable::Entry* PeerTable::find(std::uint32_t id) const noexcept {
    if (id >= slots_.size() || !slots_[id]) return nullptr;
    return &*slots_[id];
}

std::vector<const PeerTable::Entry*> PeerTable::entries() const {
    std::vector<const Entry*> out;
    out.reserve(size_);
    for (const auto& slot : slots_) {
        if (slot) out.push_back(&*slot);
    }
    return out;
}

}  // namespace swarm::agent
