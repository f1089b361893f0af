swarm_unit_test(plant_unit_test PURE
                SOURCES airframe_test.cpp trim_test.cpp control_test.cpp six_dof_test.cpp
                LIBS swarm::plant)
