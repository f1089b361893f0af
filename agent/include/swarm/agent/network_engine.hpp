#pragma once
// The in-process engine with the distributed agents' receive path: one AgentCore per agent, the
// states exchanged in memory in exactly the order a lockstep agent applies them (issue 5), so
// that `swarm sim` of a scenario with impaired links equals `swarm launch --time lockstep` of
// it bit for bit (same code: LinkFilter, link model, peer table, NeighbourSelector, step).
//
// Step k (t_k = k dt, dt = 1 / network.state_rate_hz, the agents' control period):
//   1. every agent "publishes" its state x_k: step k, t_k, seq = k + 1 (the lockstep numbering;
//      the link model's decisions are keyed by it);
//   2. every receiver i offers x_k of every other agent j to its LinkFilter, j ascending, with
//      latency counted from t_k (a sample with latency L is usable from the first step at or
//      after t_k + L);
//   3. every agent computes step k (AgentCore::step: release the latency queue, expire stale
//      peers, neighbours, phase, sim::step_agent).
// With network.interest.enabled (issue 14), before 2. every agent's beacon of a beacon step
// (k % B == 0: its x_k) reaches every tracker, each receiver's interest set for step k is updated
// (InterestTracker), peers that left it are forgotten (AgentCore::retain_only), and x_k of j is
// offered to i only if j is in i's set: the same rule as a lockstep agent with interest on.
// The phases come from the scenario as the supervisor commands them (seq = i + 1, effective at
// t_start). With ideal links and no dead reckoning it gives the same trajectory as sim::Engine
// (tests/unit/agent/network_engine_test.cpp), at O(N^2) cost per step instead of one kd-tree.

#include <cstdint>
#include <memory>
#include <vector>

#include "swarm/agent/core.hpp"
#include "swarm/agent/interest.hpp"
#include "swarm/sim/engine.hpp"
#include "swarm/sim/scenario.hpp"

namespace swarm::agent {

/// Totals of the link counters of every directed link.
struct LinkTotals {
    std::uint64_t offered = 0, dropped = 0, delayed = 0, used = 0, rejected = 0, expired = 0,
                  forgotten = 0;
    LinkTotals& operator+=(const LinkCounters& c) noexcept;
    LinkTotals& operator+=(const LinkTotals& t) noexcept;
};
[[nodiscard]] LinkTotals link_totals(const LinkFilter& filter) noexcept;

/// The phase commands of a scenario as the supervisor publishes them.
[[nodiscard]] std::vector<PhaseCommand> scenario_commands(const sim::Scenario& scenario);

class NetworkEngine final : public sim::Stepper {
  public:
    /// Throws ConfigError (bad control rate, link configuration, initial box).
    explicit NetworkEngine(const sim::Scenario& scenario);

    void step() noexcept override;
    [[nodiscard]] std::int64_t step_index() const noexcept override { return k_; }
    [[nodiscard]] std::int64_t total_steps() const noexcept override { return total_; }
    [[nodiscard]] double dt() const noexcept override { return dt_; }
    [[nodiscard]] std::size_t size() const noexcept override { return cores_.size(); }
    [[nodiscard]] const plant::Vehicle& vehicle(std::size_t i) const override {
        return cores_[i]->vehicle();
    }
    [[nodiscard]] Eigen::Vector3d formation_origin() const noexcept override {
        return schedule_.formation_origin(k_);
    }

    [[nodiscard]] const AgentCore& core(std::size_t i) const { return *cores_[i]; }
    /// Sum over all receivers.
    [[nodiscard]] LinkTotals totals() const noexcept;
    /// Sum over agents of the neighbours used in the last step.
    [[nodiscard]] std::size_t last_neighbour_count() const noexcept { return neighbour_count_; }
    /// Interest trackers, one per agent (empty if interest management is off).
    [[nodiscard]] const std::vector<InterestTracker>& interest() const noexcept {
        return trackers_;
    }

    /// True if `swarm sim` must use this engine for the scenario: impaired links, dead
    /// reckoning or interest management (otherwise sim::Engine gives the same result faster).
    [[nodiscard]] static bool required(const sim::Scenario& scenario);

  private:
    double dt_;
    std::int64_t total_;
    std::int64_t k_ = 0;
    sim::Schedule schedule_;  // formation origin for the frames, on the control grid
    std::vector<std::unique_ptr<AgentCore>> cores_;
    std::vector<PeerState> sent_;
    std::vector<InterestTracker> trackers_;
    std::size_t neighbour_count_ = 0;
};

/// The scenario on the agents' control grid: time.dt = 1 / network.state_rate_hz.
[[nodiscard]] sim::Scenario on_control_grid(const sim::Scenario& scenario);

}  // namespace swarm::agent
