find_package(SQLite3 REQUIRED)
swarm_unit_test(recorder_unit_test PURE
                SOURCES storage_test.cpp info_test.cpp player_test.cpp resample_test.cpp
                        csv_test.cpp mcap_writer_test.cpp websocket_test.cpp analysis_test.cpp
                LIBS swarm::recorder_storage swarm::recorder_live swarm::recorder_analysis
                     swarm::codec SQLite::SQLite3 nlohmann_json::nlohmann_json)
target_include_directories(recorder_unit_test PRIVATE ${PROJECT_SOURCE_DIR}/recorder/src)
target_compile_definitions(recorder_unit_test PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The compression test (mcap_writer_test.cpp) decompresses the chunks with the libraries themselves.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(TEST_ZSTD QUIET IMPORTED_TARGET libzstd)
  pkg_check_modules(TEST_LZ4 QUIET IMPORTED_TARGET liblz4)
endif()
if(TEST_ZSTD_FOUND AND TEST_LZ4_FOUND)
  target_compile_definitions(recorder_unit_test PRIVATE SWARM_TEST_ZSTD SWARM_TEST_LZ4)
  target_link_libraries(recorder_unit_test PRIVATE PkgConfig::TEST_ZSTD PkgConfig::TEST_LZ4)
endif()
