#include "swarm/agent/neighbours.hpp"

namespace swarm::agent {

void NeighbourSelector::select(const PeerTable& table, const Eigen::Vector3d& own_position,
                               double radius) {
    points_.clear();
    point_ids_.clear();
    for (const PeerTable::Entry* e : table.entries()) {  // ascending id
        points_.push_back(e->state.position);
        point_ids_.push_back(e->state.id);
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
