#include "swarm/guidance/metrics.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "swarm/guidance/analysis.hpp"
#include "swarm/guidance/neighbours.hpp"
#include "swarm/guidance/potential.hpp"

namespace swarm::guidance {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Above this size the dense Laplacian eigenproblem (O(N^3)) is skipped: connectivity is NaN.
constexpr std::size_t kMaxDenseLaplacian = 1500;

Eigen::Vector3d u_c(const PhaseParams& p) { return {p.u_x, 0.0, 0.0}; }

std::vector<Eigen::Vector3d> relative(const Frame& f) {
    std::vector<Eigen::Vector3d> xn(f.position.size());
    for (std::size_t i = 0; i < xn.size(); ++i) xn[i] = f.position[i] - f.origin;
    return xn;
}

double min_distance_to(const std::vector<double>& values, double x) {
    double best = kInf;
    for (double v : values) best = std::min(best, std::abs(x - v));
    return best;
}

struct SeparationStats {
    double min_separation = kInf;
    int violations = 0;  // unordered pairs closer than the safety distance
};

SeparationStats separation(const Frame& f, double safety_distance, NeighbourIndex& index,
                           std::vector<std::size_t>& scratch) {
    SeparationStats s;
    const std::size_t n = f.position.size();
    if (n < 2) return s;
    index.rebuild(f.position);
    for (std::size_t i = 0; i < n; ++i) {
        s.min_separation = std::min(s.min_separation, index.nearest_other_distance(i));
        if (safety_distance > 0.0) {
            // Open ball: a pair exactly at the safety distance is not a violation.
            index.radius_query(f.position[i], safety_distance, scratch);
            for (std::size_t j : scratch)
                if (j > i && (f.position[i] - f.position[j]).norm() < safety_distance)
                    ++s.violations;
        }
    }
    return s;
}

// Phase-end SwarmLab metrics; index holds the frame's positions.
void swarm_lab(const Frame& f, const MetricsOptions& o, const NeighbourIndex& index,
               PhaseMetrics& m) {
    const std::size_t n = f.position.size();
    if (n < 2) {
        m.order = m.safety = m.union_ = 1.0;
        m.connectivity = 0.0;
        m.mean_neighbours = 0.0;
        return;
    }
    const double pairs = static_cast<double>(n) * static_cast<double>(n - 1);
    double order = 0.0;
    std::vector<Eigen::Vector3d> dir;
    for (const auto& v : f.velocity)
        if (v.norm() > 0.0) dir.push_back(v.normalized());
    const Eigen::Vector3d sum = std::accumulate(dir.begin(), dir.end(),
                                                Eigen::Vector3d(Eigen::Vector3d::Zero()));
    // sum_{i != j} vi.vj = |sum vi|^2 - sum |vi|^2
    order = (sum.squaredNorm() - static_cast<double>(dir.size())) / pairs;
    m.order = order;

    std::vector<std::size_t> nb;
    std::vector<std::size_t> parent(n);
    std::iota(parent.begin(), parent.end(), std::size_t{0});
    auto find = [&](std::size_t a) {
        while (parent[a] != a) a = parent[a] = parent[parent[a]];
        return a;
    };
    double close_pairs = 0.0, degree_sum = 0.0;
    const bool dense = n <= kMaxDenseLaplacian;
    Eigen::MatrixXd adjacency;
    if (dense) adjacency = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n),
                                                 static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i) {
        index.radius_query(f.position[i], o.safety_distance, nb);
        for (std::size_t j : nb)
            if (j != i && (f.position[i] - f.position[j]).norm() < o.safety_distance)
                close_pairs += 1.0;
        index.radius_query(f.position[i], o.sensing_radius, nb);
        for (std::size_t j : nb) {
            if (j == i) continue;
            degree_sum += 1.0;
            parent[find(i)] = find(j);
            if (dense)
                adjacency(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = 1.0;
        }
    }
    m.safety = 1.0 - close_pairs / pairs;
    std::size_t components = 0;
    for (std::size_t i = 0; i < n; ++i) components += find(i) == i;
    m.union_ = 1.0 - static_cast<double>(components - 1) / static_cast<double>(n - 1);
    m.mean_neighbours = degree_sum / static_cast<double>(n);
    m.connectivity = dense ? algebraic_connectivity(adjacency) : kNaN;
}

bool frame_in_window(double t, std::size_t w, std::span<const PhaseWindow> phases) {
    const auto& win = phases[w];
    if (t >= win.t_start && t < win.t_end) return true;
    if (t != win.t_end) return false;
    for (const auto& other : phases)
        if (other.t_start == win.t_end) return false;
    return true;
}

}  // namespace

