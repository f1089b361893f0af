# The fuzz build (SWARM_FUZZ, preset `fuzz`) builds only the fuzz targets (tests/fuzz/).
if(SWARM_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

find_package(GTest REQUIRED)
include(GoogleTest)

# Every binary the `unit` tests run: `cmake --build DIR --target swarm_unit_tests` builds just
# those. PURE marks the tests of the pure libraries (no DDS): they also get the label `pure`, and
# the target swarm_pure_unit_tests builds them (the sanitizer run of scripts/test.sh, build-asan/).
add_custom_target(swarm_unit_tests)
add_custom_target(swarm_pure_unit_tests)

# swarm_unit_test(<name> [PURE] SOURCES ... LIBS ...): a gtest binary whose cases get the `unit`
# label (and `pure` with PURE).
function(swarm_unit_test name)
  cmake_parse_arguments(ARG "PURE" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main
                        swarm::warnings swarm::sanitizers)
  if(ARG_PURE)
    # A directory label reaches the discovered tests too (one unit directory per component).
    set_property(DIRECTORY APPEND PROPERTY LABELS pure)
    add_dependencies(swarm_pure_unit_tests ${name})
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS unit TIMEOUT 120 DISCOVERY_TIMEOUT 30)
  add_dependencies(swarm_unit_tests ${name})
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
