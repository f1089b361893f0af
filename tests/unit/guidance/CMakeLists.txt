swarm_unit_test(guidance_unit_test
                SOURCES potential_test.cpp neighbours_test.cpp analysis_test.cpp commands_test.cpp
                        metrics_test.cpp formation_sim_test.cpp cell_list_test.cpp
                LIBS swarm::guidance)
