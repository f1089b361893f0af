// Engine step throughput (agent-steps per second) at fixed neighbour density: the cell list (the
// default), the kd-tree and brute-force neighbour search, the paper's all-to-all case, and the
// cell list and all-to-all on 2 threads. Rates are over wall-clock time (UseRealTime), so the
// threaded cases count both cores; bench/numpy_step.py is the numpy + cKDTree reference.
//
// Swarm: N point masses uniform in a cube of side 30 m * (N / 1000)^(1/3) (one agent per 27 m^3,
// so about 4/3 pi 4^3 / 27 = 9.9 agents inside the 4 m sensing radius of an interior agent),
// Table 2 parameters (mu = 1, r = 8, C_r = 10, L_r = 1.8, C_h = 1, C_e = 5, L_e = 9, u_x = 11.3),
// RK4, dt = 0.01 s. The steering pulls every agent towards the r = 8 m shell, which would change
// the density, so the swarm is rebuilt from its initial state every kResetSteps steps (untimed).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "swarm/guidance/potential.hpp"
#include "swarm/sim/engine.hpp"
#include "swarm/sim/scenario.hpp"

namespace {

constexpr int kResetSteps = 200;

swarm::sim::Scenario bench_scenario(int n, const std::string& radius) {
    const double half = 15.0 * std::cbrt(n / 1000.0);
    auto box = [](double h) {
        return "[" + std::to_string(h) + "," + std::to_string(h) + "," + std::to_string(h) + "]";
    };
    const char* text = R"(
agents: {init: {min_separation: 1.0}}
time: {dt: 0.01, duration: 1000000}
phases:
  - {mu: 1, r: 8, c_r: 10, l_r: 1.8, c_h: 1, c_e: 5, l_e: 9, k: [0, 0, 1], u_x: 11.3}
)";
    return swarm::sim::parse_scenario(
        text, "bench.yaml",
        {"agents.count=" + std::to_string(n), "agents.init.box_min=" + box(-half),
         "agents.init.box_max=" + box(half), "network.sensing_radius=" + radius});
}

void run_steps(benchmark::State& state, swarm::sim::NeighbourSearch search,
               const std::string& radius, int threads = 1) {
    const int n = static_cast<int>(state.range(0));
    const auto scenario = bench_scenario(n, radius);
    const auto initial = swarm::sim::initial_states(scenario);
    auto engine = std::make_unique<swarm::sim::Engine>(scenario, initial, search);
    engine->set_threads(threads);
    engine->step();  // first step sizes the buffers
    std::size_t neighbours = 0;
    std::int64_t steps = 0;
    for (auto _ : state) {
        if (engine->step_index() >= kResetSteps) {
            state.PauseTiming();
            engine = std::make_unique<swarm::sim::Engine>(scenario, initial, search);
            engine->set_threads(threads);
            engine->step();
            state.ResumeTiming();
        }
        engine->step();
        neighbours += engine->last_neighbour_count();
        ++steps;
    }
    state.counters["agent_steps_per_s"] =
        benchmark::Counter(static_cast<double>(steps) * n, benchmark::Counter::kIsRate);
    state.counters["neighbours_per_agent"] =
        steps > 0 ? static_cast<double>(neighbours) / (static_cast<double>(steps) * n) : 0.0;
}

void BM_StepCells(benchmark::State& state) {
    run_steps(state, swarm::sim::NeighbourSearch::kCellList, "4");
}
void BM_StepCells2Threads(benchmark::State& state) {
    run_steps(state, swarm::sim::NeighbourSearch::kCellList, "4", 2);
}
void BM_StepKdTree(benchmark::State& state) {
    run_steps(state, swarm::sim::NeighbourSearch::kKdTree, "4");
}
void BM_StepBruteForce(benchmark::State& state) {
    run_steps(state, swarm::sim::NeighbourSearch::kBruteForce, "4");
}
// The paper's setting: everyone senses everyone (no index), O(N^2) repulsion.
void BM_StepAllToAll(benchmark::State& state) {
    run_steps(state, swarm::sim::NeighbourSearch::kCellList, "inf");
}
void BM_StepAllToAll2Threads(benchmark::State& state) {
    run_steps(state, swarm::sim::NeighbourSearch::kCellList, "inf", 2);
}

}  // namespace

#define SWARM_SIZES(b) b->Arg(10)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond)
SWARM_SIZES(BENCHMARK(BM_StepCells))->UseRealTime();
SWARM_SIZES(BENCHMARK(BM_StepCells2Threads))->UseRealTime();
SWARM_SIZES(BENCHMARK(BM_StepKdTree))->UseRealTime();
SWARM_SIZES(BENCHMARK(BM_StepBruteForce))->UseRealTime();
BENCHMARK(BM_StepAllToAll)
    ->Arg(10)
    ->Arg(100)
    ->Arg(1000)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK(BM_StepAllToAll2Threads)
    ->Arg(10)
    ->Arg(100)
    ->Arg(1000)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

// SWARM_REPULSION_SIMD=scalar|avx2|avx512 caps the repulsion kernel (same bits, different speed):
// scripts/bench-engine.sh --baseline-simd avx2 measures the AVX2 form beside the AVX-512 one.
int main(int argc, char** argv) {
    using swarm::guidance::RepulsionSimd;
    if (const char* cap = std::getenv("SWARM_REPULSION_SIMD")) {
        const std::string v = cap;
        if (v == "scalar") {
            swarm::guidance::limit_repulsion_simd(RepulsionSimd::kScalar);
        } else if (v == "avx2") {
            swarm::guidance::limit_repulsion_simd(RepulsionSimd::kAvx2);
        } else if (v != "avx512") {
            std::fprintf(stderr, "SWARM_REPULSION_SIMD=%s: want scalar, avx2 or avx512\n", cap);
            return 2;
        }
    }
    benchmark::AddCustomContext("repulsion_simd",
                                swarm::guidance::to_string(swarm::guidance::repulsion_simd()));
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
