# Pure QoS profile library: the named profiles as plain values, plus the location of the vendor
# network XML files in this directory. No DDS headers.
add_library(swarm_qos STATIC
  src/profiles.cpp
)
add_library(swarm::qos ALIAS swarm_qos)
target_include_directories(swarm_qos PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(swarm_qos PRIVATE SWARM_QOS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(swarm_qos PUBLIC swarm::common PRIVATE swarm::warnings swarm::sanitizers)
