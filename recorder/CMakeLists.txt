# Recording and replay. swarm_recorder: the storage interface, the SQLite backend, the summary of
# a recording and the replay timing logic (pure: no DDS headers, no printing).
find_package(SQLite3 REQUIRED)

add_library(swarm_recorder STATIC
  src/sqlite_storage.cpp
  src/info.cpp
  src/player.cpp
  src/resample.cpp
)
add_library(swarm::recorder ALIAS swarm_recorder)
target_include_directories(swarm_recorder PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_recorder PUBLIC swarm::common swarm::guidance nlohmann_json::nlohmann_json
                      PRIVATE SQLite::SQLite3 swarm::warnings swarm::sanitizers)

# Storage throughput benchmark (bench/ does not exist on main, so it lives here).
if(SWARM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(recorder_bench bench/recorder_bench.cpp)
  target_link_libraries(recorder_bench PRIVATE swarm::recorder benchmark::benchmark
                        swarm::warnings swarm::sanitizers)
endif()

# Subcommands of `swarm` (self-registering OBJECT libraries).
swarm_add_command(swarm_cmd_info SOURCES src/info_command.cpp LIBS swarm::recorder)
