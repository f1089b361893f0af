# idlc_generate writes into CMAKE_CURRENT_BINARY_DIR, which the parent sets to
# gen/swarm_idl_cyclone so that the header is reached as "swarm_idl_cyclone/swarm.h".
find_package(CycloneDDS REQUIRED)
idlc_generate(TARGET swarm_idl_cyclone_sources FILES ${SWARM_IDL_FILE})
# Compile the generated C once, here, instead of into every user of the INTERFACE target.
add_library(swarm_idl_cyclone STATIC)
add_library(swarm::idl_cyclone ALIAS swarm_idl_cyclone)
target_link_libraries(swarm_idl_cyclone PRIVATE swarm_idl_cyclone_sources
                      PUBLIC CycloneDDS::ddsc)
target_include_directories(swarm_idl_cyclone SYSTEM PUBLIC ${SWARM_IDL_GEN_DIR})
