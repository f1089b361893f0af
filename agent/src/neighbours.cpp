#include "swarm/agent/neighbours.hpp"

#include <cmath>

namespace swarm::agent {

void NeighbourSelector::select(const PeerTable& table, const Eigen::Vector3d& own_position,
                               double radius, double extrapolate_to) {
    points_.clear();
    point_ids_.clear();
    const bool reckon = std::isfinite(extrapolate_to);
    for (const PeerTable::Entry* e : table.entries()) {  // ascending id
        const PeerState& s = e->state;
        points_.push_back(reckon ? Eigen::Vector3d(s.position + s.velocity * (extrapolate_to - s.t))
                                 : s.position);
        point_ids_.push_back(s.id);
    }
    index_.rebuild(points_);
    index_.radius_query(own_position, radius, hits_);  // ascending index = ascending id
    ids_.clear();
    positions_.clear();
    for (std::size_t i : hits_) {
        ids_.push_back(point_ids_[i]);
        positions_.push_back(points_[i]);
    }
}

}  // namespace swarm::agent
