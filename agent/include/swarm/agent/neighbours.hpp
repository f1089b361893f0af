#pragma once
// Neighbour selection of one agent (sensing region): a kd-tree (guidance::NeighbourIndex) over
// the peer table, rebuilt each step, radius query around the own position (closed ball, metres),
// result in ascending peer id, the order sim::step_agent requires.
//
// Dead reckoning (network.dead_reckoning, a mitigation beyond the paper): each entry's position
// is first extrapolated to the step time t_k as p + v (t_k - t_state), a constant-velocity
// prediction from the peer's last received state and its age.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "swarm/agent/peer_table.hpp"
#include "swarm/guidance/neighbours.hpp"

namespace swarm::agent {

class NeighbourSelector {
  public:
    /// Selects the table entries with |p - own| <= radius [m] (+inf: all entries). With a
    /// finite `extrapolate_to` [s] the positions are dead-reckoned to that time first.
    void select(const PeerTable& table, const Eigen::Vector3d& own_position, double radius,
                double extrapolate_to = std::numeric_limits<double>::quiet_NaN());

    /// Ids of the selected peers, ascending.
    [[nodiscard]] std::span<const std::uint32_t> ids() const noexcept { return ids_; }
    /// Their positions, world frame [m], in the order of ids().
    [[nodiscard]] std::span<const Eigen::Vector3d> positions() const noexcept { return positions_; }

  private:
    guidance::NeighbourIndex index_;
    std::vector<Eigen::Vector3d> points_;
    std::vector<std::uint32_t> point_ids_;
    std::vector<std::size_t> hits_;
    std::vector<std::uint32_t> ids_;
    std::vector<Eigen::Vector3d> positions_;
};

}  // namespace swarm::agent
