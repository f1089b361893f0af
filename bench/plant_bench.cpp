// Cost of one agent step of each vehicle model at dt = 0.02 s (50 Hz control rate), with a
// cheap constant velocity command so the vehicle dominates. Reports agent-steps per second.
#include <benchmark/benchmark.h>

#include <cmath>

#include "swarm/plant/factory.hpp"

namespace {

void bench_step(benchmark::State& st, const char* model) {
    swarm::plant::VehicleState init;
    init.velocity = {11.3, 0.0, 0.0};
    auto v = swarm::plant::make_vehicle({model, "", 11.3}, init);
    double t = 0.0;
    const swarm::plant::VelocityCommand cmd = [&t](const Eigen::Vector3d&, double) {
        // A slowly varying demand keeps the controller and actuators busy.
        return Eigen::Vector3d(11.3 + std::sin(0.1 * t), 2.0 * std::sin(0.05 * t),
                               0.5 * std::cos(0.07 * t));
    };
    for (auto _ : st) {
        v->step(cmd, 0.02);
        t += 0.02;
        benchmark::DoNotOptimize(v->state().position);
    }
    st.counters["agent_steps_per_s"] =
        benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK_CAPTURE(bench_step, pointmass, "pointmass");
BENCHMARK_CAPTURE(bench_step, linear6dof, "linear6dof");
BENCHMARK_CAPTURE(bench_step, nonlinear6dof, "nonlinear6dof");
BENCHMARK_MAIN();
