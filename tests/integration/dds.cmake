# Distributed swarm (agent/, supervisor/, launch/): real `swarm launch` runs over DDS on
# loopback, one domain per test (30-40 of the agent range 30-59), asserting on recorded data.
# Driver: tests/integration/dds/run_case.py. The three convergence runs fly the Table 2
# point-mass scenario time-compressed 5x (60 s); the others are short and use few agents.
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND OR NOT TARGET swarm_cmd_agent OR NOT TARGET swarm::mw)
  return()
endif()

add_executable(swarm_test_inject ${CMAKE_CURRENT_LIST_DIR}/dds/inject.cpp)
target_link_libraries(swarm_test_inject PRIVATE swarm::mw CLI11::CLI11 swarm::warnings)

set(_dds_scenario ${PROJECT_SOURCE_DIR}/scenarios/paper_table2_pointmass.yaml)
set(_dds_cases converge_cyclonedds converge_fastdds converge_mixed late kill loss radius nan
               interest_cyclonedds interest_fastdds interest_mixed)
set(_dds_domain 30)
foreach(case IN LISTS _dds_cases)
  add_test(NAME dds.${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_LIST_DIR}/dds/run_case.py
                   --swarm ${SWARM_BIN} --scenario ${_dds_scenario} --case ${case}
                   --domain ${_dds_domain} --out ${CMAKE_CURRENT_BINARY_DIR}/dds/${case}
                   --inject $<TARGET_FILE:swarm_test_inject>)
  set_tests_properties(dds.${case} PROPERTIES LABELS integration TIMEOUT 240
                       PROCESSORS 1 RESOURCE_LOCK dds_${case})
  math(EXPR _dds_domain "${_dds_domain} + 1")
endforeach()

# Resource bounds (issue 16): an agent flooded at 10x its state rate; domains 41-42.
set(_dds_domain 41)
foreach(case IN ITEMS flood_cyclonedds flood_fastdds)
  add_test(NAME dds.${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_LIST_DIR}/dds/run_case.py
                   --swarm ${SWARM_BIN} --scenario ${_dds_scenario} --case ${case}
                   --domain ${_dds_domain} --out ${CMAKE_CURRENT_BINARY_DIR}/dds/${case}
                   --inject $<TARGET_FILE:swarm_test_inject>)
  set_tests_properties(dds.${case} PROPERTIES LABELS integration TIMEOUT 180
                       PROCESSORS 2 RESOURCE_LOCK dds_${case})
  math(EXPR _dds_domain "${_dds_domain} + 1")
endforeach()
