# Fault campaign (issue 16, scripts/faults.py, docs/robustness.md): seeded SIGKILL and
# SIGSTOP + SIGCONT of agents, supervisor and recorder during real launches over Cyclone DDS on
# loopback, realtime and lockstep. Short: one run per mode, 4 agents, 12 s (label integration);
# the longer campaign is `slow`. Domains 43-44.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(_faults_py ${PROJECT_SOURCE_DIR}/scripts/faults.py)
set(_faults_scenario ${PROJECT_SOURCE_DIR}/scenarios/paper_table2_pointmass.yaml)
add_test(NAME faults.campaign_short
         COMMAND ${Python3_EXECUTABLE} ${_faults_py} --swarm ${SWARM_BIN}
                 --scenario ${_faults_scenario} --out ${CMAKE_CURRENT_BINARY_DIR}/faults/short
                 --domain 43 --seed 16 --runs 1 --faults 3 --agents 4 --duration 12)
set_tests_properties(faults.campaign_short PROPERTIES LABELS integration TIMEOUT 300 PROCESSORS 2)
add_test(NAME faults.campaign_long
         COMMAND ${Python3_EXECUTABLE} ${_faults_py} --swarm ${SWARM_BIN}
                 --scenario ${_faults_scenario} --out ${CMAKE_CURRENT_BINARY_DIR}/faults/long
                 --domain 44 --seed 1 --runs 5 --faults 4 --agents 6 --duration 20)
set_tests_properties(faults.campaign_long PROPERTIES LABELS "integration;slow" TIMEOUT 1800
                     PROCESSORS 2)
# A SIGKILLed supervisor resumes the schedule and a SIGKILLed recorder appends
# (`swarm launch --restart`, tests/integration/faults/restart.py): realtime, 4 agents, 14 s,
# about 30 s. Domain 46.
add_test(NAME faults.restart_cyclonedds
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_LIST_DIR}/faults/restart.py
                 --swarm ${SWARM_BIN} --scenario ${_faults_scenario} --dds cyclonedds
                 --out ${CMAKE_CURRENT_BINARY_DIR}/faults/restart_cyclonedds --domain 46)
set_tests_properties(faults.restart_cyclonedds PROPERTIES LABELS integration TIMEOUT 240
                     PROCESSORS 2)
# SIGKILL of `swarm launch --restart` while it restarts the supervisor leaves no process behind,
# the restarted supervisor included (tests/integration/faults/kill_during_restart.py): realtime,
# 4 agents, the launcher killed 0, 12, 50 and 300 ms after the supervisor; about 40 s. Domain 48.
add_test(NAME faults.kill_during_restart
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_LIST_DIR}/faults/kill_during_restart.py
                 --swarm ${SWARM_BIN} --scenario ${_faults_scenario} --dds cyclonedds
                 --out ${CMAKE_CURRENT_BINARY_DIR}/faults/kill_during_restart --domain 48
                 --delays 0,0.012,0.05,0.3)
set_tests_properties(faults.kill_during_restart PROPERTIES LABELS integration TIMEOUT 240
                     PROCESSORS 2)
