#include "swarm/guidance/analysis.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "swarm/guidance/potential.hpp"

namespace swarm::guidance {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Bisection to machine precision on a bracket with f(lo) and f(hi) of opposite sign.
template <class F>
double bisect(F&& f, double lo, double hi) {
    double flo = f(lo);
    for (int it = 0; it < 200; ++it) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        const double fm = f(mid);
        if (fm == 0.0) return mid;
        if ((fm < 0.0) == (flo < 0.0)) {
            lo = mid;
            flo = fm;
        } else {
            hi = mid;
        }
    }
    return 0.5 * (lo + hi);
}

double mu_critical(const PhaseParams& p) {
    if (p.c_e <= 0.0) return std::numeric_limits<double>::infinity();
    return p.c_h * p.l_e / (2.0 * p.c_e);
}

// Non-zero roots s = d^2 of F(s) = s/L_e - ln(1+s)/2 + ln(mu_c/mu), ascending.
std::vector<double> squared_offsets(const PhaseParams& p) {
    std::vector<double> roots;
    if (p.mu <= 0.0 || p.c_e <= 0.0 || p.c_h <= 0.0 || p.l_e <= 0.0) return roots;
    const double log_ratio = std::log(mu_critical(p) / p.mu);
    auto f = [&](double s) { return s / p.l_e - 0.5 * std::log1p(s) + log_ratio; };
    const double s_min = std::max(0.0, p.l_e / 2.0 - 1.0);  // argmin of the convex F on s >= 0
    const double f_min = f(s_min);
    if (f_min > 0.0) return roots;
    if (s_min > 0.0 && f(0.0) > 0.0) roots.push_back(bisect(f, 0.0, s_min));
    if (f_min == 0.0) {
        roots.push_back(s_min);
        return roots;
    }
    double hi = std::max(1.0, 2.0 * s_min);
    while (f(hi) <= 0.0) hi *= 2.0;
    roots.push_back(bisect(f, s_min, hi));
    return roots;
}

}  // namespace

double radial_gradient(double d, const PhaseParams& p) noexcept {
    return d *
           (p.c_h / std::sqrt(d * d + 1.0) - 2.0 * p.mu * p.c_e / p.l_e * std::exp(-d * d / p.l_e));
}

double radial_curvature(double d, const PhaseParams& p) noexcept {
    const double q = d * d + 1.0;
    return p.c_h / (q * std::sqrt(q)) -
           2.0 * p.mu * p.c_e / p.l_e * std::exp(-d * d / p.l_e) * (1.0 - 2.0 * d * d / p.l_e);
}

std::vector<RadialEquilibrium> radial_equilibria(const PhaseParams& p) {
    std::vector<double> offsets = {0.0};
    for (double s : squared_offsets(p)) {
        const double d = std::sqrt(s);
        if (d == 0.0) continue;
        offsets.push_back(d);
        if (p.r - d >= 0.0) offsets.push_back(-d);  // an inner ring needs |x_n| >= 0
    }
    std::sort(offsets.begin(), offsets.end());
    std::vector<RadialEquilibrium> out;
    for (double d : offsets) {
        RadialEquilibrium e;
        e.d = d;
        e.radius = p.r + d;
        e.curvature = radial_curvature(d, p);
        e.stable = e.curvature > 0.0;
        out.push_back(e);
    }
    return out;
}

std::vector<double> stable_radii(const PhaseParams& p) {
    std::vector<double> out;
    for (const auto& e : radial_equilibria(p))
        if (e.stable) out.push_back(e.radius);
    return out;
}

Bifurcation classify_bifurcation(const PhaseParams& p) {
    Bifurcation b;
    b.mu_c = mu_critical(p);
    b.subcritical = p.l_e > 2.0;
    if (b.subcritical && std::isfinite(b.mu_c)) {
        b.mu_sn = b.mu_c * std::sqrt(2.0 / p.l_e) * std::exp(0.5 - 1.0 / p.l_e);
        b.d_sn = std::sqrt(p.l_e / 2.0 - 1.0);
    }
    bool zero_stable = false, other_stable = false;
    for (const auto& e : radial_equilibria(p)) {
        if (!e.stable) continue;
        (e.d == 0.0 ? zero_stable : other_stable) = true;
    }
    if (other_stable) b.regime = zero_stable ? Regime::kHysteresis : Regime::kDoubleRing;
    return b;
}

