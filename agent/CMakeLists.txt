# The distributed agent. swarm_agent: the pure parts (peer table, link filter, neighbour
# selection, step logic) plus the runtime that binds them to the middleware seam.
add_library(swarm_agent STATIC
  src/peer_table.cpp
  src/link_filter.cpp
  src/neighbours.cpp
)
add_library(swarm::agent ALIAS swarm_agent)
target_include_directories(swarm_agent PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_agent PUBLIC swarm::guidance swarm::common
                      PRIVATE swarm::warnings swarm::sanitizers)
