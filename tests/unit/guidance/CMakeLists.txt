swarm_unit_test(guidance_unit_test PURE
                SOURCES potential_test.cpp neighbours_test.cpp analysis_test.cpp commands_test.cpp
                        metrics_test.cpp formation_sim_test.cpp cell_list_test.cpp
                LIBS swarm::guidance)
# The delay theory (issue 19): scripts/ring_delay_theory.py --check compares its linearisation of
# the ring with the finite-difference Jacobian of guidance::velocity_field computed by this probe.
add_executable(ring_jacobian_probe ring_jacobian_probe.cpp)
target_link_libraries(ring_jacobian_probe PRIVATE swarm::guidance nlohmann_json::nlohmann_json
                      swarm::warnings)
add_test(NAME theory.ring_delay_check
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/ring_delay_theory.py
          ${PROJECT_SOURCE_DIR}/scenarios/paper_table2_pointmass.yaml
          --check $<TARGET_FILE:ring_jacobian_probe>)
set_tests_properties(theory.ring_delay_check PROPERTIES LABELS unit TIMEOUT 300)
# The targets that build every binary the unit (and pure) tests run (tests/CMakeLists.txt).
add_dependencies(swarm_unit_tests ring_jacobian_probe)
add_dependencies(swarm_pure_unit_tests ring_jacobian_probe)