Bounds compute_bounds(const PhaseParams& p, const BoundLimits& limits) {
    Bounds b;
    b.eq9_hyperbolic = p.c_h;
    b.eq11_exponential =
        std::sqrt(2.0) * std::abs(p.mu) * std::exp(-0.5) * p.c_e / std::sqrt(p.l_e);
    const double reach = 10.0 * std::sqrt(std::max(p.l_e, 1.0)) + 10.0;

    // In-plane radial profile: grid over |x_n| in [0, r + reach]; |U'| -> C_h beyond.
    b.radial_numeric = std::abs(p.c_h);
    constexpr int kRadialSteps = 20000;
    for (int i = 0; i <= kRadialSteps; ++i) {
        const double d = -p.r + (2.0 * p.r + reach) * i / kRadialSteps;
        b.radial_numeric = std::max(b.radial_numeric, std::abs(radial_gradient(d, p)));
    }

    // Full 3-D steering gradient. With k = |k| k^, x_n = rho (cos(phi) k^ + sin(phi) e):
    // grad U^S = U'(rho - r) x^ + C_h sigma / sqrt(sigma^2 + 1) k, sigma = |k| rho cos(phi).
    const double kn = p.k.norm();
    b.eq32_analytic = 2.0 * p.c_h;
    b.eq32_limit = p.c_h * (1.0 + kn);
    if (kn == 0.0) {
        b.eq32_numeric = b.radial_numeric;
    } else {
        const Eigen::Vector3d khat = p.k / kn;
        Eigen::Vector3d e = khat.unitOrthogonal();
        auto grad_norm = [&](double rho, double phi) {
            const double a = radial_gradient(rho - p.r, p);
            const double sigma = kn * rho * std::cos(phi);
            const double bk = p.c_h * sigma / std::sqrt(sigma * sigma + 1.0) * kn;
            return std::sqrt(std::max(0.0, a * a + bk * bk + 2.0 * a * bk * std::cos(phi)));
        };
        const double rho_max = p.r + reach;
        constexpr int kRho = 2000, kPhi = 360;
        double best = -1.0, best_rho = 0.0, best_phi = 0.0;
        for (int i = 1; i <= kRho; ++i) {
            const double rho = rho_max * i / kRho;
            for (int j = 0; j <= kPhi; ++j) {
                const double phi = std::numbers::pi * j / kPhi;
                const double g = grad_norm(rho, phi);
                if (g > best) {
                    best = g;
                    best_rho = rho;
                    best_phi = phi;
                }
            }
        }
        // Refine around the coarse maximum on a finer local grid.
        const double drho = rho_max / kRho, dphi = std::numbers::pi / kPhi;
        const double rho0 = best_rho, phi0 = best_phi;
        for (int i = -100; i <= 100; ++i) {
            const double rho = std::max(1e-9, rho0 + drho * i / 50.0);
            for (int j = -100; j <= 100; ++j) {
                const double phi = std::clamp(phi0 + dphi * j / 50.0, 0.0, std::numbers::pi);
                const double g = grad_norm(rho, phi);
                if (g > best) {
                    best = g;
                    best_rho = rho;
                    best_phi = phi;
                }
            }
        }
        b.eq32_argmax = best_rho * (std::cos(best_phi) * khat + std::sin(best_phi) * e);
        b.eq32_numeric = std::max(best, b.eq32_limit);
    }
    b.eq32_holds = b.eq32_numeric <= b.eq32_analytic + 1e-9;

    const double s = limits.min_separation;
    b.eq13_pair = p.c_r / p.l_r * std::exp(-s / p.l_r);
    b.eq33_allowed = limits.max_speed_dev - 2.0 * p.c_h;
    b.eq34_c_r = p.l_r * b.eq33_allowed / std::exp(-s / p.l_r);
    b.total_analytic = b.eq32_analytic + b.eq13_pair;
    b.total_numeric = b.eq32_numeric + b.eq13_pair;

    // Several neighbours at the minimum separation, mutually at least that far apart.
    const double c60 = 0.5, s60 = std::sqrt(3.0) / 2.0;
    std::vector<Eigen::Vector3d> planar = {Eigen::Vector3d(s, 0, 0),
                                           Eigen::Vector3d(s * c60, s * s60, 0),
                                           Eigen::Vector3d(s * c60, -s * s60, 0)};
    b.repulsion_planar3 = repulsion_velocity(Eigen::Vector3d::Zero(), planar, p).norm();
    std::vector<Eigen::Vector3d> cap = {Eigen::Vector3d(0, 0, s)};
    for (int j = 0; j < 5; ++j) {
        const double az = 2.0 * std::numbers::pi * j / 5.0;
        cap.emplace_back(s * s60 * std::cos(az), s * s60 * std::sin(az), s * c60);
    }
    b.repulsion_cap6 = repulsion_velocity(Eigen::Vector3d::Zero(), cap, p).norm();
    return b;
}

