find_package(SQLite3 REQUIRED)
swarm_unit_test(recorder_storage_test SOURCES storage_test.cpp LIBS swarm::recorder SQLite::SQLite3)
swarm_unit_test(recorder_info_test SOURCES info_test.cpp LIBS swarm::recorder)
swarm_unit_test(recorder_player_test SOURCES player_test.cpp LIBS swarm::recorder)
