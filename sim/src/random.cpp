#include "swarm/sim/random.hpp"

#include <cmath>
#include <numbers>

namespace swarm::sim {

std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t a, std::uint64_t b) noexcept {
    // Chain the keys through the mixer so (s, a, b) and (s, b, a) give unrelated streams.
    Rng r1(seed ^ 0x5EEDF00DCAFEBABEULL);
    Rng r2(r1.next() ^ a);
    Rng r3(r2.next() ^ b);
    return r3.next();
}

Eigen::Vector3d random_unit_vector(Rng& rng) noexcept {
    const double z = 2.0 * rng.uniform() - 1.0;
    const double phi = 2.0 * std::numbers::pi * rng.uniform();
    const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
    return {s * std::cos(phi), s * std::sin(phi), z};
}

Eigen::Vector3d switch_perturbation(std::uint64_t run_seed, std::uint32_t agent_id,
                                    std::size_t phase_index, double amplitude) noexcept {
    Rng rng(derive_seed(run_seed, (0x9E27ULL << 32) | agent_id, phase_index));
    return amplitude * random_unit_vector(rng);
}

}  // namespace swarm::sim