double ring_repulsion(double radius, std::size_t n, const PhaseParams& p) noexcept {
    double f = 0.0;
    for (std::size_t j = 1; j < n; ++j) {
        const double sj =
            std::sin(std::numbers::pi * static_cast<double>(j) / static_cast<double>(n));
        f += p.c_r / p.l_r * std::exp(-2.0 * radius * sj / p.l_r) * sj;
    }
    return f;
}

namespace {

// Root of U'(d) = extra(r + d) searched from the stable offset d0 in the direction the force
// pushes (outward when extra(r + d0) > 0, inward otherwise).
template <class Extra>
double balance_from(const PhaseParams& p, double d0, Extra&& extra) {
    auto g = [&](double d) { return radial_gradient(d, p) - extra(p.r + d); };
    const double g0 = g(d0);
    if (g0 == 0.0) return p.r + d0;
    const double dir = g0 < 0.0 ? 1.0 : -1.0;
    constexpr double kStep = 1e-3;       // [m]
    constexpr double kMaxShift = 100.0;  // [m]
    double lo = d0;
    for (double s = kStep; s <= kMaxShift; s += kStep) {
        const double hi = d0 + dir * s;
        if (p.r + hi < 0.0) break;
        if ((g(hi) < 0.0) != (g0 < 0.0)) return p.r + bisect(g, std::min(lo, hi), std::max(lo, hi));
        lo = hi;
    }
    return kNaN;
}

}  // namespace

double ring_on_ring_repulsion(double ra, double rb, std::size_t n_b,
                              const PhaseParams& p) noexcept {
    if (n_b == 0) return 0.0;
    constexpr int kQuad = 720;  // periodic trapezoid: spectrally accurate
    double sum = 0.0;
    for (int q = 0; q < kQuad; ++q) {
        const double th = 2.0 * std::numbers::pi * q / kQuad;
        const double dist =
            std::sqrt(std::max(0.0, ra * ra + rb * rb - 2.0 * ra * rb * std::cos(th)));
        if (dist <= 0.0) continue;
        sum += p.c_r / p.l_r * std::exp(-dist / p.l_r) * (ra - rb * std::cos(th)) / dist;
    }
    return static_cast<double>(n_b) * sum / kQuad;
}

std::vector<double> concentric_ring_radii(const PhaseParams& p, std::span<const std::size_t> counts,
                                          std::span<const double> d0) {
    const std::size_t m = std::min(counts.size(), d0.size());
    std::vector<double> radius(m);
    for (std::size_t a = 0; a < m; ++a) radius[a] = p.r + d0[a];
    for (int it = 0; it < 200; ++it) {
        double change = 0.0;
        for (std::size_t a = 0; a < m; ++a) {
            auto extra = [&](double ra) {
                double f = ring_repulsion(ra, counts[a], p);
                for (std::size_t b = 0; b < m; ++b)
                    if (b != a) f += ring_on_ring_repulsion(ra, radius[b], counts[b], p);
                return f;
            };
            // The first pass scans from the equilibrium d0; later passes from the previous
            // pass's root, which moves little: a few millimetre steps instead of the whole scan
            // (200 passes x up to 1e5 steps of a 720-point quadrature took minutes at 50 agents).
            const double next = balance_from(p, it == 0 ? d0[a] : radius[a] - p.r, extra);
            if (!std::isfinite(next)) {
                radius[a] = kNaN;
                return radius;
            }
            change = std::max(change, std::abs(next - radius[a]));
            radius[a] = next;
        }
        if (change < 1e-12) break;
    }
    return radius;
}

