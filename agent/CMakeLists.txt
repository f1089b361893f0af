# The distributed agent.
# swarm_agent_core: the pure parts (peer table, link filter, neighbour selection, step logic);
# no DDS, unit-tested. swarm_agent: the runtime binding them to the middleware seam and a time
# source, and the `swarm agent` command.
add_library(swarm_agent_core STATIC
  src/peer_table.cpp
  src/link_filter.cpp
  src/neighbours.cpp
  src/core.cpp
  src/network_engine.cpp
  src/lockstep.cpp
  src/age_stats.cpp
  src/time_source.cpp
  src/interest.cpp
)
add_library(swarm::agent_core ALIAS swarm_agent_core)
target_include_directories(swarm_agent_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_agent_core PUBLIC swarm::guidance swarm::plant swarm::sim swarm::common
                             swarm::codec
                      PRIVATE swarm::warnings swarm::sanitizers)

add_library(swarm_agent STATIC
  src/runtime.cpp
  src/interest_link.cpp
)
add_library(swarm::agent ALIAS swarm_agent)
target_link_libraries(swarm_agent PUBLIC swarm::agent_core swarm::mw
                      PRIVATE spdlog::spdlog nlohmann_json::nlohmann_json
                              swarm::warnings swarm::sanitizers)

swarm_add_command(swarm_cmd_agent SOURCES src/agent_command.cpp LIBS swarm::agent spdlog::spdlog)

# `swarm sim`: the in-process engine; with impaired links (or interest management) it runs
# NetworkEngine, the agents' receive path, which is why it lives above agent core, not in sim/.
swarm_add_command(swarm_cmd_sim SOURCES cmd/sim_command.cpp
                  LIBS swarm::sim swarm::agent_core spdlog::spdlog)
