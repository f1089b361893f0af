# Plant integration tests: `swarm plant` JSON and errors; the Table 2 run of the 6-DOF swarm
# (added once the in-process engine exists). No DDS.
set(SWARM_PLANT_ITEST ${CMAKE_CURRENT_SOURCE_DIR}/plant)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/plant)
add_test(NAME plant_json
         COMMAND ${CMAKE_COMMAND} -DSWARM_BIN=${SWARM_BIN}
                 -DAIRFRAME=${PROJECT_SOURCE_DIR}/plant/airframes/ultrastick25e.yaml
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/plant -P ${SWARM_PLANT_ITEST}/plant_json.cmake)
set_tests_properties(plant_json PROPERTIES LABELS integration TIMEOUT 60)

# Table 2 flown by nine linearised 6-DOF aircraft (Figs. 18-23): patterns, desired speed bound,
# separation, surface limits; the full 300 s run takes a few seconds, so it stays `integration`.
set(SWARM_PLANT_RUN ${CMAKE_CURRENT_BINARY_DIR}/plant/table2)
add_test(NAME plant_table2_linear6dof
         COMMAND bash -c "set -e; rm -rf '${SWARM_PLANT_RUN}'; \
'$<TARGET_FILE:swarm>' sim '${PROJECT_SOURCE_DIR}/scenarios/paper_table2.yaml' \
--out '${SWARM_PLANT_RUN}'; \
/usr/bin/python3 '${SWARM_PLANT_ITEST}/check_table2.py' '${SWARM_PLANT_RUN}'")
set_tests_properties(plant_table2_linear6dof PROPERTIES LABELS integration TIMEOUT 180)

# The same schedule under the full nonlinear model (beyond the paper), shortened to phases A-B.
set(SWARM_PLANT_RUN_NL ${CMAKE_CURRENT_BINARY_DIR}/plant/table2_nonlinear)
add_test(NAME plant_table2_nonlinear6dof_short
         COMMAND bash -c "set -e; rm -rf '${SWARM_PLANT_RUN_NL}'; \
'$<TARGET_FILE:swarm>' sim '${PROJECT_SOURCE_DIR}/scenarios/paper_table2.yaml' \
--set vehicle.model=nonlinear6dof --duration 200 --out '${SWARM_PLANT_RUN_NL}'; \
/usr/bin/python3 '${SWARM_PLANT_ITEST}/check_table2.py' '${SWARM_PLANT_RUN_NL}' --phases A,B")
set_tests_properties(plant_table2_nonlinear6dof_short PROPERTIES LABELS integration TIMEOUT 180)
