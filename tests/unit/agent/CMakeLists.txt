swarm_unit_test(agent_peer_table_test SOURCES peer_table_test.cpp link_filter_test.cpp
                LIBS swarm::agent)
