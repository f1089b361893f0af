#pragma once
// Recorded agent states -> frames on a common time grid (by simulation time), for the metrics of
// `swarm analyze`. Pure.
//
// Each agent's samples are sorted by sim time (a repeated step keeps its first sample). The grid
// is t_k = t_begin + k dt over [t_begin, t_end], where t_begin / t_end are the latest first / the
// earliest last sample time over all agents (every frame holds every agent) and dt is the median
// spacing of consecutive samples unless given. Positions and velocities are interpolated
// linearly between an agent's two samples around t_k; a sample within 1e-9 s of t_k is used as
// is, so a lossless lockstep recording yields its samples exactly.
//
// Partial mode (a distributed run with late joiners or killed agents): the grid spans the union
// of the agents' spans instead, and an agent is in frame t_k only where it has a sample at t_k or
// samples on both sides of t_k at most max_gap_s apart; frames that hold no agent are dropped.
//
// Hold (hold_s > 0; for states lost at the end of a run under real packet loss): an agent whose
// latest sample at or before t_k has no successor within max_gap_s keeps that sample in frames up
// to hold_s after it (held: the sampled velocity, the position advanced by it, x + v (t_k - t)).
// Full mode: the grid then ends at the earliest (last sample + hold_s) over the agents, at most at
// the latest sample of any agent, so a lost final state neither shortens the run nor thins the
// last frame. Partial mode: an agent with an
// entry in end_at (killed at that time) is never held past it; a late joiner is in no frame before
// its first sample.

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <vector>

#include "swarm/guidance/metrics.hpp"

namespace swarm::recorder {

/// Largest frame grid resample() builds [agent-frames]: 300 s of 3000 agents at 0.02 s is 4.5e7.
inline constexpr double kMaxGridValues = 1e8;

/// The parts of an agent state the metrics need.
struct StateSample {
    std::uint32_t id = 0;                                ///< agent id
    double t = 0.0;                                      ///< simulation time [s]
    Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< world frame [m]
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< world frame [m/s]
};

struct ResampleResult {
    std::vector<guidance::Frame> frames;  ///< origin left at zero (the caller knows the scenario)
    double dt = 0.0;                      ///< grid spacing [s]
    std::size_t agents = 0;
    std::size_t samples = 0;       ///< samples used (after removing repeated steps)
    std::size_t interpolated = 0;  ///< agent-frame values that were interpolated, not sampled
    std::size_t held = 0;          ///< agent-frame values that hold an older sample (hold_s)
    double max_gap_s = 0.0;        ///< largest spacing between an agent's consecutive samples [s]
};

struct ResampleOptions {
    double dt = 0.0;         ///< grid spacing [s]; <= 0 picks the median sample spacing
    bool align = false;      ///< grid on the multiples of dt (t_k = k dt, as `swarm sim` writes)
    bool partial = false;    ///< frames hold the agents present around t_k (see the header)
    double max_gap_s = 0.5;  ///< partial mode: longest span interpolated across [s]
    double hold_s = 0.0;     ///< longest time an agent's latest sample is held [s] (see header)
    /// Partial mode: agent id -> the time it stopped flying (killed) [s]; never held past it.
    std::map<std::uint32_t, double> end_at;
};

/// @throws ConfigError if there are no samples, (not partial) the agents' spans do not overlap,
///         or the grid would exceed kMaxGridValues agent-frames.
ResampleResult resample(std::vector<StateSample> samples, const ResampleOptions& options);

/// @param dt grid spacing [s]; <= 0 picks the median sample spacing.
/// @param align put the grid on the multiples of dt (t_k = k dt, as `swarm sim` writes its
///              frames) instead of starting it at t_begin.
/// @throws ConfigError if there are no samples or the agents' time spans do not overlap.
ResampleResult resample(std::vector<StateSample> samples, double dt = 0.0, bool align = false);

}  // namespace swarm::recorder
