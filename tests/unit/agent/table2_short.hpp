#pragma once
// Table 2's double ring -> ring switch, shortened to 8 s (B at 4 s), 9 point masses on the 50 Hz
// control grid (dt = 0.02 s): the scenario of the in-process network engine's tests.
#include <string>
#include <vector>

#include "swarm/sim/scenario.hpp"

namespace swarm::agent::test {

inline sim::Scenario table2_short(const std::vector<std::string>& overrides = {}) {
    const char* text = R"(
seed: 3
agents:
  count: 9
  init: {box_min: [-12, -12, -4], box_max: [12, 12, 4], velocity: [11.3, 0, 0], min_separation: 3}
time: {dt: 0.02, duration: 8, output_interval: 0.5}
phases:
  - {name: A, mu: 1, r: 8, c_r: 10, l_r: 1.8, c_h: 1, c_e: 5, l_e: 9, k: [0, 0, 1], u_x: 11.3}
  - {name: B, t_start: 4, mu: 0}
network: {state_rate_hz: 50}
)";
    return sim::parse_scenario(text, "table2_short.yaml", overrides);
}

}  // namespace swarm::agent::test
