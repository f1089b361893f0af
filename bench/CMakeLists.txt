# Benchmarks: they print numbers and never pass or fail on time (docs/benchmarks.md).
find_package(benchmark REQUIRED)
add_executable(swarm_engine_bench engine_bench.cpp)
target_link_libraries(swarm_engine_bench PRIVATE swarm::sim benchmark::benchmark
                      swarm::warnings)
