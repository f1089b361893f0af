#pragma once
// The in-process engine: all agents of a scenario in one process, fixed step.
//
// Step k (t_k = k dt) of every agent, in this order:
//   1. snapshot: the positions of all agents at t_k (every agent sees the same snapshot, so the
//      result does not depend on the order in which agents are stepped);
//   2. neighbours: ONE neighbour structure over the snapshot (a CellList by default, or the
//      NeighbourIndex kd-tree, or a linear scan: the same sets); per agent a closed-ball query
//      with the sensing radius (skipped for an infinite radius: everyone), the agent itself
//      removed, ascending id (the contract of sim::step_agent), copied as a structure of arrays;
//      (with impaired links or dead reckoning, `swarm sim` uses agent::NetworkEngine instead:
//       the distributed agents' receive path, link model included, in the lockstep order; for
//       ideal links both give bit-identical trajectories, tests/unit/agent/network_engine_test)
//   3. sim::step_agent with the phase in force at t_k, the formation origin at t_k
//      (formation_origin), and the switch perturbation on the first step of a phase.
// With set_threads(T > 1) the agents are split into T contiguous ranges stepped in parallel:
// every agent reads only the snapshot and writes only its own vehicle, so the trajectories are
// bit-identical for any T (tests/unit/sim/engine_test.cpp).
// Phase i starts at step round(t_start / dt). The formation origin is a closed-form function of
// the step index, not an accumulated sum, so a distributed agent computes it identically.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "swarm/guidance/cell_list.hpp"
#include "swarm/guidance/metrics.hpp"
#include "swarm/guidance/neighbours.hpp"
#include "swarm/guidance/potential.hpp"
#include "swarm/plant/vehicle.hpp"
#include "swarm/sim/node.hpp"
#include "swarm/sim/scenario.hpp"
#include "swarm/sim/step_pool.hpp"

namespace swarm::sim {

/// Seeded initial states from `agents.init` (uniform in the box, rejection sampling against
/// min_separation, seed = scenario.init_seed()). Throws ConfigError if the box cannot hold the
/// agents at that separation.
[[nodiscard]] std::vector<plant::VehicleState> initial_states(const Scenario& scenario);

/// Step schedule derived from a scenario: which phase is in force at each step, where the
/// formation origin is. Shared by the in-process engine and the distributed agent.
class Schedule {
  public:
    explicit Schedule(const Scenario& scenario);
    [[nodiscard]] double dt() const noexcept { return dt_; }
    [[nodiscard]] std::int64_t total_steps() const noexcept { return total_steps_; }
    /// t_k = k dt [s].
    [[nodiscard]] double time(std::int64_t k) const noexcept {
        return static_cast<double>(k) * dt_;
    }
    /// Index of the phase in force during step k.
    [[nodiscard]] std::size_t phase_at(std::int64_t k) const noexcept;
    /// True if step k is the first step of phase i > 0 (a switch).
    [[nodiscard]] bool is_switch(std::int64_t k) const noexcept;
    /// Formation origin at t_k, world frame [m]: integral of u_c over the phases so far.
    [[nodiscard]] Eigen::Vector3d formation_origin(std::int64_t k) const noexcept;
    /// First step of phase i.
    [[nodiscard]] std::int64_t start_step(std::size_t i) const noexcept { return start_[i]; }

  private:
    double dt_;
    std::int64_t total_steps_;
    std::vector<std::int64_t> start_;  // first step of each phase
    std::vector<double> u_x_;          // per phase [m/s]
};

/// What sim::run needs of an in-process engine (this Engine, or agent::NetworkEngine).
class Stepper {
  public:
    virtual ~Stepper() = default;
    /// Advances every agent by one step. Never throws.
    virtual void step() noexcept = 0;
    [[nodiscard]] virtual std::int64_t step_index() const noexcept = 0;
    [[nodiscard]] virtual std::int64_t total_steps() const noexcept = 0;
    [[nodiscard]] virtual double dt() const noexcept = 0;
    [[nodiscard]] double time() const noexcept { return static_cast<double>(step_index()) * dt(); }
    [[nodiscard]] bool done() const noexcept { return step_index() >= total_steps(); }
    [[nodiscard]] virtual std::size_t size() const noexcept = 0;
    [[nodiscard]] virtual const plant::Vehicle& vehicle(std::size_t i) const = 0;
    /// Formation origin at the current step, world frame [m].
    [[nodiscard]] virtual Eigen::Vector3d formation_origin() const noexcept = 0;
    /// The current state of all agents as a metrics frame (ids 0..N-1).
    void snapshot(guidance::Frame& frame) const;
};

enum class NeighbourSearch {
    kCellList,    ///< guidance::CellList (uniform grid, cell = sensing radius): the default
    kKdTree,      ///< guidance::NeighbourIndex (nanoflann)
    kBruteForce,  ///< linear scan (reference and benchmark baseline)
};

class Engine final : public Stepper {
  public:
    /// Builds the vehicles at the seeded initial states (scenario.seed is the run seed).
    explicit Engine(const Scenario& scenario, NeighbourSearch search = NeighbourSearch::kCellList);
    /// As above, from explicit initial states (one per agent).
    Engine(const Scenario& scenario, std::vector<plant::VehicleState> initial,
           NeighbourSearch search = NeighbourSearch::kCellList);

