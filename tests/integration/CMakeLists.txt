# Integration tests: real executables (and real DDS), label `integration`, each with a TIMEOUT and
# its own DDS domain id. Each component contributes one <component>.cmake file here.
set(SWARM_BIN $<TARGET_FILE:swarm>)
file(GLOB integration_parts ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(part IN LISTS integration_parts)
  include(${part})
endforeach()
