#pragma once
// The lockstep time master (issue 5), run by the supervisor with --time lockstep: it owns
// simulation time. Protocol in agent/include/swarm/agent/lockstep.hpp; in short:
//   announce (x_0 of each agent) -> members fixed -> RunControl{running, lockstep}
//   for k = 0 .. K-1: phase commands due by step k (lead steps early), ClockGrant{k, members,
//     command_seq}; collect x_{k+1} of every member; a member silent for member_timeout is
//     removed (log line, counted in the result) and the run goes on
//   RunControl{stop}; the result (steps, members, removals, state hash, wall time) as JSON.
// Membership is the pure bookkeeping of one step, unit-tested without DDS.

#include <cstdint>
#include <vector>

namespace swarm::supervisor {

class Membership {
  public:
    /// The members (sorted, duplicates removed).
    explicit Membership(std::vector<std::uint32_t> members);

    /// Starts expecting a state of step k from every member.
    void expect(std::uint64_t k);
    /// A state of `step` from `id`; true if it is the first expected one of that member.
    bool arrive(std::uint32_t id, std::uint64_t step);
    [[nodiscard]] bool complete() const noexcept;
    /// Members whose expected state has not arrived, ascending.
    [[nodiscard]] std::vector<std::uint32_t> missing() const;
    /// Removes the members whose expected state is missing; returns them.
    std::vector<std::uint32_t> remove_missing();
    [[nodiscard]] const std::vector<std::uint32_t>& members() const noexcept { return members_; }
    [[nodiscard]] bool contains(std::uint32_t id) const noexcept;
    [[nodiscard]] std::uint64_t step() const noexcept { return step_; }

  private:
    std::vector<std::uint32_t> members_;
    std::vector<bool> arrived_;  // parallel to members_
    std::uint64_t step_ = 0;
};

}  // namespace swarm::supervisor
