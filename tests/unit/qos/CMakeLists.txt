swarm_unit_test(qos_profiles_test SOURCES profiles_test.cpp LIBS swarm::qos)
# Both backends create entities with the same effective QoS (read back from the vendor entity).
swarm_unit_test(qos_effective_test SOURCES effective_qos_test.cpp LIBS swarm::mw)
