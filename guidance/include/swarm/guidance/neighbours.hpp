#pragma once
// Fixed-radius neighbour search over agent positions (sensing graph of the repulsion, Eq. 12).
//
// A KD-tree (nanoflann, L2 metric) over a copy of the positions. nanoflann's L2 metric works on
// SQUARED distances; this class converts at its boundary, so every radius here is in metres.
// The ball is closed: a point at distance exactly radius_m is a neighbour. The query point itself
// is returned when it is one of the indexed points (distance 0). An infinite radius returns every
// index without touching the tree. Rebuilding is O(N log N) and meant to run once per step.

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

namespace swarm::guidance {

class NeighbourIndex {
public:
    NeighbourIndex();
    ~NeighbourIndex();
    NeighbourIndex(NeighbourIndex&&) noexcept;
    NeighbourIndex& operator=(NeighbourIndex&&) noexcept;
    NeighbourIndex(const NeighbourIndex&) = delete;
    NeighbourIndex& operator=(const NeighbourIndex&) = delete;

    /// Replaces the indexed points (world frame, m) and rebuilds the tree.
    void rebuild(std::span<const Eigen::Vector3d> positions);

    /// Indices of the indexed points with |p - q| <= radius_m, ascending. `out` is cleared first.
    /// radius_m < 0 or NaN gives no neighbours; +inf gives all points.
    void radius_query(const Eigen::Vector3d& q, double radius_m,
                      std::vector<std::size_t>& out) const;

    /// Distance from indexed point i to the nearest other indexed point [m]; +inf if size() < 2.
    [[nodiscard]] double nearest_other_distance(std::size_t i) const;

    /// Number of indexed points.
    [[nodiscard]] std::size_t size() const noexcept;

    /// The indexed points (the copy made by the last rebuild).
    [[nodiscard]] std::span<const Eigen::Vector3d> points() const noexcept;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// Reference for tests: same contract as NeighbourIndex::radius_query by linear scan.
void brute_force_radius(std::span<const Eigen::Vector3d> points, const Eigen::Vector3d& q,
                        double radius_m, std::vector<std::size_t>& out);

/// Squared distance as the KD-tree computes it (sum over x, y, z of diff^2, in that order), so
/// that boundary cases compare identically [m^2].
[[nodiscard]] inline double squared_distance(const Eigen::Vector3d& a,
                                             const Eigen::Vector3d& b) noexcept {
    double s = 0.0;
    for (int k = 0; k < 3; ++k) {
        const double d = a[k] - b[k];
        s += d * d;
    }
    return s;
}

}  // namespace swarm::guidance
