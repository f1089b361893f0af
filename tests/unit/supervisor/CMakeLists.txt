swarm_unit_test(supervisor_unit_test SOURCES membership_test.cpp stall_policy_test.cpp resume_test.cpp
                LIBS swarm::supervisor)
