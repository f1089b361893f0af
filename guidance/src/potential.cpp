#include "swarm/guidance/potential.hpp"

#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace swarm::guidance {

Eigen::Vector3d safe_unit(const Eigen::Vector3d& x) noexcept {
    const double n = x.norm();
    return x / std::max(n, kUnitVectorEps);
}

double steering_potential(const Eigen::Vector3d& xn, const PhaseParams& p) noexcept {
    const double d = xn.norm() - p.r;
    const double sigma = p.k.dot(xn);
    return p.c_h * (std::sqrt(d * d + 1.0) + std::sqrt(sigma * sigma + 1.0)) +
           p.mu * p.c_e * std::exp(-d * d / p.l_e);
}

Eigen::Vector3d steering_gradient(const Eigen::Vector3d& xn, const PhaseParams& p) noexcept {
    const double d = xn.norm() - p.r;
    const double sigma = p.k.dot(xn);
    // d/d(rho) of the radial terms; the sigma term acts along k.
    const double radial = p.c_h * d / std::sqrt(d * d + 1.0) -
                          2.0 * p.mu * p.c_e / p.l_e * d * std::exp(-d * d / p.l_e);
    return radial * safe_unit(xn) + p.c_h * sigma / std::sqrt(sigma * sigma + 1.0) * p.k;
}

double pair_repulsion_potential(double dist, const PhaseParams& p) noexcept {
    return p.c_r * std::exp(-dist / p.l_r);
}

