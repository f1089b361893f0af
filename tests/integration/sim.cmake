# Integration tests of `swarm sim` / `swarm check` (no DDS): the real executable on the paper's
# scenarios for several seeds, checked on its summary.json; broken scenarios exit 2 with the
# documented message; Ctrl-C writes the partial run and exits 130.
set(SIM_IT_DIR ${CMAKE_CURRENT_SOURCE_DIR}/sim)
set(SIM_OUT ${CMAKE_CURRENT_BINARY_DIR}/sim)
find_program(SWARM_PYTHON3 python3 REQUIRED)

# Table 1 (Section III): double ring in the y-z plane, single ring in y-z, single ring in x-y;
# the paper's limits |xdot - u_c| <= 5 m/s and separation >= 1 m.
foreach(seed 1 2 3)
  add_test(NAME sim.paper_table1.seed${seed}
    COMMAND sh -c "\"$1\" sim \"$2\" --seed ${seed} --out \"$3\" && \"$4\" \"$5\" \"$3/summary.json\" \
      --phase A:2:x --phase B:1:x --phase C:1:z --max-speed-dev 5 --min-separation-after 1"
      sh $<TARGET_FILE:swarm> ${PROJECT_SOURCE_DIR}/scenarios/paper_table1.yaml
      ${SIM_OUT}/table1_seed${seed} ${SWARM_PYTHON3} ${SIM_IT_DIR}/check_patterns.py)
  set_tests_properties(sim.paper_table1.seed${seed} PROPERTIES LABELS integration TIMEOUT 120)
endforeach()

# Table 2 schedule with point masses at 11.3 m/s: double ring in x-y, ring in x-y, ring in y-z;
# |xdot - u_c| <= 3.8 m/s and separation >= 2 m.
foreach(seed 1 2 3)
  add_test(NAME sim.paper_table2_pointmass.seed${seed}
    COMMAND sh -c "\"$1\" sim \"$2\" --seed ${seed} --out \"$3\" && \"$4\" \"$5\" \"$3/summary.json\" \
      --phase A:2:z --phase B:1:z --phase C:1:x --max-speed-dev 3.8 --min-separation-after 2"
      sh $<TARGET_FILE:swarm> ${PROJECT_SOURCE_DIR}/scenarios/paper_table2_pointmass.yaml
      ${SIM_OUT}/table2_seed${seed} ${SWARM_PYTHON3} ${SIM_IT_DIR}/check_patterns.py)
  set_tests_properties(sim.paper_table2_pointmass.seed${seed} PROPERTIES
    LABELS integration TIMEOUT 120)
endforeach()

# Broken scenarios: exit code 2 and the documented FILE:LINE: field '...': message.
function(sim_bad_scenario name regex)
  add_test(NAME sim.bad.${name}
    COMMAND ${SWARM_PYTHON3} ${SIM_IT_DIR}/run_and_check.py --rc 2 --stderr "${regex}" --
      $<TARGET_FILE:swarm> sim ${SIM_IT_DIR}/bad/${name}.yaml --out ${SIM_OUT}/bad_${name})
  set_tests_properties(sim.bad.${name} PROPERTIES LABELS integration TIMEOUT 30)
endfunction()
sim_bad_scenario(out_of_range
  "out_of_range.yaml:7: field 'phases\\[1\\]\\.mu': value 99 out of range \\[-10, 10\\]")
sim_bad_scenario(unknown_key
  "unknown_key.yaml:5: field 'network\\.sensing_radus': unknown key \\(did you mean 'sensing_radius'\\?\\)")
sim_bad_scenario(syntax "syntax.yaml:[0-9]+: YAML syntax error")
sim_bad_scenario(missing_t_start
  "missing_t_start.yaml:4: field 'phases\\[1\\]': 't_start' is required after the first phase")
sim_bad_scenario(bad_type "bad_type.yaml:2: field 'agents\\.count': value 'ten' is not an integer")
sim_bad_scenario(crowded "agents\\.init: cannot place agent")

add_test(NAME sim.bad.override
  COMMAND ${SWARM_PYTHON3} ${SIM_IT_DIR}/run_and_check.py --rc 2
    --stderr "--set phases\\[0\\]\\.mu=99: field 'phases\\[0\\]\\.mu': value 99 out of range" --
    $<TARGET_FILE:swarm> sim ${PROJECT_SOURCE_DIR}/scenarios/paper_table1.yaml
    --set phases[0].mu=99 --out ${SIM_OUT}/bad_override)
add_test(NAME sim.check.bad_scenario
  COMMAND ${SWARM_PYTHON3} ${SIM_IT_DIR}/run_and_check.py --rc 2
    --stderr "out_of_range.yaml:7: field 'phases\\[1\\]\\.mu'" --
    $<TARGET_FILE:swarm> check ${SIM_IT_DIR}/bad/out_of_range.yaml)
set_tests_properties(sim.bad.override sim.check.bad_scenario PROPERTIES
  LABELS integration TIMEOUT 30)

# `swarm check` reports the paper's known violation: Table 1 breaks Eq. 32 (errata item 5).
add_test(NAME sim.check.table1_eq32
  COMMAND ${SWARM_PYTHON3} ${SIM_IT_DIR}/run_and_check.py --rc 0 --stdout "WARN Eq\\. 32 violated" --
    $<TARGET_FILE:swarm> check ${PROJECT_SOURCE_DIR}/scenarios/paper_table1.yaml)
set_tests_properties(sim.check.table1_eq32 PROPERTIES LABELS integration TIMEOUT 30)

# Ctrl-C: a long run interrupted after 1.5 s exits 130 and still writes its partial results.
add_test(NAME sim.interrupt_writes_partial_run
  COMMAND ${SWARM_PYTHON3} ${SIM_IT_DIR}/run_and_check.py --rc 130 --sigint-after 1.5
    --file ${SIM_OUT}/interrupt/trajectory.csv --file ${SIM_OUT}/interrupt/summary.json
    --json-true ${SIM_OUT}/interrupt/summary.json:interrupted --
    $<TARGET_FILE:swarm> sim ${PROJECT_SOURCE_DIR}/scenarios/paper_table1.yaml
    --duration 100000 --out ${SIM_OUT}/interrupt)
set_tests_properties(sim.interrupt_writes_partial_run PROPERTIES LABELS integration TIMEOUT 60)
