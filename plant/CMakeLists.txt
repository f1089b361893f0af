# Pure plant library: vehicle models (point mass, 6-DOF), airframe data, trim, linearisation,
# controller, integrators. Plain structs and Eigen only; no DDS, no printing.
add_library(swarm_plant STATIC
  src/point_mass.cpp
  src/factory.cpp
)
add_library(swarm::plant ALIAS swarm_plant)
target_include_directories(swarm_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_plant PUBLIC Eigen3::Eigen swarm::common
                      PRIVATE swarm::warnings swarm::sanitizers)
