swarm_unit_test(guidance_potential_test SOURCES potential_test.cpp LIBS swarm::guidance)
swarm_unit_test(guidance_neighbours_test SOURCES neighbours_test.cpp LIBS swarm::guidance)
swarm_unit_test(guidance_analysis_test SOURCES analysis_test.cpp LIBS swarm::guidance)
swarm_unit_test(guidance_commands_test SOURCES commands_test.cpp LIBS swarm::guidance)
