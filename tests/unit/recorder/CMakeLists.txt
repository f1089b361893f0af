find_package(SQLite3 REQUIRED)
swarm_unit_test(recorder_unit_test
                SOURCES storage_test.cpp info_test.cpp player_test.cpp resample_test.cpp
                        csv_test.cpp mcap_writer_test.cpp
                LIBS swarm::recorder_storage swarm::codec SQLite::SQLite3
                     nlohmann_json::nlohmann_json)
target_include_directories(recorder_unit_test PRIVATE ${PROJECT_SOURCE_DIR}/recorder/src)
