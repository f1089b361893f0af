# DDS Security: the keystore's documents (pure) and `swarm keys` (runs openssl).
add_library(swarm_security STATIC src/documents.cpp src/keystore.cpp)
add_library(swarm::security ALIAS swarm_security)
target_include_directories(swarm_security PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_security PUBLIC swarm::mw PRIVATE swarm::warnings swarm::sanitizers)

swarm_add_command(swarm_cmd_keys SOURCES src/keys_command.cpp
                  LIBS swarm::security spdlog::spdlog)
