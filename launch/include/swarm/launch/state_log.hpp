#pragma once
// The launcher's built-in state logger (until the recorder lands): every AgentState received
// on swarm_state, kept in memory, written as DIR/states.csv and resampled to metrics frames.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <vector>

#include "swarm/guidance/metrics.hpp"
#include "swarm/mw/messages.hpp"

namespace swarm::launch {

class StateLog {
  public:
    /// Records one received sample (duplicates of a step keep the first).
    void add(const msg::AgentState& s, std::int64_t reception_ns);

    /// Frames every `interval` seconds from 0 to `duration` on the agents' step grid (dt): an
    /// agent's state at step round(t / dt), linearly interpolated between its nearest recorded
    /// steps at most `max_gap` apart when that step is missing; agents with no state around t
    /// are left out of the frame. origin(t) gives the formation origin [m].
    [[nodiscard]] std::vector<guidance::Frame> frames(
        double dt, double interval, double duration, double max_gap,
        const std::function<Eigen::Vector3d(double)>& origin) const;

    /// DIR/states.csv: t,id,step,seq,phase,neighbours,x,y,z,vx,vy,vz,reception_ns
    void write_csv(const std::filesystem::path& file) const;

    [[nodiscard]] std::size_t samples() const noexcept { return samples_; }
    /// Samples per agent id.
    [[nodiscard]] std::map<std::uint32_t, std::size_t> per_agent() const;

  private:
    struct Rec {
        msg::AgentState s;
        std::int64_t reception_ns;
    };
    std::map<std::uint32_t, std::map<std::uint64_t, Rec>> by_agent_;  ///< id -> step -> sample
    std::size_t samples_ = 0;
};

}  // namespace swarm::launch
