cmake_minimum_required(VERSION 3.25)
project(swarmfield VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "UAV swarm formation flight over DDS (bounded bifurcating potential fields)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(SWARM_WITH_FASTDDS "Build the Fast DDS backend" ON)
option(SWARM_WITH_CYCLONEDDS "Build the Cyclone DDS backend" ON)
option(SWARM_BUILD_TESTS "Build the unit and integration tests" ON)
option(SWARM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# A compiler cache pays off when several checkouts (git worktrees) of the project build on one
# machine; CI's fresh machine has no ccache and builds exactly as without this option.
option(SWARM_CCACHE "Compile through ccache when it is installed" ON)
find_program(SWARM_CCACHE_PROGRAM ccache)
if(SWARM_CCACHE AND SWARM_CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${SWARM_CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${SWARM_CCACHE_PROGRAM})
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(SwarmOptions)   # swarm::warnings, swarm::sanitizers, swarm_add_command()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

# Pure libraries first (no DDS), then the middleware seam, then the applications.
set(SWARM_COMPONENTS common guidance plant sim qos idl mw security recorder agent supervisor launch sweep viewer)
foreach(component IN LISTS SWARM_COMPONENTS)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()

add_subdirectory(app)   # the `swarm` executable: links every registered command

if(SWARM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SWARM_BUILD_BENCHMARKS AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

install(TARGETS swarm RUNTIME DESTINATION bin)
