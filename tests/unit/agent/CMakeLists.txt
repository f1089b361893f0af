swarm_unit_test(agent_unit_test SOURCES peer_table_test.cpp link_filter_test.cpp neighbours_test.cpp
                lockstep_test.cpp network_engine_test.cpp age_stats_test.cpp
                time_source_test.cpp interest_test.cpp
                LIBS swarm::agent_core)
