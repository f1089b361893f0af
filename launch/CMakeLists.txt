# `swarm launch`: a distributed run on this machine (supervisor + agents + recorder); its
# summary comes from the record through the recorder's analysis.
add_library(swarm_launch STATIC src/launcher.cpp)
add_library(swarm::launch ALIAS swarm_launch)
target_include_directories(swarm_launch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_launch PUBLIC swarm::mw swarm::sim swarm::guidance
                      PRIVATE swarm::recorder_analysis spdlog::spdlog
                              swarm::warnings swarm::sanitizers)

swarm_add_command(swarm_cmd_launch SOURCES src/launch_command.cpp LIBS swarm::launch)
