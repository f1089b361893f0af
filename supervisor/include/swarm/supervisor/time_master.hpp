#pragma once
// The lockstep time master (issue 5), run by the supervisor with --time lockstep: it owns
// simulation time. Protocol in agent/include/swarm/agent/lockstep.hpp; in short:
//   announce (x_0 of each agent) -> members fixed -> RunControl{running, lockstep}
//   The master confirms step s once it holds x_s of every member ("done" = the highest such s)
//   and grants a horizon: ClockGrant{step = H, t = t_done, members, command_seq} lets the
//   members compute every step k <= H, H = done + window - 1 (window 1: a grant per step; by
//   default `default_window`). A member computes step k once it holds x_k of every member, so
//   the swarm advances at the pace of the state exchange itself, not of a round trip through
//   the master.
//   If `done` stalls (min(2.5 s, timeout / 4)), the master republishes the states it holds of
//   steps done and done + 1 (a member may die right after its write reached only some). A
//   member whose x_{done+1} is still missing member_timeout after the last arrival, while
//   others have answered, is removed (log line, listed in the result) and the next grant names
//   the rest; every other member is then blocked at step done + 1, so no member computed that
//   step with the removed one (unless its state reached a member but not us: counted,
//   membership_races). If nobody answers for max(60 s, 10 x timeout), all are removed.
//   RunControl{stop}; the result (steps, members, removals, state hash, wall time) as JSON.
// Membership is the pure bookkeeping of that and decide_stall its stall policy, both
// unit-tested without DDS; the TimeMaster class in supervisor.cpp runs them over DDS.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "swarm/mw/messages.hpp"

namespace swarm::supervisor {

/// The longest horizon `--window` accepts [steps].
inline constexpr int kMaxWindow = 48;

/// The window for `--window 0`, by the number of members. Measured on Cyclone
/// (docs/benchmarks.md, "Lockstep throughput"): 9 agents 31x real time with 32 and 27x with 4;
/// 30 agents 1.66x with 32, 1.69x with 4, 1.44x with 1; 60 agents 0.05x with 32, 0.13x with 4,
/// 0.2x with 1 (a long horizon lets many steps' traffic overlap on a saturated machine).
[[nodiscard]] constexpr int default_window(std::size_t members) noexcept {
    return members <= 16 ? 32 : members <= 40 ? 4 : 1;
}

/// The time master's timers for a step that does not complete (wall seconds).
struct StallPolicy {
    double relay_after_s = 2.5;      ///< republish the held states after this long without progress
    double member_timeout_s = 10.0;  ///< remove a member silent this long after the last arrival
    double stall_limit_s = 100.0;    ///< remove the silent ones even if nobody answered at all
    /// relay after min(2.5 s, timeout / 4) (relaying is for a member that died mid-write, rare:
    /// a short threshold relayed 2 N states to N readers on most steps of a slow 60-agent run);
    /// stall limit max(60 s, 10 x timeout).
    [[nodiscard]] static StallPolicy for_member_timeout(double member_timeout_s) noexcept;
};

/// What the time master knows about the step after `done` when it did not just complete.
struct StallInput {
    bool blocked = false;       ///< done <= the last granted step: the members wait on each other
    double since_done_s = 0.0;  ///< since `done` last advanced (or the last removal) [s]
    double since_arrival_s = 0.0;  ///< since a state was last stored (or the last removal) [s]
    bool relayed = false;          ///< the held states were republished since `done` advanced
    bool any_answered = false;     ///< some member's x_{done+1} arrived
};

enum class StallAction {
    kWait,              ///< keep waiting for the missing states
    kRemoveAndRegrant,  ///< declare the silent members gone, grant done + 1 to the rest
    kAbort,             ///< the removal would leave nobody: the run fails
};

struct StallDecision {
    bool relay = false;  ///< republish the held states of steps done and done + 1 (once per stall)
    StallAction action = StallAction::kWait;
};

/// The stall policy, pure. Not blocked: wait. Blocked: relay once after relay_after_s; remove
/// the silent members when some member answered and nothing arrived for member_timeout_s (a
/// slow machine slows every member, a dead one stays silent alone), or when nothing completed
/// for stall_limit_s; if nobody answered, that removal is everyone: abort.
[[nodiscard]] StallDecision decide_stall(const StallPolicy& policy, const StallInput& in) noexcept;

/// The agents' announcements before the start (step-0 states, `neighbours` = peers received):
/// the mesh is complete once at least `expected` agents announced and every announced one
/// has received every other one. Both time modes start on it.
class Announcements {
  public:
    /// @param agent_count  ids 0..agent_count-1 are valid; other samples are ignored
    explicit Announcements(std::uint32_t agent_count) noexcept : agent_count_(agent_count) {}
    /// Takes a step-0 state (anything else is ignored); the first copy per id is kept.
    void add(const msg::AgentState& s);
    [[nodiscard]] bool complete(std::size_t expected) const noexcept;
    /// Announced agents that have not received every other announced one.
    [[nodiscard]] std::size_t partial() const noexcept;
    /// The first announcement of each agent, by id.
    [[nodiscard]] const std::map<std::uint32_t, msg::AgentState>& states() const noexcept {
        return first_;
    }

  private:
    std::uint32_t agent_count_;
    std::map<std::uint32_t, msg::AgentState> first_;
    std::map<std::uint32_t, std::uint32_t> seen_;  // id -> most peers it reported
};

class Membership {
  public:
    /// @param members  the members (sorted, duplicates removed); their x_0 is known (done = 0)
    /// @param ahead    states more than this many steps beyond done + 1 are refused (bounded
    ///                 memory whatever a peer sends; a member is at most `window` ahead)
    explicit Membership(std::vector<std::uint32_t> members, std::uint64_t ahead = 64);

    /// Stores a member's state of a step after done(); the first copy of (step, id) wins.
    /// True if stored.
    bool arrive(const msg::AgentState& s);
    /// If x_{done+1} of every member is held: those states (ascending id), and done() + 1.
    [[nodiscard]] std::optional<std::vector<msg::AgentState>> pop_complete();
    /// The highest step s for which x_s of every member was popped (0: the announcements).
    [[nodiscard]] std::uint64_t done() const noexcept { return done_; }
    /// Members whose x_{done+1} has not arrived, ascending.
    [[nodiscard]] std::vector<std::uint32_t> missing() const;
    /// True if at least one member's x_{done+1} arrived (somebody answered).
    [[nodiscard]] bool any_answered() const;
    /// True if some state of a step beyond done + 1 is held.
    [[nodiscard]] bool any_beyond_next() const;
    /// The states held of `step` (ascending id).
    [[nodiscard]] std::vector<msg::AgentState> held(std::uint64_t step) const;
    /// Removes the members whose x_{done+1} is missing (and forgets their states); returns them.
    std::vector<std::uint32_t> remove_missing();
    [[nodiscard]] const std::vector<std::uint32_t>& members() const noexcept { return members_; }
    [[nodiscard]] bool contains(std::uint32_t id) const noexcept;

  private:
    std::vector<std::uint32_t> members_;
    std::uint64_t ahead_;
    std::uint64_t done_ = 0;
    std::map<std::uint64_t, std::map<std::uint32_t, msg::AgentState>> held_;  // step -> id -> x
};

}  // namespace swarm::supervisor
