# The middleware seam (include/swarm/mw) and its backends. Only this directory includes vendor
# headers or generated IDL code; every backend is its own static library with private headers,
# and src/factory.cpp is the one file that knows which ones were compiled in.

# The messages, their descriptions and the CDR codec (codec/include/swarm/mw): header-only, no
# DDS, nothing else of the project. Decoding a recording needs only this.
add_library(swarm_codec INTERFACE)
add_library(swarm::codec ALIAS swarm_codec)
target_include_directories(swarm_codec INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/codec/include)
target_compile_features(swarm_codec INTERFACE cxx_std_20)

add_library(swarm_mw STATIC
  src/factory.cpp
  src/security.cpp
  src/vendor.cpp
)
add_library(swarm::mw ALIAS swarm_mw)
target_include_directories(swarm_mw PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_mw PUBLIC swarm::codec swarm::common swarm::qos
                      PRIVATE swarm::warnings swarm::sanitizers)

# Headers of the seam for the backends (which swarm_mw links, so they cannot link swarm_mw).
add_library(swarm_mw_api INTERFACE)
target_include_directories(swarm_mw_api INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_mw_api INTERFACE swarm::codec swarm::common swarm::qos)

if(SWARM_WITH_FASTDDS)
  # Serializes with the codec: no generated code (the codec test compares with fastddsgen's).
  find_package(fastcdr REQUIRED)
  find_package(fastrtps REQUIRED)
  add_library(swarm_mw_fastdds STATIC
    fastdds/participant.cpp
    fastdds/qos_map.cpp
  )
  target_link_libraries(swarm_mw_fastdds PUBLIC swarm_mw_api
                        PRIVATE fastrtps fastcdr swarm::warnings swarm::sanitizers)
  target_link_libraries(swarm_mw PRIVATE swarm_mw_fastdds)
  set_property(SOURCE src/factory.cpp APPEND PROPERTY COMPILE_DEFINITIONS SWARM_HAVE_FASTDDS=1)
endif()

if(SWARM_WITH_CYCLONEDDS)
  add_library(swarm_mw_cyclonedds STATIC
    cyclonedds/participant.cpp
    cyclonedds/qos_map.cpp
  )
  target_link_libraries(swarm_mw_cyclonedds PUBLIC swarm_mw_api
                        PRIVATE swarm::idl_cyclone swarm::warnings swarm::sanitizers)
  target_link_libraries(swarm_mw PRIVATE swarm_mw_cyclonedds)
  set_property(SOURCE src/factory.cpp APPEND PROPERTY COMPILE_DEFINITIONS SWARM_HAVE_CYCLONEDDS=1)
endif()

# White-box tests of a backend (tests/unit/mw, tests/integration/mw) reach its private headers
# through these, never through the backend library itself.
foreach(backend fastdds cyclonedds)
  if(TARGET swarm_mw_${backend})
    add_library(swarm_mw_${backend}_internal INTERFACE)
    target_include_directories(swarm_mw_${backend}_internal INTERFACE
                               ${CMAKE_CURRENT_SOURCE_DIR}/${backend})
    target_link_libraries(swarm_mw_${backend}_internal INTERFACE swarm_mw_${backend})
  endif()
endforeach()
if(TARGET swarm_mw_fastdds_internal)
  target_link_libraries(swarm_mw_fastdds_internal INTERFACE fastrtps fastcdr)
endif()
if(TARGET swarm_mw_cyclonedds_internal)
  target_link_libraries(swarm_mw_cyclonedds_internal INTERFACE swarm::idl_cyclone)
endif()