namespace {

constexpr double kLog2e = 1.4426950408889634074;
// Cody-Waite: ln2_hi has 32 trailing zero bits, so k ln2_hi is exact for |k| < 2^21.
constexpr double kLn2Hi = 6.93147180369123816490e-01;
constexpr double kLn2Lo = 1.90821492927058770002e-10;
// Adding 1.5 2^52 rounds to an integer in the low mantissa bits; the bias 1023 rides along so
// that those bits, shifted into the exponent field, are the biased exponent of 2^-k.
constexpr double kShifter = 6755399441055744.0 + 1023.0;
constexpr double kClamp = 708.0;       // keeps 2^-k normal
constexpr double kZeroAbove = 708.39;  // exp(-t) below the smallest normal: return 0
// a_i = 1 / i!, i = 0..13: the degree-13 Taylor polynomial of exp(r).
constexpr double kA[14] = {1.0,
                           1.0,
                           0.5,
                           1.0 / 6.0,
                           1.0 / 24.0,
                           1.0 / 120.0,
                           1.0 / 720.0,
                           1.0 / 5040.0,
                           1.0 / 40320.0,
                           1.0 / 362880.0,
                           1.0 / 3628800.0,
                           1.0 / 39916800.0,
                           1.0 / 479001600.0,
                           1.0 / 6227020800.0};

// The scalar form of every operation below; the AVX2 kernel performs the same IEEE operations in
// the same order per lane (no fused multiply-add: -ffp-contract=off), so both give identical bits.
double exp_neg_scalar(double t) noexcept {
    const double tc = kClamp < t ? kClamp : t;  // NaN passes
    const double kd = -tc * kLog2e + kShifter;
    const double k = kd - kShifter;  // -round(t / ln2), exact
    const double r = (-tc - k * kLn2Hi) - k * kLn2Lo;
    // Estrin's scheme (a_i = 1/i!): short dependency chains, the same in the AVX2 form.
    const double r2 = r * r;
    const double r4 = r2 * r2;
    const double r8 = r4 * r4;
    const double q0 = (kA[0] + kA[1] * r) + (kA[2] + kA[3] * r) * r2;
    const double q1 = (kA[4] + kA[5] * r) + (kA[6] + kA[7] * r) * r2;
    const double q2 = (kA[8] + kA[9] * r) + (kA[10] + kA[11] * r) * r2;
    const double q3 = kA[12] + kA[13] * r;
    const double poly = (q0 + q1 * r4) + (q2 + q3 * r4) * r8;
    const auto bits = std::bit_cast<std::uint64_t>(kd) << 52;
    const double result = poly * std::bit_cast<double>(bits);
    return t > kZeroAbove ? 0.0 : result;
}

constexpr std::size_t kLanes = 4;

void repulsion_scalar(double xi, double yi, double zi, const double* x, const double* y,
                      const double* z, std::size_t n, double amplitude, double inv_length,
                      double* acc) noexcept {  // acc: 3 x kLanes lane sums
    for (std::size_t j = 0; j < n; ++j) {
        const std::size_t l = j % kLanes;
        const double dx = xi - x[j];
        const double dy = yi - y[j];
        const double dz = zi - z[j];
        const double d2 = (dx * dx + dy * dy) + dz * dz;
        const double dist = std::sqrt(d2);
        const double e = exp_neg_scalar(dist * inv_length);
        const double w = !(d2 <= 0.0) ? amplitude * e / dist : 0.0;  // coincident: 0; NaN stays
        acc[l] += w * dx;
        acc[kLanes + l] += w * dy;
        acc[2 * kLanes + l] += w * dz;
    }
}

#if defined(__x86_64__)
// a_i + a_{i+1} r, lane by lane.
__attribute__((target("avx2"), always_inline)) inline __m256d lin_avx2(int i, __m256d r) noexcept {
    const auto u = static_cast<std::size_t>(i);
    return _mm256_add_pd(_mm256_set1_pd(kA[u]), _mm256_mul_pd(_mm256_set1_pd(kA[u + 1]), r));
}

__attribute__((target("avx2"), always_inline)) inline __m256d exp_neg_avx2(__m256d t) noexcept {
    const __m256d tc = _mm256_min_pd(_mm256_set1_pd(kClamp), t);  // NaN passes (second operand)
    const __m256d neg = _mm256_xor_pd(tc, _mm256_set1_pd(-0.0));
    const __m256d kd =
        _mm256_add_pd(_mm256_mul_pd(neg, _mm256_set1_pd(kLog2e)), _mm256_set1_pd(kShifter));
    const __m256d k = _mm256_sub_pd(kd, _mm256_set1_pd(kShifter));
    const __m256d r = _mm256_sub_pd(_mm256_sub_pd(neg, _mm256_mul_pd(k, _mm256_set1_pd(kLn2Hi))),
                                    _mm256_mul_pd(k, _mm256_set1_pd(kLn2Lo)));
    const __m256d r2 = _mm256_mul_pd(r, r);
    const __m256d r4 = _mm256_mul_pd(r2, r2);
    const __m256d r8 = _mm256_mul_pd(r4, r4);
    const __m256d q0 = _mm256_add_pd(lin_avx2(0, r), _mm256_mul_pd(lin_avx2(2, r), r2));
    const __m256d q1 = _mm256_add_pd(lin_avx2(4, r), _mm256_mul_pd(lin_avx2(6, r), r2));
    const __m256d q2 = _mm256_add_pd(lin_avx2(8, r), _mm256_mul_pd(lin_avx2(10, r), r2));
    const __m256d q3 = lin_avx2(12, r);
    const __m256d poly = _mm256_add_pd(_mm256_add_pd(q0, _mm256_mul_pd(q1, r4)),
                                       _mm256_mul_pd(_mm256_add_pd(q2, _mm256_mul_pd(q3, r4)), r8));
    const __m256d scale = _mm256_castsi256_pd(_mm256_slli_epi64(_mm256_castpd_si256(kd), 52));
    const __m256d result = _mm256_mul_pd(poly, scale);
    const __m256d zero = _mm256_cmp_pd(t, _mm256_set1_pd(kZeroAbove), _CMP_GT_OQ);
    return _mm256_andnot_pd(zero, result);
}

struct Avx2Sums {
    __m256d x, y, z;
};

// Four neighbours at once; lane l performs repulsion_scalar's operations for neighbour l.
__attribute__((target("avx2"), always_inline)) inline void repulsion_block_avx2(
    __m256d xi, __m256d yi, __m256d zi, __m256d px, __m256d py, __m256d pz, __m256d amplitude,
    __m256d inv_length, Avx2Sums& acc) noexcept {
    const __m256d dx = _mm256_sub_pd(xi, px);
    const __m256d dy = _mm256_sub_pd(yi, py);
    const __m256d dz = _mm256_sub_pd(zi, pz);
    const __m256d d2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)),
                                     _mm256_mul_pd(dz, dz));
    const __m256d dist = _mm256_sqrt_pd(d2);
    const __m256d e = exp_neg_avx2(_mm256_mul_pd(dist, inv_length));
    const __m256d w = _mm256_and_pd(_mm256_div_pd(_mm256_mul_pd(amplitude, e), dist),
                                    _mm256_cmp_pd(d2, _mm256_setzero_pd(), _CMP_NLE_UQ));
    acc.x = _mm256_add_pd(acc.x, _mm256_mul_pd(w, dx));
    acc.y = _mm256_add_pd(acc.y, _mm256_mul_pd(w, dy));
    acc.z = _mm256_add_pd(acc.z, _mm256_mul_pd(w, dz));
}

