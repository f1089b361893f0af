swarm_unit_test(security_keys_test SOURCES keys_test.cpp LIBS swarm::security swarm::mw)
