#include "swarm/sim/state_hash.hpp"

#include <bit>
#include <cstdio>

namespace swarm::sim {

void StateHash::bytes(std::uint64_t v, int n) noexcept {
    constexpr std::uint64_t kPrime = 0x100000001b3ULL;
    for (int i = 0; i < n; ++i) {
        h_ ^= (v >> (8 * i)) & 0xffU;
        h_ *= kPrime;
    }
}

void StateHash::add(std::uint32_t id, std::uint64_t step, const Eigen::Vector3d& position,
                    const Eigen::Vector3d& velocity, const Eigen::Vector3d& euler,
                    const Eigen::Vector3d& body_rates) noexcept {
    bytes(id, 4);
    bytes(step, 8);
    for (const Eigen::Vector3d* v : {&position, &velocity, &euler, &body_rates}) {
        for (int c = 0; c < 3; ++c) bytes(std::bit_cast<std::uint64_t>((*v)[c]), 8);
    }
    ++n_;
}

std::string StateHash::hex() const {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h_));
    return buf;
}

}  // namespace swarm::sim
