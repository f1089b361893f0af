swarm_unit_test(common_unit_test PURE SOURCES file_test.cpp yaml_test.cpp LIBS swarm::common yaml-cpp)
