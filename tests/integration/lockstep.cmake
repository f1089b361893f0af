# Lockstep time mode (issue 5): real `swarm launch --time lockstep` runs on loopback compared
# with `swarm sim` by the hash of every state; domains 170-178.
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND OR NOT TARGET swarm_cmd_agent)
  return()
endif()
set(_ls_cases determinism_cyclonedds determinism_fastdds determinism_mixed kill master_lost mode_mismatch
              interest_cyclonedds interest_fastdds interest_mixed)
set(_ls_domain 170)
foreach(case IN LISTS _ls_cases)
  add_test(NAME lockstep.${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_LIST_DIR}/lockstep/run_lockstep.py
                   --swarm ${SWARM_BIN}
                   --scenario ${PROJECT_SOURCE_DIR}/scenarios/paper_table2_pointmass.yaml
                   --case ${case} --domain ${_ls_domain}
                   --out ${CMAKE_CURRENT_BINARY_DIR}/lockstep/${case})
  set_tests_properties(lockstep.${case} PROPERTIES LABELS integration TIMEOUT 400 PROCESSORS 2)
  math(EXPR _ls_domain "${_ls_domain} + 1")
endforeach()
