#pragma once
// MIMO pole placement and the robust servo controller of Section IV.B (Eqs. 26-31).
//
// Servo design: for a plant xdot = A x + B u, y = C x (n states, m inputs, p outputs) and the
// integral of the output error e = y - y_d (Eq. 26), the augmented system of Eq. (29) is
//   d/dt [x; xi] = [A 0; C 0] [x; xi] + [B; 0] u - [0; I] y_d,
// which is controllable iff (A, B) is and rank [A B; C 0] = n + p (Eq. 30). The control law of
// Eq. (31), u = -K1 x - K2 xi with xi = integral(e), places the n + p eigenvalues of
// [A - B K1, -B K2; C, 0] at requested poles. (Eq. 29 is written for the derivatives xdot and
// u-dot; integrating the law u-dot = -K1 xdot - K2 e once gives Eq. 31.)

#include <Eigen/Core>
#include <complex>
#include <cstdint>
#include <string>
#include <vector>

namespace swarm::plant {

/// Result of a pole placement A - B K with eigenvalues at `poles`.
struct PolePlacement {
    Eigen::MatrixXd k;                       ///< m x n gain
    std::vector<std::complex<double>> achieved;  ///< eig(A - B K), ordered like `requested`
    std::vector<std::complex<double>> requested;
    double max_relative_error = 0.0;         ///< max |achieved - requested| / |requested|
    double eigenvector_condition = 0.0;      ///< 2-norm condition of the normalised X
};

/// Robust MIMO pole placement by the parametric (Sylvester) method: for a parameter matrix G,
/// solve A X - X Lambda = B G (Lambda = real block-diagonal form of the poles), then
/// K = G X^-1 gives (A - B K) X = X Lambda. G is chosen to minimise the condition number of the
/// (column-normalised) closed-loop eigenvector matrix X: seeded random starts followed by a
/// (1+1) evolution strategy, all deterministic for a given seed. Complex poles must come in
/// conjugate pairs; poles must not coincide with eigenvalues of A. Throws ConfigError on bad
/// input, an uncontrollable pair (A, B), or if no non-singular X is found.
[[nodiscard]] PolePlacement place_poles(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                        const std::vector<std::complex<double>>& poles,
                                        std::uint64_t seed = 1);

/// Rank of a matrix by SVD with relative tolerance.
[[nodiscard]] int numerical_rank(const Eigen::MatrixXd& m, double rel_tol = 1e-9);

/// The servo design of Eqs. (29)-(31) for one channel (longitudinal or lateral).
struct ServoDesign {
    std::string channel;               ///< "longitudinal" | "lateral"
    Eigen::MatrixXd a, b, c;           ///< plant (n x n, n x m, p x n)
    Eigen::MatrixXd a_aug, b_aug;      ///< Eq. (29)
    int rank = 0;                      ///< rank of [A B; C 0] (Eq. 30)
    int rank_required = 0;             ///< n + p
    Eigen::MatrixXd k1;                ///< m x n state gain
    Eigen::MatrixXd k2;                ///< m x p integral gain
    PolePlacement placement;           ///< of (a_aug, b_aug)
    std::vector<std::string> outputs;  ///< names of y
};

/// Builds Eq. (29), performs the rank test Eq. (30) (ConfigError naming the channel if it fails)
/// and places the poles. `outputs` names the rows of c.
[[nodiscard]] ServoDesign design_servo(const std::string& channel, const Eigen::MatrixXd& a,
                                       const Eigen::MatrixXd& b, const Eigen::MatrixXd& c,
                                       std::vector<std::string> outputs,
                                       const std::vector<std::complex<double>>& poles);

/// Evaluates the law of Eq. (31) with saturation and integrator anti-windup.
///
/// Saturation: u_sat = clamp(u, lo, hi) per input (deviation bounds from trim).
/// Anti-windup (conditional integration): the integrators of the channel stop (xi_dot = 0) while
/// some input j is saturated and the integral action would push it further into saturation,
/// i.e. sign(-K2[j,:] e) = sign(u_j - u_sat,j). Otherwise xi_dot = e. Integration resumes as
/// soon as the error would drive the input back inside its range, so the integral state stays
/// bounded during saturation and the loop recovers without the overshoot of a wound-up integrator.
struct ServoOutput {
    Eigen::VectorXd u;      ///< saturated command (deviation from trim)
    Eigen::VectorXd xi_dot; ///< integrator derivative
    unsigned saturated = 0; ///< bit j set if input j was clipped
};
[[nodiscard]] ServoOutput servo_law(const ServoDesign& d, const Eigen::VectorXd& x,
                                    const Eigen::VectorXd& xi, const Eigen::VectorXd& e,
                                    const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                                    bool anti_windup = true);

}  // namespace swarm::plant