double uniform_ring_radius(const PhaseParams& p, std::size_t n, double d0) {
    if (n < 2) return p.r + d0;
    auto g = [&](double d) { return radial_gradient(d, p) - ring_repulsion(p.r + d, n, p); };
    constexpr double kStep = 1e-3;       // [m]
    constexpr double kMaxShift = 100.0;  // [m]
    double lo = d0;
    double glo = g(lo);
    if (glo >= 0.0) return p.r + d0;
    for (double hi = d0 + kStep; hi <= d0 + kMaxShift; hi += kStep) {
        const double ghi = g(hi);
        if (ghi >= 0.0) return p.r + bisect(g, lo, hi);
        lo = hi;
        glo = ghi;
    }
    return kNaN;
}

RingStability uniform_ring_stability(const PhaseParams& p, std::size_t n) {
    RingStability st;
    st.radius = uniform_ring_radius(p, n);
    if (n < 2 || p.k.norm() == 0.0 || !std::isfinite(st.radius)) {
        st.growth_rate = kNaN;
        return st;
    }
    PhaseParams q = p;
    q.u_x = 0.0;
    const Eigen::Vector3d k = p.k.normalized();
    const Eigen::Vector3d e1 = k.unitOrthogonal(), e2 = k.cross(e1);
    std::vector<Eigen::Vector3d> x(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double a = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
        x[i] = st.radius * (std::cos(a) * e1 + std::sin(a) * e2);
    }
    const auto dim = static_cast<Eigen::Index>(3 * n);
    Eigen::MatrixXd jac(dim, dim);
    const double h = 1e-5;  // [m]
    for (std::size_t j = 0; j < n; ++j) {
        for (int c = 0; c < 3; ++c) {
            std::vector<Eigen::Vector3d> xp = x, xm = x;
            xp[j][c] += h;
            xm[j][c] -= h;
            for (std::size_t i = 0; i < n; ++i) {
                const Eigen::Vector3d dv = (velocity_field(xp[i], Eigen::Vector3d::Zero(), xp, q) -
                                            velocity_field(xm[i], Eigen::Vector3d::Zero(), xm, q)) /
                                           (2.0 * h);
                jac.block<3, 1>(static_cast<Eigen::Index>(3 * i),
                                static_cast<Eigen::Index>(3 * j) + c) = dv;
            }
        }
    }
    const Eigen::MatrixXd sym = 0.5 * (jac + jac.transpose());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(sym, Eigen::EigenvaluesOnly);
    st.growth_rate = solver.eigenvalues().maxCoeff();
    st.stable = st.growth_rate <= 1e-6;
    return st;
}

namespace {

template <class... Args>
std::string fmt(const char* f, Args... args) {
    char buf[512];
    std::snprintf(buf, sizeof buf, f, args...);
    return buf;
}

}  // namespace

