swarm_unit_test(security_unit_test SOURCES keys_test.cpp LIBS swarm::security swarm::mw)
