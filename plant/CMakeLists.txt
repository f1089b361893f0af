# Pure plant library: vehicle models (point mass, 6-DOF), airframe data, trim, linearisation,
# controller, integrators. Plain structs and Eigen only; no DDS, no printing.
add_library(swarm_plant STATIC
  src/point_mass.cpp
  src/factory.cpp
  src/airframe.cpp
  src/aircraft.cpp
  src/trim.cpp
  src/control.cpp
  src/six_dof.cpp
)
add_library(swarm::plant ALIAS swarm_plant)
target_include_directories(swarm_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(swarm_plant PRIVATE
  SWARM_PLANT_AIRFRAME_DIR="${CMAKE_CURRENT_SOURCE_DIR}/airframes")
target_link_libraries(swarm_plant PUBLIC Eigen3::Eigen swarm::common
                      PRIVATE swarm::guidance
                      PRIVATE yaml-cpp swarm::warnings swarm::sanitizers)

swarm_add_command(swarm_cmd_plant SOURCES cmd/plant_command.cpp
                  LIBS swarm::plant nlohmann_json::nlohmann_json)