std::vector<double> expected_radii(const PhaseParams& p, std::span<const double> agent_radii) {
    std::vector<RadialEquilibrium> stable;
    for (const auto& e : radial_equilibria(p))
        if (e.stable) stable.push_back(e);
    std::vector<double> out;
    if (p.k.norm() == 0.0 || agent_radii.empty()) {
        for (const auto& e : stable) out.push_back(e.radius);
        return out;
    }
    std::vector<std::size_t> counts(stable.size(), 0);
    for (double rho : agent_radii) {
        std::size_t best = 0;
        for (std::size_t m = 1; m < stable.size(); ++m)
            if (std::abs(rho - stable[m].radius) < std::abs(rho - stable[best].radius)) best = m;
        ++counts[best];
    }
    std::vector<std::size_t> occupied_counts;
    std::vector<double> occupied_d0;
    for (std::size_t m = 0; m < stable.size(); ++m) {
        if (counts[m] == 0) continue;
        occupied_counts.push_back(counts[m]);
        occupied_d0.push_back(stable[m].d);
    }
    const auto radii = concentric_ring_radii(p, occupied_counts, occupied_d0);
    for (std::size_t m = 0; m < radii.size(); ++m)
        out.push_back(std::isfinite(radii[m]) ? radii[m] : p.r + occupied_d0[m]);
    std::sort(out.begin(), out.end());
    return out;
}

double algebraic_connectivity(const Eigen::MatrixXd& adjacency) {
    const Eigen::Index n = adjacency.rows();
    if (n < 2 || adjacency.cols() != n) return 0.0;
    Eigen::MatrixXd lap = -adjacency;
    lap.diagonal().setZero();
    for (Eigen::Index i = 0; i < n; ++i) lap(i, i) = -lap.row(i).sum();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(lap, Eigen::EigenvaluesOnly);
    const double l2 = solver.eigenvalues()(1);  // ascending; lambda_1 = 0
    return std::max(0.0, l2);
}

double algebraic_connectivity(std::span<const Eigen::Vector3d> positions, double radius) {
    const auto n = static_cast<Eigen::Index>(positions.size());
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
    for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index j = i + 1; j < n; ++j)
            if ((positions[static_cast<std::size_t>(i)] - positions[static_cast<std::size_t>(j)])
                    .norm() <= radius)
                a(i, j) = a(j, i) = 1.0;
    return algebraic_connectivity(a);
}

std::vector<Ring> find_rings(std::span<const Eigen::Vector3d> xn, const Eigen::Vector3d& k,
                             double ring_gap) {
    std::vector<Ring> rings;
    if (xn.empty()) return rings;
    std::vector<std::size_t> order(xn.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return xn[a].norm() < xn[b].norm(); });
    auto close_ring = [&](std::size_t begin, std::size_t end) {
        Ring ring;
        Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
        double sum = 0.0;
        for (std::size_t q = begin; q < end; ++q) {
            const auto& x = xn[order[q]];
            sum += x.norm();
            scatter += x * x.transpose();
        }
        ring.count = static_cast<int>(end - begin);
        ring.radius = sum / static_cast<double>(ring.count);
        ring.spread = xn[order[end - 1]].norm() - xn[order[begin]].norm();
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
        Eigen::Vector3d nrm = solver.eigenvectors().col(0);  // smallest eigenvalue
        if (k.norm() > 0.0) {
            if (nrm.dot(k) < 0.0) nrm = -nrm;
        } else {
            Eigen::Index big = 0;
            nrm.cwiseAbs().maxCoeff(&big);
            if (nrm[big] < 0.0) nrm = -nrm;
        }
        ring.normal = nrm.normalized();
        rings.push_back(ring);
    };
    std::size_t begin = 0;
    for (std::size_t q = 1; q < order.size(); ++q) {
        if (xn[order[q]].norm() - xn[order[q - 1]].norm() > ring_gap) {
            close_ring(begin, q);
            begin = q;
        }
    }
    close_ring(begin, order.size());
    return rings;
}

