swarm_unit_test(sim_scenario_test SOURCES scenario_test.cpp LIBS swarm::sim)
target_compile_definitions(sim_scenario_test PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
swarm_unit_test(sim_engine_test SOURCES engine_test.cpp LIBS swarm::sim)
swarm_unit_test(sim_scenario_strict_test SOURCES scenario_strict_test.cpp
                LIBS swarm::sim swarm::sweep swarm::plant)
