swarm_unit_test(guidance_potential_test SOURCES potential_test.cpp LIBS swarm::guidance)
swarm_unit_test(guidance_neighbours_test SOURCES neighbours_test.cpp LIBS swarm::guidance)
