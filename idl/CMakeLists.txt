# Code generated from swarm.idl at BUILD time (nothing generated is committed):
#   swarm_idl_fastdds  fastddsgen (no -typeobject: Cyclone 0.10 rejects Fast's type information)
#   swarm_idl_cyclone  idlc via idlc_generate
# Both generators write swarm.h, so each writes into its own directory under gen/ and users
# include "swarm_idl_fastdds/swarm.h" or "swarm_idl_cyclone/swarm.h" (both may be on one path).
set(SWARM_IDL_FILE ${CMAKE_CURRENT_SOURCE_DIR}/swarm.idl)
set(SWARM_IDL_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)

if(SWARM_WITH_FASTDDS)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps REQUIRED)
  find_program(FASTDDSGEN fastddsgen REQUIRED)
  set(out ${SWARM_IDL_GEN_DIR}/swarm_idl_fastdds)
  set(generated ${out}/swarm.h ${out}/swarm.cxx ${out}/swarmPubSubTypes.h ${out}/swarmPubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${generated}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out}
    COMMAND ${FASTDDSGEN} -replace -d ${out} ${SWARM_IDL_FILE}
    DEPENDS ${SWARM_IDL_FILE}
    COMMENT "fastddsgen swarm.idl"
    VERBATIM)
  add_library(swarm_idl_fastdds STATIC ${out}/swarm.cxx ${out}/swarmPubSubTypes.cxx)
  add_library(swarm::idl_fastdds ALIAS swarm_idl_fastdds)
  target_include_directories(swarm_idl_fastdds SYSTEM PUBLIC ${SWARM_IDL_GEN_DIR})
  target_link_libraries(swarm_idl_fastdds PUBLIC fastrtps fastcdr)
endif()

if(SWARM_WITH_CYCLONEDDS)
  add_subdirectory(cyclonedds ${SWARM_IDL_GEN_DIR}/swarm_idl_cyclone)
endif()