__attribute__((target("avx2"))) void repulsion_avx2(double xi, double yi, double zi,
                                                    const double* x, const double* y,
                                                    const double* z, std::size_t n,
                                                    double amplitude, double inv_length,
                                                    double* acc) noexcept {
    const __m256d vxi = _mm256_set1_pd(xi);
    const __m256d vyi = _mm256_set1_pd(yi);
    const __m256d vzi = _mm256_set1_pd(zi);
    const __m256d va = _mm256_set1_pd(amplitude);
    const __m256d vinv = _mm256_set1_pd(inv_length);
    Avx2Sums sums{_mm256_setzero_pd(), _mm256_setzero_pd(), _mm256_setzero_pd()};
    std::size_t j = 0;
    for (; j + kLanes <= n; j += kLanes) {
        repulsion_block_avx2(vxi, vyi, vzi, _mm256_loadu_pd(x + j), _mm256_loadu_pd(y + j),
                             _mm256_loadu_pd(z + j), va, vinv, sums);
    }
    if (j < n) {
        // The tail padded with points at 1e300: d2 = inf, exp_neg = 0, w = 0, so those lanes add
        // 0 * dx = -0, which leaves every sum's value and sign unchanged (s + -0 == s): the
        // same bits as the scalar form, which adds nothing there.
        alignas(32) double tx[kLanes] = {1e300, 1e300, 1e300, 1e300};
        alignas(32) double ty[kLanes] = {1e300, 1e300, 1e300, 1e300};
        alignas(32) double tz[kLanes] = {1e300, 1e300, 1e300, 1e300};
        for (std::size_t l = 0; j + l < n; ++l) {
            tx[l] = x[j + l];
            ty[l] = y[j + l];
            tz[l] = z[j + l];
        }
        repulsion_block_avx2(vxi, vyi, vzi, _mm256_load_pd(tx), _mm256_load_pd(ty),
                             _mm256_load_pd(tz), va, vinv, sums);
    }
    _mm256_storeu_pd(acc, sums.x);
    _mm256_storeu_pd(acc + kLanes, sums.y);
    _mm256_storeu_pd(acc + 2 * kLanes, sums.z);
}

// GCC 12's AVX-512 intrinsics start from a self-initialised "undefined" vector
// (_mm512_undefined_pd, GCC bug 105593), which -Wmaybe-uninitialized reports at every inlined use:
// silenced for the AVX-512 functions only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// a_i + a_{i+1} r on 8 lanes.
__attribute__((target("avx512f,avx512dq,avx512vl"), always_inline)) inline __m512d lin_avx512(
    int i, __m512d r) noexcept {
    const auto u = static_cast<std::size_t>(i);
    return _mm512_add_pd(_mm512_set1_pd(kA[u]), _mm512_mul_pd(_mm512_set1_pd(kA[u + 1]), r));
}

