# Simulation layer (no DDS): the shared agent step, scenarios, the in-process engine, outputs.
add_library(swarm_sim STATIC
  src/node.cpp
  src/random.cpp
  src/scenario.cpp
  src/engine.cpp
  src/step_pool.cpp
  src/output.cpp
  src/state_hash.cpp
)
add_library(swarm::sim ALIAS swarm_sim)
target_include_directories(swarm_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_sim PUBLIC swarm::guidance swarm::plant nlohmann_json::nlohmann_json
                      Threads::Threads PRIVATE yaml-cpp swarm::warnings swarm::sanitizers)

# Subcommand of `swarm` (`swarm sim` lives in agent/cmd/: it runs the agents' network engine).
swarm_add_command(swarm_cmd_check SOURCES src/check_command.cpp LIBS swarm::sim fmt::fmt)
