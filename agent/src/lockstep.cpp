#include "swarm/agent/lockstep.hpp"

#include <algorithm>
#include <iterator>

namespace swarm::agent {

LockstepInbox::Added LockstepInbox::add(const PeerState& s) {
    if (s.id >= agent_count_) return Added::kUnknownId;
    if (s.id == self_) return Added::kOwnId;
    if (s.step < floor_) return Added::kOld;
    if (s.step > floor_ + kWindow) return Added::kAhead;
    const auto [it, inserted] = held_.try_emplace({s.step, s.id}, s);
    (void)it;
    return inserted ? Added::kStored : Added::kDuplicate;
}

bool LockstepInbox::complete(std::uint64_t k, std::span<const std::uint32_t> members) const {
    return std::all_of(members.begin(), members.end(), [&](std::uint32_t id) {
        return id == self_ || held_.count({k, id}) != 0;
    });
}

std::vector<std::uint32_t> LockstepInbox::missing(std::uint64_t k,
                                                  std::span<const std::uint32_t> members) const {
    std::vector<std::uint32_t> out;
    for (std::uint32_t id : members) {
        if (id != self_ && held_.count({k, id}) == 0) out.push_back(id);
    }
    std::sort(out.begin(), out.end());
    return out;
}

std::size_t LockstepInbox::count(std::uint64_t k) const {
    return static_cast<std::size_t>(
        std::distance(held_.lower_bound({k, 0}), held_.lower_bound({k + 1, 0})));
}

std::vector<PeerState> LockstepInbox::take(std::uint64_t k,
                                           std::span<const std::uint32_t> members) {
    std::vector<std::uint32_t> ids(members.begin(), members.end());
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    std::vector<PeerState> out;
    for (std::uint32_t id : ids) {
        auto it = held_.find({k, id});
        if (id != self_ && it != held_.end()) out.push_back(it->second);
    }
    held_.erase(held_.begin(), held_.lower_bound({k + 1, 0}));
    floor_ = std::max(floor_, k + 1);
    return out;
}

}  // namespace swarm::agent
