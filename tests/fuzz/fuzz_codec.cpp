// Fuzz target: the decoder of every topic's samples (mw/codec.hpp: what the Fast DDS backend,
// the recorder's analysis, export and replay use) and what the agent does with a decoded
// sample: a state goes through the link filter into the peer table (validation, never-older,
// expiry), a formation command into the phase schedule, then the agent steps.
// Input: byte 0 picks the message type (mw::Messages), the rest is the CDR payload.
// Contract: decode() returns false or a sample whose re-encoding decodes to the same bytes; the
// agent never crashes or hits undefined behaviour on it.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <string>

#include "swarm/agent/core.hpp"
#include "swarm/mw/codec.hpp"
#include "swarm/mw/messages.hpp"
#include "swarm/sim/scenario.hpp"

namespace {

const swarm::sim::Scenario& scenario() {
    static const swarm::sim::Scenario s = swarm::sim::parse_scenario(R"(
name: fuzz
seed: 1
agents: {count: 4}
time: {dt: 0.02, duration: 10, output_interval: 0.1}
network: {state_rate_hz: 50, stale_timeout: 0.5}
phases:
  - {t_start: 0, mu: 2, r: 4, c_r: 10, l_r: 1, c_h: 1, c_e: 1.5, l_e: 1.5, k: [1, 0, 0], u_x: 1}
  - {t_start: 5, mu: -1, r: 6}
)",
                                                                     "fuzz-scenario.yaml", {}, ".");
    return s;
}

template <class T>
void feed(const T&, swarm::agent::AgentCore&) {}

void feed(const swarm::msg::AgentState& m, swarm::agent::AgentCore& core) {
    const swarm::agent::PeerState p = swarm::agent::from_message(m);
    for (double now : {0.0, 1.0, m.t}) (void)core.offer(p, now, now);
    (void)core.step(0);
    (void)core.step(1);
}

void feed(const swarm::msg::FormationCommand& m, swarm::agent::AgentCore& core) {
    (void)core.command(swarm::agent::from_message(m));
    for (std::int64_t k = 0; k < 3; ++k) (void)core.step(k);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace swarm;
    if (size < 1) return 0;
    const std::size_t kind = data[0] % mw::Messages::size;
    const std::span<const std::uint8_t> bytes(data + 1, size - 1);
    mw::Messages::visit(kind, [&](auto tag) {
        using T = typename decltype(tag)::type;
        T m{};
        if (!mw::codec::decode(bytes, m)) return;
        const auto again = mw::codec::encode(m);
        T m2{};
        if (!mw::codec::decode(again, m2) || mw::codec::encode(m2) != again) std::abort();
        agent::AgentCore core(scenario(), 1);
        feed(m, core);
    });
    return 0;
}