    /// Advances every agent by one step. No allocation after the first step. Never throws.
    void step() noexcept override;

    /// Steps the agents on `threads` threads (>= 1; 1, the default, starts none). Results do not
    /// depend on the count.
    void set_threads(int threads);
    [[nodiscard]] int threads() const noexcept { return pool_ ? pool_->size() : 1; }

    [[nodiscard]] std::int64_t step_index() const noexcept override { return k_; }
    [[nodiscard]] std::int64_t total_steps() const noexcept override {
        return schedule_.total_steps();
    }
    [[nodiscard]] double dt() const noexcept override { return schedule_.dt(); }
    [[nodiscard]] const Schedule& schedule() const noexcept { return schedule_; }
    [[nodiscard]] std::size_t size() const noexcept override { return vehicles_.size(); }
    [[nodiscard]] const plant::Vehicle& vehicle(std::size_t i) const override {
        return *vehicles_[i];
    }

    [[nodiscard]] Eigen::Vector3d formation_origin() const noexcept override {
        return schedule_.formation_origin(k_);
    }

    /// Sum over agents of the neighbour counts of the last step (benchmark statistics).
    [[nodiscard]] std::size_t last_neighbour_count() const noexcept { return neighbour_count_; }

  private:
    struct Worker {  // per-thread buffers, reused
        guidance::NeighbourBuffer neighbours;
        std::vector<std::size_t> indices;
        std::size_t neighbour_count = 0;
    };
    void step_range(int thread) noexcept;

    Scenario scenario_;  // a copy: the engine owns its configuration
    Schedule schedule_;
    NeighbourSearch search_;
    std::vector<std::unique_ptr<plant::Vehicle>> vehicles_;
    std::int64_t k_ = 0;
    // Per-step buffers, reused.
    std::vector<Eigen::Vector3d> positions_;
    std::vector<double> px_, py_, pz_;  // the same snapshot as a structure of arrays
    guidance::NeighbourIndex index_;
    guidance::CellList cells_;
    std::vector<Worker> workers_;
    std::unique_ptr<StepPool> pool_;
    // The step being computed (set by step() for step_range()).
    StepContext ctx_;
    std::size_t phase_ = 0;
    bool kick_ = false;
    std::size_t neighbour_count_ = 0;
};

/// Output of a run.
struct RunOutput {
    std::vector<guidance::Frame> frames;  ///< every output_interval, first at t = 0
    /// Telemetry rows per frame (empty if the vehicle has no telemetry): [frame][agent][value].
    std::vector<std::vector<std::vector<double>>> telemetry;
    std::vector<std::string> telemetry_names;
    /// Vehicle::statistics() of every agent at the end.
    std::vector<std::vector<std::pair<std::string, double>>> vehicle_statistics;
    bool interrupted = false;  ///< stopped early by the stop predicate
    /// StateHash over every agent's state at every step 0..end (state_hash.hpp).
    std::uint64_t state_hash = 0;
    std::uint64_t state_count = 0;
    std::string state_hash_hex;
};

struct RunHooks {
    /// Polled every step; returning true stops the run (the frames so far are kept).
    std::function<bool()> stop;
    /// Called about every `progress_interval_steps` steps with the fraction done.
    std::function<void(double fraction, double t)> progress;
    std::int64_t progress_interval_steps = 1000;
};

/// Runs the engine to the end of the schedule, recording frames every output_interval.
[[nodiscard]] RunOutput run(Stepper& engine, const Scenario& scenario, const RunHooks& hooks = {});

}  // namespace swarm::sim
