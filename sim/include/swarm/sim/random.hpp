#pragma once
// Deterministic, portable random numbers for everything a run draws (initial conditions,
// symmetry-breaking perturbations). std:: distributions are implementation-defined, so the
// project uses splitmix64 streams and explicit transforms: the same seed gives the same numbers
// with any standard library, in the in-process engine and in every distributed agent.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>

namespace swarm::sim {

/// splitmix64 stream (Steele, Lea, Flood 2014).
class Rng {
public:
    explicit Rng(std::uint64_t seed) noexcept : state_(seed) {}
    std::uint64_t next() noexcept {
        std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
        return z ^ (z >> 31);
    }
    /// Uniform in [0, 1) with 53 random bits.
    double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
    /// Uniform in [lo, hi).
    double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }

private:
    std::uint64_t state_;
};

/// Seed of an independent stream for a tuple of keys (order matters).
[[nodiscard]] std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t a,
                                        std::uint64_t b = 0) noexcept;

/// Unit vector uniform on the sphere (z = 2u - 1, azimuth 2 pi v).
[[nodiscard]] Eigen::Vector3d random_unit_vector(Rng& rng) noexcept;

/// The symmetry-breaking displacement of agent `agent_id` at the switch into phase
/// `phase_index` (errata item 8): `amplitude` metres in a direction uniform on the sphere drawn
/// from (run seed, agent id, phase index) only, so a distributed agent draws the same one.
[[nodiscard]] Eigen::Vector3d switch_perturbation(std::uint64_t run_seed, std::uint32_t agent_id,
                                                  std::size_t phase_index,
                                                  double amplitude) noexcept;

}  // namespace swarm::sim
