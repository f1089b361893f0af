# The fuzz build (SWARM_FUZZ, preset `fuzz`) builds only the fuzz targets (tests/fuzz/).
if(SWARM_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

find_package(GTest REQUIRED)
include(GoogleTest)

# swarm_unit_test(<name> SOURCES ... LIBS ...): a gtest binary whose cases get the `unit` label.
function(swarm_unit_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main
                        swarm::warnings swarm::sanitizers)
  gtest_discover_tests(${name} PROPERTIES LABELS unit TIMEOUT 120 DISCOVERY_TIMEOUT 30)
endfunction()

# Each component adds its own tests from tests/unit/<component>/CMakeLists.txt.
file(GLOB unit_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/unit/*)
foreach(dir IN LISTS unit_dirs)
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
add_subdirectory(fuzz)  # the corpora replayed as unit tests
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/CMakeLists.txt)
  add_subdirectory(integration)
endif()

# Habits: the tree stays clang-format clean (label unit, so the default and unit presets run it).
find_program(SWARM_CLANG_FORMAT NAMES clang-format clang-format-14)
if(SWARM_CLANG_FORMAT)
  add_test(NAME format.clang_format
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format.sh ${SWARM_CLANG_FORMAT})
  set_tests_properties(format.clang_format PROPERTIES LABELS unit TIMEOUT 120)
endif()

# The README's layer table matches the includes (scripts/check-layers.py): cheap, label unit.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME lint.layers COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-layers.py
                                    ${PROJECT_SOURCE_DIR})
  set_tests_properties(lint.layers PROPERTIES LABELS unit TIMEOUT 60)
endif()

# clang-tidy with the checks of .clang-tidy over the project's own sources (scripts/check-tidy.sh,
# two files at a time over the compile database): label lint, in the default test command (the
# default preset excludes only slow and fuzz), not in the unit preset. It takes both cores of CI
# (PROCESSORS 2), so that no realtime DDS test runs beside it. Needs compile_commands.json
# (CMAKE_EXPORT_COMPILE_COMMANDS, top CMakeLists.txt) and the built tree (generated IDL headers): ctest runs
# after the build.
find_program(SWARM_CLANG_TIDY NAMES clang-tidy clang-tidy-14)
if(SWARM_CLANG_TIDY)
  add_test(NAME lint.clang_tidy
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-tidy.sh ${PROJECT_BINARY_DIR} ${SWARM_CLANG_TIDY})
  set_tests_properties(lint.clang_tidy PROPERTIES LABELS lint TIMEOUT 900 PROCESSORS 2)
endif()
