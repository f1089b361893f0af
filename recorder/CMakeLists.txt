# Recording and replay.
# - swarm_recorder_storage: the storage interface, the SQLite backend, the summary of a recording,
#   the replay timing logic and the state resampler (pure: no DDS, no middleware, no printing).
# - swarm_recorder: adds the Recorder (subscribes through the mw seam and stores via the storage
#   interface); `swarm launch` can link it to record every run.
find_package(SQLite3 REQUIRED)

add_library(swarm_recorder_storage STATIC
  src/sqlite_storage.cpp
  src/info.cpp
  src/player.cpp
  src/resample.cpp
  src/mcap_writer.cpp
)
add_library(swarm::recorder_storage ALIAS swarm_recorder_storage)
# MCAP chunk compression (optional: libzstd-dev, liblz4-dev from Debian, see scripts/setup.sh).
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(ZSTD QUIET IMPORTED_TARGET libzstd)
  pkg_check_modules(LZ4 QUIET IMPORTED_TARGET liblz4)
endif()
if(ZSTD_FOUND)
  target_compile_definitions(swarm_recorder_storage PRIVATE SWARM_MCAP_ZSTD)
  target_link_libraries(swarm_recorder_storage PRIVATE PkgConfig::ZSTD)
else()
  message(WARNING "libzstd not found: MCAP files are written without zstd compression")
endif()
if(LZ4_FOUND)
  target_compile_definitions(swarm_recorder_storage PRIVATE SWARM_MCAP_LZ4)
  target_link_libraries(swarm_recorder_storage PRIVATE PkgConfig::LZ4)
else()
  message(WARNING "liblz4 not found: MCAP files are written without lz4 compression")
endif()
target_include_directories(swarm_recorder_storage PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_recorder_storage
                      PUBLIC swarm::common swarm::guidance nlohmann_json::nlohmann_json
                      PRIVATE SQLite::SQLite3 swarm::warnings swarm::sanitizers)

add_library(swarm_recorder STATIC src/recorder.cpp)
add_library(swarm::recorder ALIAS swarm_recorder)
target_link_libraries(swarm_recorder PUBLIC swarm::recorder_storage swarm::mw Threads::Threads
                      PRIVATE swarm::warnings swarm::sanitizers)

# The analysis of a recording (`swarm analyze`, and the summary of `swarm launch`): states ->
# frames -> sim::make_summary. No DDS: decodes with swarm::codec (as `swarm export` does).
add_library(swarm_recorder_analysis STATIC src/analysis.cpp)
add_library(swarm::recorder_analysis ALIAS swarm_recorder_analysis)
target_link_libraries(swarm_recorder_analysis PUBLIC swarm::recorder_storage swarm::sim
                      PRIVATE swarm::codec swarm::warnings swarm::sanitizers)

# Middleware versions recorded in every file's metadata (config packages only, no headers).
set(mw_versions "")
if(SWARM_WITH_FASTDDS)
  find_package(fastrtps QUIET)
  string(APPEND mw_versions "fastdds ${fastrtps_VERSION}")
endif()
if(SWARM_WITH_CYCLONEDDS)
  find_package(CycloneDDS QUIET)
  if(mw_versions)
    string(APPEND mw_versions ", ")
  endif()
  string(APPEND mw_versions "cyclonedds ${CycloneDDS_VERSION}")
endif()

# Subcommands of `swarm` (self-registering OBJECT libraries).
swarm_add_command(swarm_cmd_info SOURCES src/info_command.cpp LIBS swarm::recorder_storage)
swarm_add_command(swarm_cmd_record SOURCES src/record_command.cpp
                  LIBS swarm::recorder swarm::recorder_mcap swarm::sim spdlog::spdlog)
target_compile_definitions(swarm_cmd_record PRIVATE SWARM_MW_VERSIONS="${mw_versions}")
swarm_add_command(swarm_cmd_replay SOURCES src/replay_command.cpp
                  LIBS swarm::recorder spdlog::spdlog)
# MCAP export (writer: pure bytes, in recorder_storage; the mapping of swarm messages to JSON
# channels and the 3D scene: swarm_recorder_mcap).
add_library(swarm_recorder_mcap STATIC src/mcap_export.cpp src/json_channels.cpp)
add_library(swarm::recorder_mcap ALIAS swarm_recorder_mcap)
target_link_libraries(swarm_recorder_mcap PUBLIC swarm::recorder_storage
                      PRIVATE swarm::codec swarm::warnings swarm::sanitizers)

# The live view (`swarm view --live`): our RFC 6455 server (websocket.cpp: handshake, frames;
# foxglove_server.cpp: the Foxglove WebSocket protocol over POSIX sockets) fed by a Recorder.
add_library(swarm_recorder_live STATIC src/websocket.cpp src/foxglove_server.cpp src/live_view.cpp)
add_library(swarm::recorder_live ALIAS swarm_recorder_live)
target_link_libraries(swarm_recorder_live PUBLIC swarm::recorder_mcap swarm::recorder_storage
                      PRIVATE swarm::codec nlohmann_json::nlohmann_json swarm::warnings
                              swarm::sanitizers)

swarm_add_command(swarm_cmd_export SOURCES src/export_command.cpp
                  LIBS swarm::recorder_storage swarm::recorder_mcap swarm::recorder_analysis
                       swarm::codec spdlog::spdlog)
swarm_add_command(swarm_cmd_analyze SOURCES src/analyze_command.cpp
                  LIBS swarm::recorder_analysis spdlog::spdlog)
