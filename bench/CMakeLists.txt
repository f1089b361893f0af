# Benchmarks: they print numbers and never pass or fail on time (docs/benchmarks.md).
# Every Google Benchmark program of the project lives here, one per component it measures.
find_package(benchmark REQUIRED)

# The in-process engine: agent-steps per second, kd-tree vs all-to-all (docs/benchmarks.md).
add_executable(swarm_engine_bench engine_bench.cpp)
target_link_libraries(swarm_engine_bench PRIVATE swarm::sim benchmark::benchmark
                      swarm::warnings)

# One Vehicle::step per vehicle model (docs/plant.md).
add_executable(plant_bench plant_bench.cpp)
target_link_libraries(plant_bench PRIVATE swarm::plant benchmark::benchmark swarm::warnings)

# The storage layer alone: samples per second into SQLite (docs/recording.md).
add_executable(recorder_bench recorder_bench.cpp)
target_link_libraries(recorder_bench PRIVATE swarm::recorder_storage benchmark::benchmark
                      swarm::warnings swarm::sanitizers)

# MCAP export throughput: messages/s for 1e6 messages (scripts/bench-mcap.sh; the slow test
# viewer.mcap_1e6). A plain program, not Google Benchmark: it writes one file and times it.
add_executable(mcap_bench mcap_bench.cpp)
target_include_directories(mcap_bench PRIVATE ${PROJECT_SOURCE_DIR}/recorder/src)
target_link_libraries(mcap_bench PRIVATE swarm::recorder_mcap swarm::codec swarm::warnings
                      swarm::sanitizers)

# The per-process floor of a DDS participant (scripts/agent-cost.sh --idle, issue 14).
add_executable(idle_participant idle_participant.cpp)
target_link_libraries(idle_participant PRIVATE swarm::mw swarm::warnings)
