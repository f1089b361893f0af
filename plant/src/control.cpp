#include "swarm/plant/control.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "swarm/common/error.hpp"

namespace swarm::plant {

namespace {

using Complex = std::complex<double>;
using CMatrix = Eigen::MatrixXcd;

// One block of Lambda: a real pole (one column of X) or a pair sigma +/- i omega (two columns,
// Lambda block [sigma omega; -omega sigma]); (A - lambda I)^-1 B is precomputed.
struct Block {
    Complex lambda;
    bool pair = false;
    CMatrix solve_b;  // n x m
};

std::string str(Complex c) {
    std::ostringstream os;
    os << c.real() << (c.imag() < 0 ? " - " : " + ") << std::abs(c.imag()) << "i";
    return os.str();
}

// Column-normalised X for G; returns false if a column vanishes.
bool build_x(const std::vector<Block>& blocks, const Eigen::MatrixXd& g, Eigen::MatrixXd& x) {
    const Eigen::Index n = g.cols();
    x.resize(blocks.empty() ? 0 : blocks.front().solve_b.rows(), n);
    Eigen::Index col = 0;
    for (const auto& bl : blocks) {
        if (!bl.pair) {
            Eigen::VectorXd v = (bl.solve_b * g.col(col).cast<Complex>()).real();
            const double nv = v.norm();
            if (!(nv > 0.0)) return false;
            x.col(col) = v / nv;
            col += 1;
        } else {
            const Eigen::VectorXcd gamma =
                g.col(col).cast<Complex>() + Complex(0, 1) * g.col(col + 1).cast<Complex>();
            const Eigen::VectorXcd z = bl.solve_b * gamma;
            const double nz = z.norm();
            if (!(nz > 0.0)) return false;
            x.col(col) = z.real() / nz;
            x.col(col + 1) = z.imag() / nz;
            col += 2;
        }
    }
    return true;
}

double condition(const Eigen::MatrixXd& x) {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(x);
    const auto& s = svd.singularValues();
    const double smin = s[s.size() - 1];
    return smin > 0.0 ? s[0] / smin : std::numeric_limits<double>::infinity();
}

}  // namespace

int numerical_rank(const Eigen::MatrixXd& m, double rel_tol) {
    if (m.size() == 0) return 0;
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(m);
    const auto& s = svd.singularValues();
    int r = 0;
    for (Eigen::Index i = 0; i < s.size(); ++i) {
        if (s[i] > rel_tol * s[0]) ++r;
    }
    return r;
}

PolePlacement place_poles(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                          const std::vector<Complex>& poles, std::uint64_t seed) {
    const Eigen::Index n = a.rows();
    const Eigen::Index m = b.cols();
    if (a.cols() != n || b.rows() != n || m < 1) {
        throw ConfigError("pole placement: A must be n x n and B n x m");
    }
    if (static_cast<Eigen::Index>(poles.size()) != n) {
        throw ConfigError("pole placement: " + std::to_string(poles.size()) +
                          " poles requested for a system of order " + std::to_string(n));
    }
    // Controllability by the PBH test at every eigenvalue of A: rank [A - lambda I, B] = n.
    {
        Eigen::EigenSolver<Eigen::MatrixXd> es(a, false);
        const double scale = std::max(a.norm(), b.norm());
        for (Eigen::Index i = 0; i < n; ++i) {
            CMatrix pbh(n, n + m);
            pbh << a.cast<Complex>() - es.eigenvalues()[i] * CMatrix::Identity(n, n),
                b.cast<Complex>();
            Eigen::JacobiSVD<CMatrix> svd(pbh);
            if (svd.singularValues()[n - 1] <= 1e-10 * scale) {
                throw ConfigError("pole placement: (A, B) not controllable at eigenvalue " +
                                  str(es.eigenvalues()[i]));
            }
        }
    }
    // Group the poles into real ones and conjugate pairs.
    std::vector<Block> blocks;
    {
        std::vector<Complex> rest = poles;
        std::sort(rest.begin(), rest.end(), [](Complex p, Complex q) {
            return p.real() != q.real() ? p.real() < q.real() : p.imag() > q.imag();
        });
        std::vector<bool> used(rest.size(), false);
        for (std::size_t i = 0; i < rest.size(); ++i) {
            if (used[i]) continue;
            used[i] = true;
            const double tol = 1e-9 * std::max(1.0, std::abs(rest[i]));
            if (std::abs(rest[i].imag()) <= tol) {
                blocks.push_back({Complex(rest[i].real(), 0.0), false, {}});
                continue;
            }
            bool found = false;
            for (std::size_t j = i + 1; j < rest.size() && !found; ++j) {
                if (!used[j] && std::abs(rest[j] - std::conj(rest[i])) <= tol) {
                    used[j] = true;
                    found = true;
                }
            }
            if (!found) {
                throw ConfigError("pole placement: complex pole " + str(rest[i]) +
                                  " has no conjugate");
            }
            blocks.push_back({Complex(rest[i].real(), std::abs(rest[i].imag())), true, {}});
        }
    }
    const double a_scale = std::max(1.0, a.norm());
    for (auto& bl : blocks) {
        const CMatrix shifted = a.cast<Complex>() - bl.lambda * CMatrix::Identity(n, n);
        Eigen::JacobiSVD<CMatrix> svd(shifted);
        if (svd.singularValues()[n - 1] <= 1e-9 * a_scale) {
            throw ConfigError("pole placement: requested pole " + str(bl.lambda) +
                              " coincides with an open-loop eigenvalue; move it slightly");
        }
        bl.solve_b = shifted.fullPivLu().solve(b.cast<Complex>());
    }

    // Minimise cond(X) over G: random starts, then a (1+1)-ES with the 1/5th success rule.
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    auto random_g = [&] {
        Eigen::MatrixXd g(m, n);
        for (Eigen::Index i = 0; i < g.size(); ++i) g.data()[i] = normal(rng);
        return g;
    };
    Eigen::MatrixXd x;
    Eigen::MatrixXd best_g;
    double best = std::numeric_limits<double>::infinity();
    for (int s = 0; s < 40; ++s) {
        Eigen::MatrixXd g = random_g();
        if (build_x(blocks, g, x)) {
            const double c = condition(x);
            if (c < best) {
                best = c;
                best_g = g;
            }
        }
    }
    if (!std::isfinite(best)) {
        throw ConfigError("pole placement: no non-singular eigenvector matrix found");
    }
    double sigma = 0.3;
    for (int it = 0; it < 1500; ++it) {
        Eigen::MatrixXd g = best_g + sigma * best_g.norm() / std::sqrt(double(best_g.size())) *
                                         random_g();
        if (build_x(blocks, g, x)) {
            const double c = condition(x);
            if (c < best) {
                best = c;
                best_g = g;
                sigma *= 1.5;
                continue;
            }
        }
        sigma *= 0.9;
        sigma = std::max(sigma, 1e-4);
    }
    if (!build_x(blocks, best_g, x)) {
        throw ConfigError("pole placement: degenerate eigenvector matrix");
    }
    // K = G X^-1 (the column normalisation scales G consistently, so recompute G = K X below).
    // Normalised columns: X_n = X D  =>  (A X_n - X_n Lambda) = B G D, so use G D.
    Eigen::MatrixXd g_scaled(m, n);
    {
        Eigen::Index col = 0;
        for (const auto& bl : blocks) {
            if (!bl.pair) {
                const double nv = (bl.solve_b * best_g.col(col).cast<Complex>()).norm();
                g_scaled.col(col) = best_g.col(col) / nv;
                col += 1;
            } else {
                const Eigen::VectorXcd gamma = best_g.col(col).cast<Complex>() +
                                               Complex(0, 1) * best_g.col(col + 1).cast<Complex>();
                const double nz = (bl.solve_b * gamma).norm();
                g_scaled.col(col) = best_g.col(col) / nz;
                g_scaled.col(col + 1) = best_g.col(col + 1) / nz;
                col += 2;
            }
        }
    }
    PolePlacement out;
    out.k = x.transpose().fullPivLu().solve(g_scaled.transpose()).transpose();
    out.eigenvector_condition = best;
    out.requested = poles;

    Eigen::EigenSolver<Eigen::MatrixXd> es(a - b * out.k, false);
    std::vector<Complex> achieved(es.eigenvalues().data(), es.eigenvalues().data() + n);
    std::vector<bool> taken(achieved.size(), false);
    for (const auto& p : poles) {
        std::size_t best_i = 0;
        double best_d = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < achieved.size(); ++i) {
            if (!taken[i] && std::abs(achieved[i] - p) < best_d) {
                best_d = std::abs(achieved[i] - p);
                best_i = i;
            }
        }
        taken[best_i] = true;
        out.achieved.push_back(achieved[best_i]);
        out.max_relative_error = std::max(out.max_relative_error, best_d / std::abs(p));
    }
    return out;
}