RunMetrics compute_metrics(std::span<const Frame> frames, std::span<const PhaseWindow> phases,
                           const MetricsOptions& o) {
    for (std::size_t f = 0; f < frames.size(); ++f) {
        const auto& fr = frames[f];
        if (fr.position.size() != fr.velocity.size() ||
            (!fr.ids.empty() && fr.ids.size() != fr.position.size()))
            throw std::invalid_argument("compute_metrics: frame " + std::to_string(f) + " (t=" +
                                        std::to_string(fr.t) +
                                        "): ids/position/velocity sizes differ");
    }
    RunMetrics run;
    NeighbourIndex index;
    std::vector<std::size_t> scratch;

    // Per-frame separation is shared by the phases and the global metrics.
    std::vector<SeparationStats> sep(frames.size());
    for (std::size_t f = 0; f < frames.size(); ++f)
        sep[f] = separation(frames[f], o.safety_distance, index, scratch);

    std::vector<int> phase_of(frames.size(), -1);
    for (std::size_t w = 0; w < phases.size(); ++w) {
        PhaseMetrics m;
        const auto& win = phases[w];
        const PhaseParams& p = win.params;
        m.name = win.name;
        m.t_start = win.t_start;
        m.t_end = win.t_end;
        m.min_separation = kInf;
        std::vector<std::size_t> in;
        for (std::size_t f = 0; f < frames.size(); ++f)
            if (frame_in_window(frames[f].t, w, phases)) in.push_back(f);
        m.frames = static_cast<int>(in.size());
        if (in.empty()) {
            m.energy_start = m.energy_end = m.max_abs_sigma = kNaN;
            m.order = m.safety = m.union_ = m.connectivity = m.mean_neighbours = kNaN;
            m.max_radius_error = kNaN;
            run.phases.push_back(m);
            continue;
        }
        for (std::size_t f : in) phase_of[f] = static_cast<int>(w);
        const Frame& first = frames[in.front()];
        const Frame& last = frames[in.back()];
        std::vector<double> end_radii;
        for (const auto& x : last.position) end_radii.push_back((x - last.origin).norm());
        m.expected_radii = expected_radii(p, end_radii);
        m.equilibrium_radii = stable_radii(p);
        const bool ring = p.k.norm() > 0.0;

        std::vector<bool> holds(in.size());
        for (std::size_t q = 0; q < in.size(); ++q) {
            const Frame& fr = frames[in[q]];
            bool ok = true;
            for (std::size_t i = 0; i < fr.position.size(); ++i) {
                const Eigen::Vector3d xn = fr.position[i] - fr.origin;
                const double dev = (fr.velocity[i] - u_c(p)).norm();
                m.max_speed_dev = std::max(m.max_speed_dev, dev);
                if (dev > o.speed_tol) ok = false;
                if (ring && std::abs(p.k.dot(xn)) > o.sigma_tol) ok = false;
                if (min_distance_to(m.expected_radii, xn.norm()) > o.radius_tol) ok = false;
            }
            holds[q] = ok;
            m.min_separation = std::min(m.min_separation, sep[in[q]].min_separation);
            m.separation_violations += sep[in[q]].violations;
        }
        if (holds.back()) {
            std::size_t q = holds.size() - 1;
            while (q > 0 && holds[q - 1]) --q;
            m.converged = true;
            m.t_converge = frames[in[q]].t;
        }

        const auto xn_end = relative(last);
        m.rings = find_rings(xn_end, p.k, o.ring_gap);
        m.max_abs_sigma = 0.0;
        m.max_radius_error = 0.0;
        for (const auto& x : xn_end) {
            if (ring) m.max_abs_sigma = std::max(m.max_abs_sigma, std::abs(p.k.dot(x)));
            m.max_radius_error =
                std::max(m.max_radius_error, min_distance_to(m.expected_radii, x.norm()));
        }
        m.energy_start = swarm_energy(first.position, first.origin, p);
        m.energy_end = swarm_energy(last.position, last.origin, p);
        index.rebuild(last.position);
        swarm_lab(last, o, index, m);
        run.phases.push_back(m);
    }

    GlobalMetrics& g = run.global;
    g.min_separation = g.min_separation_after_1s = kInf;
    const double t_settled = frames.empty() ? 0.0 : frames.front().t + o.settle_after;
    for (std::size_t f = 0; f < frames.size(); ++f) {
        const Frame& fr = frames[f];
        g.min_separation = std::min(g.min_separation, sep[f].min_separation);
        if (fr.t >= t_settled)
            g.min_separation_after_1s = std::min(g.min_separation_after_1s, sep[f].min_separation);
        const Eigen::Vector3d uc =
            phase_of[f] >= 0 ? u_c(phases[static_cast<std::size_t>(phase_of[f])].params)
                             : Eigen::Vector3d::Zero();
        for (const auto& v : fr.velocity) {
            g.max_speed = std::max(g.max_speed, v.norm());
            g.max_speed_dev = std::max(g.max_speed_dev, (v - uc).norm());
        }
    }
    return run;
}

}  // namespace swarm::guidance
