#pragma once
// Seeded sample messages for the codec tests (the seed is in the test name's output).
#include <cstdint>
#include <random>

#include "swarm/mw/messages.hpp"

namespace swarm::mw::test {

inline constexpr std::uint32_t kSeed = 20261214;

struct Samples {
    std::mt19937_64 rng{kSeed};
    double d() { return std::uniform_real_distribution<double>(-1e4, 1e4)(rng); }
    std::uint32_t u32() { return static_cast<std::uint32_t>(rng()); }
    std::uint64_t u64() { return rng(); }
    msg::Vec3 v() { return {d(), d(), d()}; }

    msg::AgentState state() { return {u32(), u64(), u64(), d(), v(), v(), v(), v(), u32(), u32()}; }
    msg::FormationCommand command() {
        return {u64(), u32(), d(), d(), d(), d(), d(), d(), d(), d(), v(), d()};
    }
    msg::RunControl run() {
        return {u64(), static_cast<std::int64_t>(u64()), d(), static_cast<std::uint8_t>(u32()),
                static_cast<std::uint8_t>(u32())};
    }
    msg::ClockGrant clock(std::size_t members) {
        msg::ClockGrant g{u64(), d(), u64(), u64(), {}};
        for (std::size_t i = 0; i < members; ++i) g.members.push_back(u32());
        return g;
    }
    msg::LinkStats stats() { return {u32(), u32(), d(), u64(), u64(), u64(), u64(), u64()}; }
};

inline bool operator==(const msg::AgentState& a, const msg::AgentState& b) {
    return a.id == b.id && a.seq == b.seq && a.step == b.step && a.t == b.t &&
           a.position == b.position && a.velocity == b.velocity && a.euler == b.euler &&
           a.body_rates == b.body_rates && a.phase == b.phase && a.neighbours == b.neighbours;
}
inline bool operator==(const msg::FormationCommand& a, const msg::FormationCommand& b) {
    return a.seq == b.seq && a.phase == b.phase && a.t_effective == b.t_effective && a.mu == b.mu &&
           a.r == b.r && a.c_r == b.c_r && a.l_r == b.l_r && a.c_h == b.c_h && a.c_e == b.c_e &&
           a.l_e == b.l_e && a.k == b.k && a.u_x == b.u_x;
}
inline bool operator==(const msg::RunControl& a, const msg::RunControl& b) {
    return a.run_id == b.run_id && a.epoch_ns == b.epoch_ns && a.duration == b.duration &&
           a.state == b.state && a.time_mode == b.time_mode;
}
inline bool operator==(const msg::ClockGrant& a, const msg::ClockGrant& b) {
    return a.step == b.step && a.t == b.t && a.run_id == b.run_id &&
           a.command_seq == b.command_seq && a.members == b.members;
}
inline bool operator==(const msg::LinkStats& a, const msg::LinkStats& b) {
    return a.receiver == b.receiver && a.sender == b.sender && a.t == b.t &&
           a.offered == b.offered && a.dropped == b.dropped && a.delayed == b.delayed &&
           a.used == b.used && a.rejected == b.rejected;
}

}  // namespace swarm::mw::test
