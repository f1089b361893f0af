#pragma once
// Bounded bifurcating steering potential (Eq. 14) and Morse-like pairwise repulsion (Eq. 12),
// their gradients, the velocity field (Eq. 18, corrected: errata item 1) and the swarm energy.
//
// Notation: x_n = x - o is the position relative to the formation origin o (world frame, m);
// rho = |x_n|, d = rho - r, sigma = k . x_n.
//
//   U^S(x_n) = C_h [ sqrt(d^2 + 1) + sqrt(sigma^2 + 1) ] + mu C_e exp(-d^2 / L_e)        (14)
//   U^R_ij   = C_r exp(-|x_i - x_j| / L_r)                                              (12)
//   xdot_i   = -grad U^S(x_n,i) - sum_j grad_i U^R_ij + u_c                             (18)
//   E        = sum_i U^S(x_n,i) + sum_{i<j} U^R_ij          (Lyapunov: dE/dt = -sum |xdot_n|^2)
//
// The paper prints Eq. (18) with x_i in the exponential term; only x_n in every steering term is
// the gradient of U^S in the moving frame (errata item 1), so x_n is used throughout.

#include <Eigen/Core>
#include <cstddef>
#include <span>
#include <vector>

#include "swarm/guidance/params.hpp"

namespace swarm::guidance {

/// x / max(|x|, eps): the radial unit vector, defined (as 0) at the cone point (errata item 9).
[[nodiscard]] Eigen::Vector3d safe_unit(const Eigen::Vector3d& x) noexcept;

/// U^S of Eq. (14) at x_n (formation frame) [m^2/s].
[[nodiscard]] double steering_potential(const Eigen::Vector3d& xn, const PhaseParams& p) noexcept;

/// grad U^S at x_n [m/s]. The steering velocity is its negative.
[[nodiscard]] Eigen::Vector3d steering_gradient(const Eigen::Vector3d& xn,
                                                const PhaseParams& p) noexcept;

/// Pair repulsion potential C_r exp(-dist/L_r) at separation dist [m] -> [m^2/s].
[[nodiscard]] double pair_repulsion_potential(double dist, const PhaseParams& p) noexcept;

/// Repulsive velocity on agent i: -sum_j grad_i U^R_ij = sum_j (C_r/L_r) exp(-|x_ij|/L_r) x^_ij
/// over the given neighbour positions (world frame, m). A neighbour at exactly x_i contributes 0.
/// Copies the positions into a structure of arrays (per thread, reused) and runs the kernel below.
[[nodiscard]] Eigen::Vector3d repulsion_velocity(const Eigen::Vector3d& xi,
                                                 std::span<const Eigen::Vector3d> neighbours,
                                                 const PhaseParams& p) noexcept;

/// Neighbour positions as a structure of arrays (world frame, m), in ascending agent id: the
/// layout the repulsion kernel reads (four neighbours per vector step).
struct NeighbourPositions {
    const double* x = nullptr;
    const double* y = nullptr;
    const double* z = nullptr;
    std::size_t size = 0;
};

/// Owns the arrays of a NeighbourPositions; keeps its capacity between uses (no allocation once
/// it has held the largest neighbour set).
class NeighbourBuffer {
  public:
    void clear() noexcept { x_.clear(), y_.clear(), z_.clear(); }
    void reserve(std::size_t n) { x_.reserve(n), y_.reserve(n), z_.reserve(n); }
    void push_back(const Eigen::Vector3d& p) {
        x_.push_back(p.x()), y_.push_back(p.y()), z_.push_back(p.z());
    }
    /// Appends points [begin, end) of the arrays xs, ys, zs.
    void append(const double* xs, const double* ys, const double* zs, std::size_t begin,
                std::size_t end) {
        x_.insert(x_.end(), xs + begin, xs + end);
        y_.insert(y_.end(), ys + begin, ys + end);
        z_.insert(z_.end(), zs + begin, zs + end);
    }
    void assign(std::span<const Eigen::Vector3d> points) {
        clear();
        for (const auto& p : points) push_back(p);
    }
    [[nodiscard]] std::size_t size() const noexcept { return x_.size(); }
    [[nodiscard]] NeighbourPositions view() const noexcept {
        return {x_.data(), y_.data(), z_.data(), x_.size()};
    }

