# The supervisor: start epoch, phase commands and stop of a distributed run.
add_library(swarm_supervisor STATIC src/supervisor.cpp src/membership.cpp)
add_library(swarm::supervisor ALIAS swarm_supervisor)
target_include_directories(swarm_supervisor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_supervisor PUBLIC swarm::mw swarm::sim
                      PRIVATE swarm::agent_core spdlog::spdlog nlohmann_json::nlohmann_json swarm::warnings
                              swarm::sanitizers)

swarm_add_command(swarm_cmd_supervisor SOURCES src/supervisor_command.cpp
                  LIBS swarm::supervisor spdlog::spdlog)
