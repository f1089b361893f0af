#include "swarm/guidance/cell_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "swarm/guidance/neighbours.hpp"

namespace swarm::guidance {

void CellList::rebuild(std::span<const Eigen::Vector3d> positions, double radius_m) {
    points_.assign(positions.begin(), positions.end());
    const std::size_t n = points_.size();
    radius_ = radius_m;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d hi = -lo;
    for (const auto& p : points_) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    if (n == 0) lo = hi = Eigen::Vector3d::Zero();
    min_ = lo;
    const Eigen::Vector3d extent = hi - lo;
    const double scale =
        std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff()) + extent.maxCoeff();
    // See the header: the margin keeps points within the radius in adjacent cells despite the
    // rounding of (p - min) / h.
    double h = std::max(radius_m, 0.0) * (1.0 + 1e-12) + 1e-12 * scale;
    if (!(h > 0.0)) h = std::numeric_limits<double>::min();
    if (!std::isfinite(scale) || std::isnan(radius_m)) h = std::numeric_limits<double>::infinity();
    const double limit = std::max(64.0, 2.0 * static_cast<double>(n));
    for (;;) {
        double cells = 1.0;
        for (int a = 0; a < 3; ++a) cells *= std::floor(extent[a] / h) + 1.0;
        if (cells <= limit) break;
        h *= 2.0;
    }
    h_ = h;
    for (int a = 0; a < 3; ++a) dims_[a] = static_cast<std::int64_t>(std::floor(extent[a] / h)) + 1;

    const auto ncell = static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2]);
    start_.assign(ncell + 1, 0);
    cell_of_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const auto& p = points_[i];
        const auto c = static_cast<std::uint32_t>(
            (cell_coord(p.z(), 2) * dims_[1] + cell_coord(p.y(), 1)) * dims_[0] +
            cell_coord(p.x(), 0));
        cell_of_[i] = c;
        ++start_[c + 1];
    }
    for (std::size_t c = 0; c < ncell; ++c) start_[c + 1] += start_[c];
    // Counting sort, stable in i: inside a cell the indices ascend. start_[c] is used as the
    // fill cursor of cell c and restored afterwards.
    order_.resize(n);
    sx_.resize(n);
    sy_.resize(n);
    sz_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t slot = start_[cell_of_[i]]++;
        order_[slot] = static_cast<std::uint32_t>(i);
        sx_[slot] = points_[i].x();
        sy_[slot] = points_[i].y();
        sz_[slot] = points_[i].z();
    }
    for (std::size_t c = ncell; c > 0; --c) start_[c] = start_[c - 1];
    start_[0] = 0;
}

std::int64_t CellList::cell_coord(double v, int axis) const noexcept {
    const double u = std::floor((v - min_[axis]) / h_);
    if (!(u > 0.0)) return 0;  // also NaN
    const auto top = static_cast<double>(dims_[static_cast<std::size_t>(axis)] - 1);
    return u >= top ? dims_[static_cast<std::size_t>(axis)] - 1 : static_cast<std::int64_t>(u);
}

void CellList::radius_query(const Eigen::Vector3d& q, double radius_m,
                            std::vector<std::size_t>& out) const {
    out.clear();
    const std::size_t n = points_.size();
    if (n == 0 || !(radius_m >= 0.0)) return;
    const double r2 = radius_m * radius_m;
    if (!(radius_m <= radius_)) {  // outside the contract: still correct
        for (std::size_t i = 0; i < n; ++i) {
            if (squared_distance(points_[i], q) <= r2) out.push_back(i);
        }
        return;
    }
    const std::int64_t cx = cell_coord(q.x(), 0);
    const std::int64_t cy = cell_coord(q.y(), 1);
    const std::int64_t cz = cell_coord(q.z(), 2);
    const std::int64_t x0 = std::max<std::int64_t>(cx - 1, 0);
    const std::int64_t x1 = std::min<std::int64_t>(cx + 1, dims_[0] - 1);
    const std::int64_t z0 = std::max<std::int64_t>(cz - 1, 0);
    const std::int64_t z1 = std::min<std::int64_t>(cz + 1, dims_[2] - 1);
    const std::int64_t y0 = std::max<std::int64_t>(cy - 1, 0);
    const std::int64_t y1 = std::min<std::int64_t>(cy + 1, dims_[1] - 1);
    // Cells x0..x1 of a row are contiguous in the sorted order: at most 9 slot ranges. The
    // candidates are written without a branch (the test result advances the cursor), into `out`
    // sized for all of them first.
    std::uint32_t begin[9], end[9];
    int rows = 0;
    std::size_t candidates = 0;
    for (std::int64_t z = z0; z <= z1; ++z) {
        for (std::int64_t y = y0; y <= y1; ++y, ++rows) {
            const std::int64_t row = (z * dims_[1] + y) * dims_[0];
            begin[rows] = start_[static_cast<std::size_t>(row + x0)];
            end[rows] = start_[static_cast<std::size_t>(row + x1 + 1)];
            candidates += end[rows] - begin[rows];
        }
    }
    out.resize(candidates);
    std::size_t* dst = out.data();
    std::size_t found = 0;
    for (int r = 0; r < rows; ++r) {
        for (std::uint32_t slot = begin[r]; slot < end[r]; ++slot) {
            // squared_distance's order: ((dx^2 + dy^2) + dz^2).
            const double dx = sx_[slot] - q.x();
            const double dy = sy_[slot] - q.y();
            const double dz = sz_[slot] - q.z();
            dst[found] = order_[slot];
            found += (dx * dx + dy * dy) + dz * dz <= r2 ? 1 : 0;
        }
    }
    out.resize(found);
    std::sort(out.begin(), out.end());
}

}  // namespace swarm::guidance
