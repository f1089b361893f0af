swarm_unit_test(sim_unit_test SOURCES scenario_test.cpp engine_test.cpp scenario_strict_test.cpp
                LIBS swarm::sim swarm::sweep swarm::plant)
target_compile_definitions(sim_unit_test PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
