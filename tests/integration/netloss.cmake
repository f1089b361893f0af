# Real transport loss (issue 19): scripts/lossy-netns.sh drops the configured fraction of UDP
# datagrams inside its network namespace and removes the namespace on any exit. Root only: the
# scripts exit 77 (CTest SKIP) otherwise. Namespaces sf19-it-*; no DDS.
find_program(SWARM_PYTHON3 python3 REQUIRED)
foreach(what drop signals)
  add_test(NAME netloss.${what}
    COMMAND ${SWARM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/netloss/lossy_netns_check.py
            ${PROJECT_SOURCE_DIR} ${what})
  set_tests_properties(netloss.${what} PROPERTIES LABELS integration TIMEOUT 120
                       SKIP_RETURN_CODE 77 RESOURCE_LOCK sf19-netns)
endforeach()

# `swarm sweep --engine realtime` with a transport-loss axis (both vendors x loss 0, 0.1, 0.3):
# real DDS processes in namespaces sf19-sw-*, domains 207-208 (isolated by the namespaces).
if(TARGET swarm_cmd_agent)
  add_test(NAME netloss.sweep
    COMMAND ${SWARM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/netloss/transport_sweep_check.py
            $<TARGET_FILE:swarm> ${CMAKE_CURRENT_SOURCE_DIR}/netloss/transport_sweep.yaml
            ${CMAKE_CURRENT_BINARY_DIR}/netloss_sweep 207)
  set_tests_properties(netloss.sweep PROPERTIES LABELS integration TIMEOUT 420 PROCESSORS 2
                       SKIP_RETURN_CODE 77 RESOURCE_LOCK sf19-netns)
endif()
