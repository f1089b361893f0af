swarm_unit_test(link_model_test SOURCES link_model_test.cpp LIBS swarm::guidance)
