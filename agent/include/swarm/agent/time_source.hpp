#pragma once
// When an agent may compute a step: the "time source", kept apart from the step logic
// (AgentCore). Two implementations: RealtimeClock (here) and LockstepClock (lockstep.hpp, steps
// granted by the time master). The agent's two loops (agent/src/runtime.cpp) each use their own
// clock type directly; the interface fixes what a time mode has to answer, and the unit tests
// hold both to it.

#include <chrono>
#include <cstdint>

#include "swarm/common/clock.hpp"

namespace swarm::agent {

class TimeSource {
  public:
    virtual ~TimeSource() = default;
    /// True once step k (t_k = k dt) may be computed.
    [[nodiscard]] virtual bool step_due(std::int64_t k) const noexcept = 0;
    /// Block at most `max` or until step k may be due, whichever is first.
    virtual void wait_for(std::int64_t k, std::chrono::milliseconds max) noexcept = 0;
    /// Current simulation time [s].
    [[nodiscard]] virtual double now() const noexcept = 0;
    /// The instant a received sample's latency counts from [s], from its state time [s] and its
    /// reception time (CLOCK_REALTIME, ns; 0 if unknown).
    [[nodiscard]] virtual double latency_base(double state_t,
                                              std::int64_t reception_ns) const noexcept = 0;
};

/// Free-running realtime mode: t = (CLOCK_REALTIME - epoch) on every process of the machine;
/// step k is due at epoch + k dt + offset (0 <= offset < dt: the agents' step instants spread
/// over the period, so that N processes do not all wake at once); latency counts from the
/// reception time.
class RealtimeClock final : public TimeSource {
  public:
    RealtimeClock(std::int64_t epoch_ns, double dt, double offset_s = 0.0) noexcept
        : epoch_ns_(epoch_ns), dt_(dt), offset_(offset_s) {}
    /// The step instants' offset within the period [s].
    [[nodiscard]] double offset() const noexcept { return offset_; }
    [[nodiscard]] bool step_due(std::int64_t k) const noexcept override;
    void wait_for(std::int64_t k, std::chrono::milliseconds max) noexcept override;
    [[nodiscard]] double now() const noexcept override;
    [[nodiscard]] double latency_base(double state_t,
                                      std::int64_t reception_ns) const noexcept override;
    /// Simulation time of a CLOCK_REALTIME instant [s].
    [[nodiscard]] double to_sim(std::int64_t realtime_ns) const noexcept;

  private:
    std::int64_t epoch_ns_;
    double dt_;
    double offset_;
};

/// The simulation time [s] of agent `id`'s first periodic report in realtime mode (a LinkStats
/// sample per link and the counters file, then every `interval`): one interval plus id / count
/// of an interval, so that the agents of a swarm report on different steps. When every agent
/// reported on the same tick, the steps after each whole second were late (3 % late steps at
/// 30 Cyclone agents, each 1-6 steps after a whole second; 0 % with this spread).
[[nodiscard]] double first_report_time(double interval, std::uint32_t id, int count) noexcept;

/// How often an agent announces its initial state while it waits for the start: `base` for
/// small swarms, longer for large ones so that the announcements of all N agents (N (N - 1)
/// deliveries per round) stay near 5000 deliveries per second, at most 1 s. At 60 agents a
/// 50 ms period meant 70,000 reliable deliveries per second during discovery, more than a
/// 2-core machine delivers, and discovery starved (docs/benchmarks.md, "Lockstep throughput").
[[nodiscard]] std::chrono::milliseconds announce_interval(std::chrono::milliseconds base,
                                                          int count) noexcept;

/// CLOCK_REALTIME now [ns] (one definition for the whole project).
using swarm::realtime_ns;

}  // namespace swarm::agent
