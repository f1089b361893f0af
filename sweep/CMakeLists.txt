# Parameter sweeps (issue 7): sweep files, expansion into runs, aggregation (pure library), and
# the `swarm sweep` command that executes the runs as child processes.
add_library(swarm_sweep STATIC
  src/sweep.cpp
  src/results.cpp
  src/threshold.cpp
)
add_library(swarm::sweep ALIAS swarm_sweep)
target_include_directories(swarm_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_sweep PUBLIC nlohmann_json::nlohmann_json
                      PRIVATE swarm::common swarm::sim yaml-cpp swarm::warnings swarm::sanitizers)

swarm_add_command(swarm_cmd_sweep SOURCES src/sweep_command.cpp src/threshold_command.cpp
                  LIBS swarm::sweep swarm::sim spdlog::spdlog)
# Transport-loss runs are wrapped in scripts/lossy-netns.sh of this source tree (issue 19).
target_compile_definitions(swarm_cmd_sweep PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
