#pragma once
// Uniform-grid cell list for the fixed-radius all-points query of the in-process engine.
//
// Same contract as NeighbourIndex::radius_query: a closed ball (|p - q| <= radius, with the
// squared distance computed exactly as guidance::squared_distance, so a point at exactly the
// radius is a neighbour and boundary cases compare identically to brute force), results in
// ascending index, the query point itself included when it is indexed.
//
// rebuild() sorts the points into cubic cells of side h >= radius (counting sort, stable: inside a
// cell ascending index); a query visits the 3 x 3 x 3 cells around the query's cell. h is the
// radius inflated by a relative 1e-12 plus 1e-12 of the cloud's coordinate scale, so rounding in
// the cell coordinate floor((p - min) / h) can never put two points within the radius two cells
// apart; when the grid would have more than max(64, 2 N) cells (a sparse cloud, a tiny or an
// infinite radius) h is doubled until it fits: coarser cells only add candidates. Every buffer is
// kept between rebuilds: after the first rebuild of a given size nothing is allocated.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace swarm::guidance {

class CellList {
  public:
    /// Indexes `positions` (world frame, m; copied) for queries with radius <= radius_m.
    /// radius_m may be +inf (one cell); NaN or negative radii give no neighbours in queries.
    void rebuild(std::span<const Eigen::Vector3d> positions, double radius_m);

    /// Indices of the indexed points with |p - q| <= radius_m, ascending; `out` is cleared first.
    /// radius_m must not exceed the rebuild radius (a larger one is answered by a linear scan).
    void radius_query(const Eigen::Vector3d& q, double radius_m,
                      std::vector<std::size_t>& out) const;

    [[nodiscard]] std::size_t size() const noexcept { return points_.size(); }
    /// Side of the cells actually used [m] (>= the rebuild radius).
    [[nodiscard]] double cell_size() const noexcept { return h_; }
    /// Number of cells along x, y, z.
    [[nodiscard]] std::array<std::int64_t, 3> dims() const noexcept { return dims_; }

  private:
    [[nodiscard]] std::int64_t cell_coord(double v, int axis) const noexcept;

    std::vector<Eigen::Vector3d> points_;
    std::vector<std::uint32_t> cell_of_;  // per point: its cell
    std::vector<std::uint32_t> start_;    // per cell + 1: first slot in order_
    std::vector<std::uint32_t> order_;    // point indices sorted by cell, ascending inside a cell
    std::vector<double> sx_, sy_, sz_;    // points_ in the order of order_, by coordinate
    Eigen::Vector3d min_ = Eigen::Vector3d::Zero();
    double h_ = 0.0;
    double radius_ = 0.0;
    std::array<std::int64_t, 3> dims_{0, 0, 0};
};

}  // namespace swarm::guidance
