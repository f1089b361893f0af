swarm_unit_test(link_unit_test PURE SOURCES link_model_test.cpp LIBS swarm::guidance)
