find_package(SQLite3 REQUIRED)
swarm_unit_test(recorder_storage_test SOURCES storage_test.cpp LIBS swarm::recorder_storage SQLite::SQLite3)
swarm_unit_test(recorder_info_test SOURCES info_test.cpp LIBS swarm::recorder_storage)
swarm_unit_test(recorder_player_test SOURCES player_test.cpp LIBS swarm::recorder_storage)
swarm_unit_test(recorder_resample_test SOURCES resample_test.cpp LIBS swarm::recorder_storage)
swarm_unit_test(recorder_csv_test SOURCES csv_test.cpp LIBS swarm::codec)
target_include_directories(recorder_csv_test PRIVATE ${PROJECT_SOURCE_DIR}/recorder/src)
swarm_unit_test(recorder_mcap_writer_test SOURCES mcap_writer_test.cpp
                LIBS swarm::recorder_storage swarm::codec nlohmann_json::nlohmann_json)
target_include_directories(recorder_mcap_writer_test PRIVATE ${PROJECT_SOURCE_DIR}/recorder/src)
swarm_unit_test(recorder_websocket_test SOURCES websocket_test.cpp
                LIBS swarm::recorder_live nlohmann_json::nlohmann_json)
