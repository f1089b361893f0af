# Pure guidance library: potentials, velocity field, neighbour index, analysis, link model,
# metrics. Plain structs and Eigen only; no DDS, no printing.
add_library(swarm_guidance STATIC
  src/potential.cpp
  src/link_model.cpp
  src/neighbours.cpp
  src/cell_list.cpp
  src/analysis.cpp
  src/commands.cpp
  src/metrics.cpp
)
add_library(swarm::guidance ALIAS swarm_guidance)
target_include_directories(swarm_guidance PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_guidance PUBLIC Eigen3::Eigen nanoflann::nanoflann swarm::common
                      PRIVATE swarm::warnings swarm::sanitizers)
# The repulsion kernel's AVX2 and scalar forms must round identically: no fused multiply-add
# (GCC's ISO mode already defaults to this; explicit because the results depend on it).
set_source_files_properties(src/potential.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