  private:
    std::vector<double> x_, y_, z_;
};

/// exp(-t) for t >= 0 without a library call, written so that the compiler vectorises it:
/// Cody-Waite reduction t = k ln2 - r, |r| <= ln2 / 2, a degree-13 Taylor polynomial (Estrin;
/// truncation < 5e-18 relative), 2^-k built in the exponent bits. Relative error <= 2 ulp (4.5e-16)
/// for 0 <= t <= 708 (tests/unit/guidance/potential_test.cpp measures it against std::exp); exactly
/// 0 for t > 708.39 (where exp(-t) is subnormal or 0), NaN for NaN.
[[nodiscard]] double exp_neg(double t) noexcept;

/// Repulsive velocity over a structure-of-arrays neighbour set: the vectorised kernel behind
/// every repulsion_velocity overload (AVX-512 or AVX2 when the CPU has it, chosen at run time:
/// repulsion_simd()). Pair term (C_r/L_r) exp_neg(|x_ij| / L_r) / |x_ij| x_ij (a coincident
/// neighbour contributes 0); neighbour m is summed in lane m mod 4 in ascending m (AVX-512
/// computes 8 terms per instruction and adds them to the 4 lane sums in that order), the four
/// lane sums added as (l0 + l1) + (l2 + l3): the result depends only on the neighbour order,
/// never on the instruction set the kernel runs on.
[[nodiscard]] Eigen::Vector3d repulsion_velocity(const Eigen::Vector3d& xi,
                                                 const NeighbourPositions& neighbours,
                                                 const PhaseParams& p) noexcept;

/// The same sum computed one neighbour at a time without SIMD instructions (reference for the
/// test that the AVX2 kernel gives identical bits).
[[nodiscard]] Eigen::Vector3d repulsion_velocity_reference(const Eigen::Vector3d& xi,
                                                           const NeighbourPositions& neighbours,
                                                           const PhaseParams& p) noexcept;

/// Instruction sets of the repulsion kernel, in increasing order.
enum class RepulsionSimd { kScalar = 0, kAvx2 = 1, kAvx512 = 2 };

/// The form repulsion_velocity runs: the best this CPU supports (CPUID via
/// __builtin_cpu_supports: AVX-512 needs F, DQ and VL), capped by limit_repulsion_simd.
[[nodiscard]] RepulsionSimd repulsion_simd() noexcept;
/// The best form this CPU supports.
[[nodiscard]] RepulsionSimd repulsion_simd_supported() noexcept;
/// Caps the form used from now on (all threads), e.g. to measure or test the AVX2 form on an
/// AVX-512 machine; the results are the same bits whatever the cap. Default: no cap.
void limit_repulsion_simd(RepulsionSimd limit) noexcept;
/// "scalar", "avx2", "avx512".
[[nodiscard]] const char* to_string(RepulsionSimd simd) noexcept;

/// True when repulsion_velocity runs a SIMD kernel (AVX2 or AVX-512; else the reference form).
[[nodiscard]] bool repulsion_uses_simd() noexcept;

/// Eq. 18 over a structure-of-arrays neighbour set (same arithmetic as the span overload).
[[nodiscard]] Eigen::Vector3d velocity_field(const Eigen::Vector3d& xi,
                                             const Eigen::Vector3d& origin,
                                             const NeighbourPositions& neighbours,
                                             const PhaseParams& p) noexcept;

/// Desired world velocity of agent i (Eq. 18 corrected, including u_c) [m/s].
/// @param xi         own position, world frame [m]
/// @param origin     formation origin, world frame [m] (integral of u_c)
/// @param neighbours positions of the neighbours used for repulsion, world frame [m]
[[nodiscard]] Eigen::Vector3d velocity_field(const Eigen::Vector3d& xi,
                                             const Eigen::Vector3d& origin,
                                             std::span<const Eigen::Vector3d> neighbours,
                                             const PhaseParams& p) noexcept;

/// Total energy E = sum_i U^S(x_i - origin) + sum_{i<j} U^R_ij over all agents [m^2/s].
[[nodiscard]] double swarm_energy(std::span<const Eigen::Vector3d> positions,
                                  const Eigen::Vector3d& origin, const PhaseParams& p) noexcept;

}  // namespace swarm::guidance
