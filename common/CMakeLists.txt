add_library(swarm_common INTERFACE)
add_library(swarm::common ALIAS swarm_common)
target_include_directories(swarm_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
