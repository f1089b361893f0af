swarm_unit_test(sweep_unit_test SOURCES sweep_test.cpp results_test.cpp threshold_test.cpp LIBS swarm::sweep swarm::common)
