#include <algorithm>

#include "swarm/supervisor/time_master.hpp"

namespace swarm::supervisor {

Membership::Membership(std::vector<std::uint32_t> members) : members_(std::move(members)) {
    std::sort(members_.begin(), members_.end());
    members_.erase(std::unique(members_.begin(), members_.end()), members_.end());
    arrived_.assign(members_.size(), false);
}

void Membership::expect(std::uint64_t k) {
    step_ = k;
    arrived_.assign(members_.size(), false);
}

bool Membership::arrive(std::uint32_t id, std::uint64_t step) {
    if (step != step_) return false;
    const auto it = std::lower_bound(members_.begin(), members_.end(), id);
    if (it == members_.end() || *it != id) return false;
    const auto i = static_cast<std::size_t>(it - members_.begin());
    if (arrived_[i]) return false;
    arrived_[i] = true;
    return true;
}

bool Membership::complete() const noexcept {
    return std::all_of(arrived_.begin(), arrived_.end(), [](bool a) { return a; });
}

std::vector<std::uint32_t> Membership::missing() const {
    std::vector<std::uint32_t> out;
    for (std::size_t i = 0; i < members_.size(); ++i) {
        if (!arrived_[i]) out.push_back(members_[i]);
    }
    return out;
}

std::vector<std::uint32_t> Membership::remove_missing() {
    std::vector<std::uint32_t> gone = missing();
    std::vector<std::uint32_t> kept;
    for (std::size_t i = 0; i < members_.size(); ++i) {
        if (arrived_[i]) kept.push_back(members_[i]);
    }
    members_ = std::move(kept);
    arrived_.assign(members_.size(), true);
    return gone;
}

bool Membership::contains(std::uint32_t id) const noexcept {
    return std::binary_search(members_.begin(), members_.end(), id);
}

}  // namespace swarm::supervisor