PhaseAnalysis analyse_phase(const PhaseParams& p, std::size_t n_agents, const BoundLimits& limits) {
    PhaseAnalysis a;
    a.equilibria = radial_equilibria(p);
    a.bifurcation = classify_bifurcation(p);
    a.bounds = compute_bounds(p, limits);
    bool zero_stable = false;
    for (const auto& e : a.equilibria) zero_stable = zero_stable || (e.d == 0.0 && e.stable);
    a.ring_radius = zero_stable ? uniform_ring_radius(p, n_agents, 0.0) : kNaN;
    a.ring_stability.growth_rate = kNaN;
    if (zero_stable && p.k.norm() > 0.0 && n_agents >= 2 && n_agents <= 200 &&
        std::isfinite(a.ring_radius))
        a.ring_stability = uniform_ring_stability(p, n_agents);
    auto& w = a.warnings;
    const auto& b = a.bounds;
    const auto& bf = a.bifurcation;
    if (bf.subcritical && p.mu > 0.0)
        w.push_back(
            fmt("subcritical pitchfork (L_e = %.3g > 2): double rings exist from "
                "mu_sn = %.4f, the d = 0 ring is stable up to mu_c = %.4f",
                p.l_e, bf.mu_sn, bf.mu_c));
    if (bf.regime == Regime::kHysteresis)
        w.push_back(
            fmt("mu = %.4g lies in the hysteresis interval (%.4f, %.4f): single and "
                "double ring are both stable, the pattern depends on the history",
                p.mu, bf.mu_sn, bf.mu_c));
    if (p.mu > 0.0 && bf.regime == Regime::kSingleRing)
        w.push_back(fmt("mu = %.4g > 0 but below the pitchfork (%s = %.4f): no double ring", p.mu,
                        bf.subcritical ? "mu_sn" : "mu_c", bf.subcritical ? bf.mu_sn : bf.mu_c));
    for (const auto& s : squared_offsets(p))
        if (std::sqrt(s) > p.r)
            w.push_back(
                fmt("the inner equilibrium r - %.4f m would have |x_n| < 0: "
                    "no inner ring",
                    std::sqrt(s)));
    const double kn = p.k.norm();
    if (kn > 0.0 && std::abs(kn - 1.0) > 1e-9)
        w.push_back(
            fmt("|k| = %.4g != 1: Eq. (32) assumes |k| = 1 (limit C_h (1 + |k|) = "
                "%.4f m/s)",
                kn, b.eq32_limit));
    if (!b.eq32_holds)
        w.push_back(
            fmt("Eq. (32) violated: numerical sup |grad U^S| = %.4f m/s > 2 C_h = "
                "%.4f m/s (at |x_n| = %.3f m, |sigma| = %.3f m)",
                b.eq32_numeric, b.eq32_analytic, b.eq32_argmax.norm(),
                std::abs(p.k.dot(b.eq32_argmax))));
    if (b.eq33_allowed <= 0.0)
        w.push_back(fmt("Eq. (33): 2 C_h = %.4f m/s alone reaches |xdot_d|max = %.4f m/s",
                        2.0 * p.c_h, limits.max_speed_dev));
    if (p.c_r > b.eq34_c_r)
        w.push_back(
            fmt("C_r = %.4g exceeds Eq. (34)'s %.4f: the pair bound Eq. (13) = %.4f m/s "
                "> Eq. (33) allowance %.4f m/s",
                p.c_r, b.eq34_c_r, b.eq13_pair, b.eq33_allowed));
    if (b.total_numeric > limits.max_speed_dev)
        w.push_back(fmt("sup |grad U^S| + Eq. (13) = %.4f m/s > |xdot_d|max = %.4f m/s",
                        b.total_numeric, limits.max_speed_dev));
    if (b.eq32_numeric + b.repulsion_planar3 > limits.max_speed_dev)
        w.push_back(
            fmt("three neighbours at |x_ij|min = %.3g m push %.4f m/s (Eq. 13 bounds one "
                "pair): with steering up to %.4f m/s",
                limits.min_separation, b.repulsion_planar3, b.eq32_numeric + b.repulsion_planar3));
    if (std::isfinite(a.ring_stability.growth_rate) && !a.ring_stability.stable)
        w.push_back(
            fmt("a uniform ring of %zu agents (radius %.4f m) is unstable (growth rate "
                "%.3g 1/s): repulsion makes it buckle, expect no single ring",
                n_agents, a.ring_stability.radius, a.ring_stability.growth_rate));
    if (zero_stable && kn > 0.0 && !std::isfinite(a.ring_radius))
        w.push_back(
            fmt("no force balance for a uniform ring of %zu agents: repulsion exceeds "
                "the steering pull",
                n_agents));
    return a;
}

}  // namespace swarm::guidance