// exp_neg_avx2 on 8 lanes: the same IEEE operations in the same order; the "t > 708.39 -> 0"
// select is a mask register instead of an and-not.
__attribute__((target("avx512f,avx512dq,avx512vl"), always_inline)) inline __m512d exp_neg_avx512(
    __m512d t) noexcept {
    const __m512d tc = _mm512_min_pd(_mm512_set1_pd(kClamp), t);  // NaN passes (second operand)
    const __m512d neg = _mm512_xor_pd(tc, _mm512_set1_pd(-0.0));
    const __m512d kd =
        _mm512_add_pd(_mm512_mul_pd(neg, _mm512_set1_pd(kLog2e)), _mm512_set1_pd(kShifter));
    const __m512d k = _mm512_sub_pd(kd, _mm512_set1_pd(kShifter));
    const __m512d r = _mm512_sub_pd(_mm512_sub_pd(neg, _mm512_mul_pd(k, _mm512_set1_pd(kLn2Hi))),
                                    _mm512_mul_pd(k, _mm512_set1_pd(kLn2Lo)));
    const __m512d r2 = _mm512_mul_pd(r, r);
    const __m512d r4 = _mm512_mul_pd(r2, r2);
    const __m512d r8 = _mm512_mul_pd(r4, r4);
    const __m512d q0 = _mm512_add_pd(lin_avx512(0, r), _mm512_mul_pd(lin_avx512(2, r), r2));
    const __m512d q1 = _mm512_add_pd(lin_avx512(4, r), _mm512_mul_pd(lin_avx512(6, r), r2));
    const __m512d q2 = _mm512_add_pd(lin_avx512(8, r), _mm512_mul_pd(lin_avx512(10, r), r2));
    const __m512d q3 = lin_avx512(12, r);
    const __m512d poly = _mm512_add_pd(_mm512_add_pd(q0, _mm512_mul_pd(q1, r4)),
                                       _mm512_mul_pd(_mm512_add_pd(q2, _mm512_mul_pd(q3, r4)), r8));
    const __m512d scale = _mm512_castsi512_pd(_mm512_slli_epi64(_mm512_castpd_si512(kd), 52));
    const __mmask8 keep = _mm512_cmp_pd_mask(t, _mm512_set1_pd(kZeroAbove), _CMP_NGT_UQ);
    return _mm512_maskz_mul_pd(keep, poly, scale);
}

// Eight neighbours j..j+7 at once (the lanes of `valid`; the others contribute nothing). The
// pair terms are computed on 8 lanes, then added to the 4-lane sums in neighbour order: lanes
// 0-3 (neighbours j..j+3, lane m mod 4) first, lanes 4-7 after, which is exactly the sequence of
// additions of the scalar and AVX2 forms, so the sums keep their bits.
__attribute__((target("avx512f,avx512dq,avx512vl"), always_inline)) inline void
repulsion_block_avx512(__m512d xi, __m512d yi, __m512d zi, __m512d px, __m512d py, __m512d pz,
                       __m512d amplitude, __m512d inv_length, __mmask8 valid,
                       Avx2Sums& acc) noexcept {
    const __m512d dx = _mm512_sub_pd(xi, px);
    const __m512d dy = _mm512_sub_pd(yi, py);
    const __m512d dz = _mm512_sub_pd(zi, pz);
    const __m512d d2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)),
                                     _mm512_mul_pd(dz, dz));
    const __m512d dist = _mm512_sqrt_pd(d2);
    const __m512d e = exp_neg_avx512(_mm512_mul_pd(dist, inv_length));
    // w = amplitude e / dist where !(d2 <= 0) (coincident: 0; NaN stays), 0 in invalid lanes.
    const __mmask8 live = _mm512_mask_cmp_pd_mask(valid, d2, _mm512_setzero_pd(), _CMP_NLE_UQ);
    const __m512d w = _mm512_maskz_div_pd(live, _mm512_mul_pd(amplitude, e), dist);
    const __m512d tx = _mm512_mul_pd(w, dx);
    const __m512d ty = _mm512_mul_pd(w, dy);
    const __m512d tz = _mm512_mul_pd(w, dz);
    // Invalid lanes are skipped (masked add) rather than adding +-0: the same bits either way.
    const auto lo = static_cast<__mmask8>(valid & 0x0F);
    const auto hi = static_cast<__mmask8>((valid >> 4) & 0x0F);
    acc.x = _mm256_mask_add_pd(acc.x, lo, acc.x, _mm512_castpd512_pd256(tx));
    acc.y = _mm256_mask_add_pd(acc.y, lo, acc.y, _mm512_castpd512_pd256(ty));
    acc.z = _mm256_mask_add_pd(acc.z, lo, acc.z, _mm512_castpd512_pd256(tz));
    if (hi != 0) {
        acc.x = _mm256_mask_add_pd(acc.x, hi, acc.x, _mm512_extractf64x4_pd(tx, 1));
        acc.y = _mm256_mask_add_pd(acc.y, hi, acc.y, _mm512_extractf64x4_pd(ty, 1));
        acc.z = _mm256_mask_add_pd(acc.z, hi, acc.z, _mm512_extractf64x4_pd(tz, 1));
    }
}

