# The middleware seam (include/swarm/mw) and its backends. Only this directory includes vendor
# headers or generated IDL code; every backend is its own static library, and src/factory.cpp is
# the one file that knows which ones were compiled in.
add_library(swarm_mw STATIC
  src/factory.cpp
  src/vendor.cpp
)
add_library(swarm::mw ALIAS swarm_mw)
target_include_directories(swarm_mw PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_mw PUBLIC swarm::common swarm::qos
                      PRIVATE swarm::warnings swarm::sanitizers)

# Headers of the seam for the backends (which swarm_mw links, so they cannot link swarm_mw).
add_library(swarm_mw_api INTERFACE)
target_include_directories(swarm_mw_api INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_mw_api INTERFACE swarm::common swarm::qos)

if(SWARM_WITH_FASTDDS)
  # Serializes with the codec: no generated code (the codec test compares with fastddsgen's).
  find_package(fastcdr REQUIRED)
  find_package(fastrtps REQUIRED)
  add_library(swarm_mw_fastdds STATIC
    fastdds/participant.cpp
    fastdds/qos_map.cpp
  )
  target_include_directories(swarm_mw_fastdds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/fastdds)
  target_link_libraries(swarm_mw_fastdds PUBLIC swarm_mw_api fastrtps fastcdr
                        PRIVATE swarm::warnings swarm::sanitizers)
  target_link_libraries(swarm_mw PRIVATE swarm_mw_fastdds)
  set_property(SOURCE src/factory.cpp APPEND PROPERTY COMPILE_DEFINITIONS SWARM_HAVE_FASTDDS=1)
endif()

if(SWARM_WITH_CYCLONEDDS)
  add_library(swarm_mw_cyclonedds STATIC
    cyclonedds/participant.cpp
    cyclonedds/qos_map.cpp
  )
  target_include_directories(swarm_mw_cyclonedds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds)
  target_link_libraries(swarm_mw_cyclonedds PUBLIC swarm_mw_api swarm::idl_cyclone
                        PRIVATE swarm::warnings swarm::sanitizers)
  target_link_libraries(swarm_mw PRIVATE swarm_mw_cyclonedds)
  set_property(SOURCE src/factory.cpp APPEND PROPERTY COMPILE_DEFINITIONS SWARM_HAVE_CYCLONEDDS=1)
endif()
