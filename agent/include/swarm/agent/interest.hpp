#pragma once
// Interest management, the pure rule (issue 14; docs/middleware.md "Interest management"):
// which peers an agent wants full-rate states from. No DDS, no clock.
//
// Every agent publishes a beacon (its position) at the steps k with k % B == 0, to everyone.
// The interest set of agent i for step k is computed from the beacons of step
// kb(k) = max(0, floor((k - D) / B) B) (sim::InterestTiming::beacon_step_for):
//   j enters if |p_i(kb) - p_j(kb)| <= R + margin, and stays while it is <= R + margin + h.
// A peer whose beacon of step kb is missing (lost, late) is judged by its latest earlier beacon;
// a peer with no beacon at all is not of interest; without the own beacon the set is unchanged.
// Step 0's beacons are the seeded initial states, which every agent computes from the scenario.
// In the in-process engine and in lockstep (where an agent computes step k only once it holds
// the beacons of kb(k)) the set is a pure function of (scenario, seed).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "swarm/sim/scenario.hpp"

namespace swarm::agent {

struct InterestRule {
    double enter_radius = 0.0;  ///< R + margin [m]
    double leave_radius = 0.0;  ///< R + margin + hysteresis [m]
    sim::InterestTiming timing;
};
/// The rule of a scenario (network.interest). Throws ConfigError (auto margin without a bound).
[[nodiscard]] InterestRule interest_rule(const sim::Scenario& scenario);

class InterestTracker {
  public:
    InterestTracker(std::uint32_t self, std::uint32_t agent_count, const InterestRule& rule);

    /// A beacon: the position of agent id at step. Returns false (and stores nothing) for an
    /// unknown id, a negative step or a non-finite position. Keeps the last kKept per id.
    bool beacon(std::uint32_t id, std::int64_t step, const Eigen::Vector3d& position) noexcept;
    /// Stores step 0's beacons: the initial positions of every agent.
    void initial(const std::vector<Eigen::Vector3d>& positions) noexcept;

    /// Re-evaluates the set for step k (only when kb(k) moved). Returns true if it changed.
    bool update(std::int64_t k);
    /// The set the rule would give from the beacons of step kb, from the current set (for the
    /// hysteresis), without changing anything: what to subscribe to before it takes effect.
    /// Empty if the own beacon of kb (or an earlier one) is missing.
    [[nodiscard]] std::vector<std::uint32_t> preview(std::int64_t kb) const;
    /// The current set, ascending id (never contains self).
    [[nodiscard]] const std::vector<std::uint32_t>& ids() const noexcept { return ids_; }
    [[nodiscard]] bool contains(std::uint32_t id) const noexcept {
        return id < member_.size() && member_[id];
    }
    /// Peers that entered or left the set, summed over all updates.
    [[nodiscard]] std::uint64_t changes() const noexcept { return changes_; }
    /// True if the beacon of step kb of every agent is held (lockstep waits for this).
    [[nodiscard]] bool complete(std::int64_t kb) const noexcept;
    /// True if the beacon of step kb of every one of `ids` (and of self) is held.
    [[nodiscard]] bool complete(std::int64_t kb, std::span<const std::uint32_t> ids) const noexcept;
    /// Agents whose beacon of step kb is missing, ascending.
    [[nodiscard]] std::vector<std::uint32_t> missing(std::int64_t kb) const;
    [[nodiscard]] const InterestRule& rule() const noexcept { return rule_; }

    /// Beacons kept per agent: a lockstep member runs at most kMaxWindow (48) steps ahead of
    /// the slowest, so even at one beacon per step the beacon a slow member waits for is kept.
    static constexpr std::size_t kKept = 64;

  private:
    struct Beacon {
        std::int64_t step = -1;
        Eigen::Vector3d position = Eigen::Vector3d::Zero();
    };
    /// The latest beacon of id with step <= kb, or nullptr.
    [[nodiscard]] const Beacon* at_or_before(std::uint32_t id, std::int64_t kb) const noexcept;
    [[nodiscard]] bool has(std::uint32_t id, std::int64_t kb) const noexcept;
    /// Membership of peer j judged on the beacons of kb against the own beacon.
    [[nodiscard]] bool judge(std::uint32_t j, const Beacon& own, std::int64_t kb) const noexcept;

    std::uint32_t self_;
    InterestRule rule_;
    std::vector<std::array<Beacon, kKept>> beacons_;  ///< per id, ring by arrival
    std::vector<bool> member_;
    std::vector<std::uint32_t> ids_;
    std::int64_t evaluated_kb_ = -1;
    std::uint64_t changes_ = 0;
};

}  // namespace swarm::agent
