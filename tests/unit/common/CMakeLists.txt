swarm_unit_test(common_unit_test PURE SOURCES env_test.cpp file_test.cpp yaml_test.cpp LIBS swarm::common yaml-cpp)
