#pragma once
// Seeded sample messages for the codec tests (the seed is in the test name's output).
#include <cstdint>
#include <random>
#include <type_traits>

#include "swarm/mw/messages.hpp"

namespace swarm::mw::test {

inline constexpr std::uint32_t kSeed = 20261214;

/// Random messages: every field of the description filled from the seeded generator.
struct Samples {
    std::mt19937_64 rng{kSeed};
    std::size_t sequence_length = 0;  ///< elements of each sequence field

    template <class V>
    void fill(V& v) {
        if constexpr (std::is_floating_point_v<V>) {
            v = std::uniform_real_distribution<V>(-1e4, 1e4)(rng);
        } else if constexpr (std::is_integral_v<V>) {
            v = static_cast<V>(rng());
        } else if constexpr (requires { std::tuple_size<V>::value; }) {
            for (auto& e : v) fill(e);
        } else {
            v.resize(sequence_length);
            for (auto& e : v) fill(e);
        }
    }
    template <Described T>
    T make() {
        T m{};
        for_each_field<T>([&](const auto& f) { fill(f.of(m)); });
        return m;
    }

    msg::AgentState state() { return make<msg::AgentState>(); }
    msg::FormationCommand command() { return make<msg::FormationCommand>(); }
    msg::RunControl run() { return make<msg::RunControl>(); }
    msg::ClockGrant clock(std::size_t members) {
        sequence_length = members;
        return make<msg::ClockGrant>();
    }
    msg::LinkStats stats() { return make<msg::LinkStats>(); }
};

/// Field by field, over the description.
template <Described T>
bool operator==(const T& a, const T& b) {
    bool eq = true;
    for_each_field<T>([&](const auto& f) { eq = eq && f.of(a) == f.of(b); });
    return eq;
}

}  // namespace swarm::mw::test