__attribute__((target("avx512f,avx512dq,avx512vl"))) void repulsion_avx512(
    double xi, double yi, double zi, const double* x, const double* y, const double* z,
    std::size_t n, double amplitude, double inv_length, double* acc) noexcept {
    constexpr std::size_t kWide = 8;
    const __m512d vxi = _mm512_set1_pd(xi);
    const __m512d vyi = _mm512_set1_pd(yi);
    const __m512d vzi = _mm512_set1_pd(zi);
    const __m512d va = _mm512_set1_pd(amplitude);
    const __m512d vinv = _mm512_set1_pd(inv_length);
    Avx2Sums sums{_mm256_setzero_pd(), _mm256_setzero_pd(), _mm256_setzero_pd()};
    std::size_t j = 0;
    for (; j + kWide <= n; j += kWide) {
        repulsion_block_avx512(vxi, vyi, vzi, _mm512_loadu_pd(x + j), _mm512_loadu_pd(y + j),
                               _mm512_loadu_pd(z + j), va, vinv, 0xFF, sums);
    }
    if (j < n) {
        // The tail: masked loads (nothing is read past n; masked-off lanes hold 1e300, far enough
        // that no exception or NaN can arise there) and masked sums.
        const auto valid = static_cast<__mmask8>((1U << (n - j)) - 1U);
        const __m512d far = _mm512_set1_pd(1e300);
        repulsion_block_avx512(vxi, vyi, vzi, _mm512_mask_loadu_pd(far, valid, x + j),
                               _mm512_mask_loadu_pd(far, valid, y + j),
                               _mm512_mask_loadu_pd(far, valid, z + j), va, vinv, valid, sums);
    }
    _mm256_storeu_pd(acc, sums.x);
    _mm256_storeu_pd(acc + kLanes, sums.y);
    _mm256_storeu_pd(acc + 2 * kLanes, sums.z);
}

#pragma GCC diagnostic pop

// The best instruction set of this CPU. All forms give the same bits, so a call before this is
// initialised (static initialisation order) merely runs the scalar form.
const RepulsionSimd kCpuSimd = [] {
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
        __builtin_cpu_supports("avx512vl")) {
        return RepulsionSimd::kAvx512;
    }
    return __builtin_cpu_supports("avx2") ? RepulsionSimd::kAvx2 : RepulsionSimd::kScalar;
}();
#else
constexpr RepulsionSimd kCpuSimd = RepulsionSimd::kScalar;
#endif

std::atomic<RepulsionSimd> g_simd_limit{RepulsionSimd::kAvx512};

void repulsion_kernel(double xi, double yi, double zi, const double* x, const double* y,
                      const double* z, std::size_t n, double amplitude, double inv_length,
                      double* out, RepulsionSimd simd) noexcept {
    double acc[3 * kLanes] = {};
#if defined(__x86_64__)
    switch (simd) {
        case RepulsionSimd::kAvx512:
            repulsion_avx512(xi, yi, zi, x, y, z, n, amplitude, inv_length, acc);
            break;
        case RepulsionSimd::kAvx2:
            repulsion_avx2(xi, yi, zi, x, y, z, n, amplitude, inv_length, acc);
            break;
        case RepulsionSimd::kScalar:
            repulsion_scalar(xi, yi, zi, x, y, z, n, amplitude, inv_length, acc);
            break;
    }
#else
    (void)simd;
    repulsion_scalar(xi, yi, zi, x, y, z, n, amplitude, inv_length, acc);
#endif
    for (int c = 0; c < 3; ++c) {
        const double* a = acc + c * kLanes;
        out[c] = (a[0] + a[1]) + (a[2] + a[3]);
    }
}

}  // namespace

