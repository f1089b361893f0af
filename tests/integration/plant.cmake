# Plant integration tests: `swarm plant` JSON and errors; the Table 2 run of the 6-DOF swarm
# (added once the in-process engine exists). No DDS.
set(SWARM_PLANT_ITEST ${CMAKE_CURRENT_SOURCE_DIR}/plant)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/plant)
add_test(NAME plant_json
         COMMAND ${CMAKE_COMMAND} -DSWARM_BIN=${SWARM_BIN}
                 -DAIRFRAME=${PROJECT_SOURCE_DIR}/plant/airframes/ultrastick25e.yaml
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/plant -P ${SWARM_PLANT_ITEST}/plant_json.cmake)
set_tests_properties(plant_json PROPERTIES LABELS integration TIMEOUT 60)
