# Robustness (issue 16, docs/robustness.md): each probe finding reproduced against the real
# `swarm` executable. Cases without DDS, then real launches on loopback (domains 110-114).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(robust_it ${CMAKE_CURRENT_SOURCE_DIR}/robust/robust_it.py)
set(robust_work ${CMAKE_CURRENT_BINARY_DIR}/robust_it)

function(robust_it case domain timeout)
  add_test(NAME robust.${case}
           COMMAND ${Python3_EXECUTABLE} ${robust_it} ${case} --swarm $<TARGET_FILE:swarm>
                   --traj2rec $<TARGET_FILE:recorder_trajectory_to_recording>
                   --work ${robust_work}/${case} --domain ${domain} --source ${PROJECT_SOURCE_DIR})
  set_tests_properties(robust.${case} PROPERTIES LABELS integration TIMEOUT ${timeout})
endfunction()

robust_it(analyze_absurd_t 0 120)
robust_it(export_escape 0 60)
robust_it(encoding 0 60)
robust_it(config_files 0 120)
robust_it(cli_numbers 0 60)
robust_it(many_agents 0 300)
robust_it(sigkill_launch_lockstep 110 150)
robust_it(sigkill_launch_realtime 111 150)
robust_it(sigkill_sweep 112 150)
robust_it(recorder_dies 113 150)
robust_it(counters_unwritable 114 200)