double exp_neg(double t) noexcept { return exp_neg_scalar(t); }

RepulsionSimd repulsion_simd() noexcept {
    const RepulsionSimd limit = g_simd_limit.load(std::memory_order_relaxed);
    return static_cast<int>(limit) < static_cast<int>(kCpuSimd) ? limit : kCpuSimd;
}

RepulsionSimd repulsion_simd_supported() noexcept { return kCpuSimd; }

void limit_repulsion_simd(RepulsionSimd limit) noexcept {
    g_simd_limit.store(limit, std::memory_order_relaxed);
}

const char* to_string(RepulsionSimd simd) noexcept {
    switch (simd) {
        case RepulsionSimd::kAvx512:
            return "avx512";
        case RepulsionSimd::kAvx2:
            return "avx2";
        case RepulsionSimd::kScalar:
            break;
    }
    return "scalar";
}

bool repulsion_uses_simd() noexcept { return repulsion_simd() != RepulsionSimd::kScalar; }

Eigen::Vector3d repulsion_velocity_reference(const Eigen::Vector3d& xi,
                                             const NeighbourPositions& nb,
                                             const PhaseParams& p) noexcept {
    double out[3];
    repulsion_kernel(xi.x(), xi.y(), xi.z(), nb.x, nb.y, nb.z, nb.size, p.c_r / p.l_r, 1.0 / p.l_r,
                     out, RepulsionSimd::kScalar);
    return {out[0], out[1], out[2]};
}

namespace {
thread_local NeighbourBuffer t_scratch;  // the span overloads' copy, per thread, reused

}  // namespace

Eigen::Vector3d repulsion_velocity(const Eigen::Vector3d& xi, const NeighbourPositions& nb,
                                   const PhaseParams& p) noexcept {
    double out[3];
    repulsion_kernel(xi.x(), xi.y(), xi.z(), nb.x, nb.y, nb.z, nb.size, p.c_r / p.l_r, 1.0 / p.l_r,
                     out, repulsion_simd());
    return {out[0], out[1], out[2]};
}

Eigen::Vector3d repulsion_velocity(const Eigen::Vector3d& xi,
                                   std::span<const Eigen::Vector3d> neighbours,
                                   const PhaseParams& p) noexcept {
    t_scratch.assign(neighbours);
    return repulsion_velocity(xi, t_scratch.view(), p);
}

Eigen::Vector3d velocity_field(const Eigen::Vector3d& xi, const Eigen::Vector3d& origin,
                               const NeighbourPositions& neighbours,
                               const PhaseParams& p) noexcept {
    return -steering_gradient(xi - origin, p) + repulsion_velocity(xi, neighbours, p) +
           Eigen::Vector3d(p.u_x, 0.0, 0.0);
}

Eigen::Vector3d velocity_field(const Eigen::Vector3d& xi, const Eigen::Vector3d& origin,
                               std::span<const Eigen::Vector3d> neighbours,
                               const PhaseParams& p) noexcept {
    t_scratch.assign(neighbours);
    return velocity_field(xi, origin, t_scratch.view(), p);
}

double swarm_energy(std::span<const Eigen::Vector3d> positions, const Eigen::Vector3d& origin,
                    const PhaseParams& p) noexcept {
    double e = 0.0;
    for (std::size_t i = 0; i < positions.size(); ++i) {
        e += steering_potential(positions[i] - origin, p);
        for (std::size_t j = i + 1; j < positions.size(); ++j) {
            e += pair_repulsion_potential((positions[i] - positions[j]).norm(), p);
        }
    }
    return e;
}

}  // namespace swarm::guidance
