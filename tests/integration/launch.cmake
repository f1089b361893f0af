# swarm launch records every run through the real `swarm record` process (issue 6).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME launch.records_every_run
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/launch/record_check.py
                   ${SWARM_BIN} ${PROJECT_SOURCE_DIR}/scenarios/paper_table2_pointmass.yaml 38)
  set_tests_properties(launch.records_every_run PROPERTIES LABELS integration TIMEOUT 180)
endif()
