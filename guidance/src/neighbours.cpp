#include "swarm/guidance/neighbours.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>
#include <numeric>

namespace swarm::guidance {

namespace {

struct PointCloud {
    std::vector<Eigen::Vector3d> pts;
    [[nodiscard]] std::size_t kdtree_get_point_count() const { return pts.size(); }
    [[nodiscard]] double kdtree_get_pt(std::size_t idx, std::size_t dim) const {
        return pts[idx][static_cast<Eigen::Index>(dim)];
    }
    template <class BBox>
    bool kdtree_get_bbox(BBox& /*bb*/) const {
        return false;
    }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<
    nanoflann::L2_Simple_Adaptor<double, PointCloud>, PointCloud, 3, std::uint32_t>;

// Collects indices with squared distance <= r2 (closed ball). nanoflann accepts a leaf point only
// when dist < worstDist() and prunes cells whose incrementally-updated squared distance exceeds
// worstDist(); both are slightly inflated so that rounding never drops a boundary point, and the
// exact test happens here.
class ClosedBallResult {
public:
    ClosedBallResult(double r2, std::vector<std::size_t>& out)
        : r2_(r2), worst_(r2 * (1.0 + 1e-12) + std::numeric_limits<double>::min()), out_(out) {}
    void init() {}
    void clear() { out_.clear(); }
    [[nodiscard]] std::size_t size() const { return out_.size(); }
    [[nodiscard]] bool full() const { return true; }
    bool addPoint(double dist, std::uint32_t index) {
        if (dist <= r2_) out_.push_back(index);
        return true;
    }
    [[nodiscard]] double worstDist() const { return worst_; }

private:
    double r2_;
    double worst_;
    std::vector<std::size_t>& out_;
};

}  // namespace

struct NeighbourIndex::Impl {
    PointCloud cloud;
    // The tree keeps a reference to `cloud`; Impl lives on the heap so moves keep it valid.
    Tree tree{3, cloud,
              nanoflann::KDTreeSingleIndexAdaptorParams(
                  10, nanoflann::KDTreeSingleIndexAdaptorFlags::SkipInitialBuildIndex)};
};

NeighbourIndex::NeighbourIndex() : impl_(std::make_unique<Impl>()) {}
NeighbourIndex::~NeighbourIndex() = default;
NeighbourIndex::NeighbourIndex(NeighbourIndex&&) noexcept = default;
NeighbourIndex& NeighbourIndex::operator=(NeighbourIndex&&) noexcept = default;

void NeighbourIndex::rebuild(std::span<const Eigen::Vector3d> positions) {
    impl_->cloud.pts.assign(positions.begin(), positions.end());
    impl_->tree.buildIndex();
}

void NeighbourIndex::radius_query(const Eigen::Vector3d& q, double radius_m,
                                  std::vector<std::size_t>& out) const {
    out.clear();
    const std::size_t n = impl_->cloud.pts.size();
    if (n == 0 || !(radius_m >= 0.0)) return;
    if (std::isinf(radius_m)) {
        out.resize(n);
        std::iota(out.begin(), out.end(), std::size_t{0});
        return;
    }
    ClosedBallResult result(radius_m * radius_m, out);
    const double query[3] = {q.x(), q.y(), q.z()};
    impl_->tree.findNeighbors(result, query, nanoflann::SearchParams(32, 0.0F, false));
    std::sort(out.begin(), out.end());
}

double NeighbourIndex::nearest_other_distance(std::size_t i) const {
    const auto& pts = impl_->cloud.pts;
    if (pts.size() < 2 || i >= pts.size()) return std::numeric_limits<double>::infinity();
    std::uint32_t idx[2];
    double d2[2];
    const double query[3] = {pts[i].x(), pts[i].y(), pts[i].z()};
    const auto found = impl_->tree.knnSearch(query, 2, idx, d2);
    if (found < 2) return std::numeric_limits<double>::infinity();
    // With coincident points the first hit may be another index; either way d2 is the answer.
    return std::sqrt(idx[0] == i ? d2[1] : d2[0]);
}

std::size_t NeighbourIndex::size() const noexcept { return impl_->cloud.pts.size(); }

std::span<const Eigen::Vector3d> NeighbourIndex::points() const noexcept {
    return impl_->cloud.pts;
}

void brute_force_radius(std::span<const Eigen::Vector3d> points, const Eigen::Vector3d& q,
                        double radius_m, std::vector<std::size_t>& out) {
    out.clear();
    if (!(radius_m >= 0.0)) return;
    const double r2 = radius_m * radius_m;  // inf stays inf
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (squared_distance(points[i], q) <= r2) out.push_back(i);
    }
}

}  // namespace swarm::guidance
