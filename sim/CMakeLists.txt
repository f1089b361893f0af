# Simulation layer (no DDS): the shared agent step, scenarios, the in-process engine, outputs.
add_library(swarm_sim STATIC
  src/node.cpp
)
add_library(swarm::sim ALIAS swarm_sim)
target_include_directories(swarm_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_sim PUBLIC swarm::guidance swarm::plant
                      PRIVATE swarm::warnings swarm::sanitizers)
