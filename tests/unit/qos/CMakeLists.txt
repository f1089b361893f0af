# The profile table, and both backends creating entities with the same effective QoS (read back
# from the vendor entity).
swarm_unit_test(qos_unit_test SOURCES profiles_test.cpp effective_qos_test.cpp
                LIBS swarm::qos swarm::mw)
