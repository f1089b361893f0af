swarm_unit_test(plant_airframe_test SOURCES airframe_test.cpp LIBS swarm::plant)
swarm_unit_test(plant_trim_test SOURCES trim_test.cpp LIBS swarm::plant)
swarm_unit_test(plant_control_test SOURCES control_test.cpp LIBS swarm::plant)
swarm_unit_test(plant_six_dof_test SOURCES six_dof_test.cpp LIBS swarm::plant)
