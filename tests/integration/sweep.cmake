# Integration tests of `swarm sweep` (issue 7) with --engine sim (no DDS): a 2 x 2 x 2-seed sweep
# end to end, SIGKILL + resume, SIGINT + resume, results equal a rerun; zero impairment equals
# none; bad sweep files exit 2 with FILE:LINE.
set(SWEEP_IT_DIR ${CMAKE_CURRENT_SOURCE_DIR}/sweep)
set(SWEEP_OUT ${CMAKE_CURRENT_BINARY_DIR}/sweep)
find_program(SWARM_PYTHON3 python3 REQUIRED)

foreach(what e2e zero)
  add_test(NAME sweep.${what}
    COMMAND ${SWARM_PYTHON3} ${SWEEP_IT_DIR}/sweep_check.py $<TARGET_FILE:swarm> ${SWEEP_IT_DIR}
            ${SWEEP_OUT} ${what})
  set_tests_properties(sweep.${what} PROPERTIES LABELS integration TIMEOUT 180)
endforeach()

add_test(NAME sweep.bad.axis
  COMMAND ${SWARM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/sim/run_and_check.py --rc 2
    --stderr "bad_axis\\.yaml:6: field 'axes\\[0\\]\\.values': expected a non-empty list" --
    $<TARGET_FILE:swarm> sweep ${SWEEP_IT_DIR}/bad_axis.yaml --out ${SWEEP_OUT}/bad_axis)
add_test(NAME sweep.bad.value
  COMMAND ${SWARM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/sim/run_and_check.py --rc 2
    --stderr "bad_value\\.yaml: run loss=1\\.5\\+seed=1: --set network\\.links\\.loss=1\\.5: field 'network\\.links\\.loss': value 1\\.5 out of range" --
    $<TARGET_FILE:swarm> sweep ${SWEEP_IT_DIR}/bad_value.yaml --out ${SWEEP_OUT}/bad_value)
set_tests_properties(sweep.bad.axis sweep.bad.value PROPERTIES LABELS integration TIMEOUT 30)
