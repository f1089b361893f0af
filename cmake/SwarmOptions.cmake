# Project-wide build options as INTERFACE targets (linked PRIVATE), never global flags.

add_library(swarm_warnings INTERFACE)
add_library(swarm::warnings ALIAS swarm_warnings)
target_compile_options(swarm_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
  -Wold-style-cast -Wcast-align -Woverloaded-virtual -Wdouble-promotion
  -Wimplicit-fallthrough>)
# Warnings as errors: on in the `default` preset, i.e. in the test command and CI, so that a
# warning cannot land; off for a plain `cmake` configure (another compiler may warn differently).
option(SWARM_WERROR "Treat the project's compiler warnings as errors" OFF)
if(SWARM_WERROR)
  # gcc 12's -Wmaybe-uninitialized fires on Eigen's fixed-size members initialised by Zero()
  # (recorder resample test): it stays a warning, every other one is an error.
  target_compile_options(swarm_warnings INTERFACE
    $<$<COMPILE_LANGUAGE:CXX>:-Werror -Wno-error=maybe-uninitialized>)
endif()

option(SWARM_SANITIZERS "Build with address and undefined-behaviour sanitizers" OFF)
add_library(swarm_sanitizers INTERFACE)
add_library(swarm::sanitizers ALIAS swarm_sanitizers)
# Fuzzing (tests/fuzz, preset `fuzz`): libFuzzer needs clang; every library gets its coverage
# instrumentation, and a UB report stops the run (a finding, not a log line).
option(SWARM_FUZZ "Build the libFuzzer targets (clang only; implies SWARM_SANITIZERS)" OFF)
if(SWARM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SWARM_FUZZ needs clang (libFuzzer): use the `fuzz` preset")
  endif()
  set(SWARM_SANITIZERS ON)
endif()
if(SWARM_SANITIZERS)
  target_compile_options(swarm_sanitizers INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(swarm_sanitizers INTERFACE -fsanitize=address,undefined)
endif()
if(SWARM_FUZZ)
  target_compile_options(swarm_sanitizers INTERFACE -fsanitize=fuzzer-no-link
                         -fno-sanitize-recover=undefined)
  target_link_options(swarm_sanitizers INTERFACE -fno-sanitize-recover=undefined)
endif()

# swarm_add_command(<target> SOURCES ...  LIBS ...)
# A subcommand of the `swarm` executable lives with its component as an OBJECT library; its
# translation unit self-registers (see app/include/swarm/app/command.hpp). Object libraries are
# linked whole into the executable, so registration cannot be dropped by the linker.
function(swarm_add_command target)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_library(${target} OBJECT ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE swarm::app_api ${ARG_LIBS} swarm::warnings swarm::sanitizers)
  set_property(GLOBAL APPEND PROPERTY SWARM_COMMAND_TARGETS ${target})
endfunction()
