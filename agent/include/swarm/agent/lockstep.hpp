#pragma once
// Lockstep time mode (issue 5), the pure parts: no DDS, no clock.
//
// Protocol (docs/agent.md "Lockstep"):
//   - Every member announces its initial state x_0 (step 0, seq 1) until the first grant, with
//     `neighbours` = the number of other agents whose x_0 it holds. The time master starts
//     (grants) once every member holds every other member's x_0: then every writer-reader pair
//     of the state topic is matched (the topic is VOLATILE: a sample written before a pair
//     matched would never reach that reader).
//   - The time master (supervisor) grants a horizon (msg::ClockGrant: step = H, t = the time
//     every member has reached, members, command_seq): a member may compute any step k <= H.
//     It computes step k once it holds the FormationCommand numbered command_seq and x_k of
//     every other member named in the latest grant (reliable delivery), offers those states to
//     its LinkFilter in ascending sender id with latency counted from their state time t_k,
//     and publishes x_{k+1} (step k + 1, seq k + 2). H runs `window` steps ahead of the step
//     whose states the master holds from every member, so the swarm steps at the pace of the
//     state exchange (window 1: one grant per step, a round trip through the master each).
//   - Membership changes only where every remaining member is blocked (a removed member's
//     state of that step never arrived), so all compute each step with the same members.
//   - So a run is a pure function of (scenario, seed): no wall-clock time enters a decision.
// LockstepInbox holds the states as they arrive (any order, duplicates, one step ahead) until
// the step they belong to is computed.

#include <cstdint>
#include <map>
#include <span>
#include <utility>
#include <vector>

#include "swarm/agent/peer_table.hpp"
#include "swarm/agent/time_source.hpp"

namespace swarm::agent {

class LockstepInbox {
  public:
    /// States more than this many steps ahead of the step being waited for are refused
    /// (a legitimate member is at most one step ahead; bounded memory for hostile input).
    static constexpr std::uint64_t kWindow = 4;

    /// @param self         own id (its samples are never stored)
    /// @param agent_count  ids 0..agent_count-1 are valid
    LockstepInbox(std::uint32_t self, std::uint32_t agent_count) noexcept
        : self_(self), agent_count_(agent_count) {}

    enum class Added { kStored, kDuplicate, kOld, kAhead, kUnknownId, kOwnId };
    /// Stores s for (s.step, s.id); the first sample of a (step, id) wins.
    Added add(const PeerState& s);

    /// True if x_k of every member except self is held.
    [[nodiscard]] bool complete(std::uint64_t k, std::span<const std::uint32_t> members) const;
    /// Members (except self) whose x_k is missing, ascending.
    [[nodiscard]] std::vector<std::uint32_t> missing(std::uint64_t k,
                                                     std::span<const std::uint32_t> members) const;
    /// x_k of the members that are held (self excluded), ascending id, and forgets every state
    /// of a step <= k. Later steps stay.
    [[nodiscard]] std::vector<PeerState> take(std::uint64_t k,
                                              std::span<const std::uint32_t> members);
    /// The step the inbox waits for: states of older steps are refused.
    [[nodiscard]] std::uint64_t floor() const noexcept { return floor_; }
    [[nodiscard]] std::size_t size() const noexcept { return held_.size(); }
    /// Number of distinct ids whose state of step k is held.
    [[nodiscard]] std::size_t count(std::uint64_t k) const;

  private:
    std::uint32_t self_;
    std::uint32_t agent_count_;
    std::uint64_t floor_ = 0;
    std::map<std::pair<std::uint64_t, std::uint32_t>, PeerState> held_;  // (step, id)
};

/// The time source of a lockstep member: simulation time is the granted step's; a sample's
/// latency counts from its own state time (so a sample sent at t_k with latency L is usable
/// from the first step at or after t_k + L).
class LockstepClock final : public TimeSource {
  public:
    explicit LockstepClock(double dt) noexcept : dt_(dt) {}
    void grant(std::int64_t k) noexcept { granted_ = k; }
    [[nodiscard]] bool step_due(std::int64_t k) const noexcept override { return k <= granted_; }
    void wait_for(std::int64_t, std::chrono::milliseconds) noexcept override {}
    [[nodiscard]] double now() const noexcept override {
        return static_cast<double>(granted_ < 0 ? 0 : granted_) * dt_;
    }
    [[nodiscard]] double latency_base(double state_t, std::int64_t) const noexcept override {
        return state_t;
    }

  private:
    double dt_;
    std::int64_t granted_ = -1;
};

}  // namespace swarm::agent