ServoDesign design_servo(const std::string& channel, const Eigen::MatrixXd& a,
                         const Eigen::MatrixXd& b, const Eigen::MatrixXd& c,
                         std::vector<std::string> outputs,
                         const std::vector<std::complex<double>>& poles) {
    const Eigen::Index n = a.rows(), m = b.cols(), p = c.rows();
    ServoDesign d;
    d.channel = channel;
    d.a = a;
    d.b = b;
    d.c = c;
    d.outputs = std::move(outputs);
    Eigen::MatrixXd test = Eigen::MatrixXd::Zero(n + p, n + m);
    test.topLeftCorner(n, n) = a;
    test.topRightCorner(n, m) = b;
    test.bottomLeftCorner(p, n) = c;
    d.rank = numerical_rank(test);
    d.rank_required = static_cast<int>(n + p);
    if (d.rank != d.rank_required) {
        throw ConfigError(channel + " controller: rank test of Eq. (30) failed: rank [A B; C 0] = " +
                          std::to_string(d.rank) + " < n + p = " + std::to_string(n + p) +
                          " (the chosen outputs cannot all be held at zero error)");
    }
    d.a_aug = Eigen::MatrixXd::Zero(n + p, n + p);
    d.a_aug.topLeftCorner(n, n) = a;
    d.a_aug.bottomLeftCorner(p, n) = c;
    d.b_aug = Eigen::MatrixXd::Zero(n + p, m);
    d.b_aug.topRows(n) = b;
    try {
        d.placement = place_poles(d.a_aug, d.b_aug, poles);
    } catch (const ConfigError& e) {
        throw ConfigError(channel + " controller: " + e.what());
    }
    d.k1 = d.placement.k.leftCols(n);
    d.k2 = d.placement.k.rightCols(p);
    return d;
}

ServoOutput servo_law(const ServoDesign& d, const Eigen::VectorXd& x, const Eigen::VectorXd& xi,
                      const Eigen::VectorXd& e, const Eigen::VectorXd& lo,
                      const Eigen::VectorXd& hi, bool anti_windup) {
    ServoOutput out;
    const Eigen::VectorXd u = -d.k1 * x - d.k2 * xi;
    out.u = u.cwiseMax(lo).cwiseMin(hi);
    out.xi_dot = e;
    bool freeze = false;
    for (Eigen::Index j = 0; j < u.size(); ++j) {
        const double excess = u[j] - out.u[j];
        if (excess != 0.0 || !std::isfinite(u[j])) {
            out.saturated |= 1U << j;
            const double integral_push = -d.k2.row(j).dot(e);
            if (integral_push * excess > 0.0) freeze = true;
        }
    }
    if (anti_windup && freeze) out.xi_dot.setZero();
    return out;
}

}  // namespace swarm::plant
