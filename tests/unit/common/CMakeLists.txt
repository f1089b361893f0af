swarm_unit_test(common_file_test SOURCES file_test.cpp LIBS swarm::common)
swarm_unit_test(common_yaml_test SOURCES yaml_test.cpp LIBS swarm::common yaml-cpp)
