# Registry API used by every command object library.
add_library(swarm_app_api STATIC src/command.cpp)
add_library(swarm::app_api ALIAS swarm_app_api)
target_include_directories(swarm_app_api PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_app_api PUBLIC CLI11::CLI11 swarm::common PRIVATE spdlog::spdlog swarm::warnings)

add_executable(swarm src/main.cpp)
get_property(command_targets GLOBAL PROPERTY SWARM_COMMAND_TARGETS)
target_link_libraries(swarm PRIVATE swarm::app_api spdlog::spdlog ${command_targets}
                      swarm::warnings swarm::sanitizers)
