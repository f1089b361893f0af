# DDS Security (issue 21, docs/security.md): real `swarm` processes with a keystore made by
# `swarm keys`, per vendor and mixed. Domains 140-149 (the security range is 140-169). The
# keystore is a fixture shared by the cases (read only).
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND OR NOT TARGET swarm_cmd_agent OR NOT TARGET swarm_cmd_keys)
  return()
endif()

add_executable(swarm_test_forge ${CMAKE_CURRENT_LIST_DIR}/security/forge.cpp)
target_link_libraries(swarm_test_forge PRIVATE swarm::mw CLI11::CLI11 swarm::warnings)

set(_sec_keys ${CMAKE_CURRENT_BINARY_DIR}/security/keys)
set(_sec_args --swarm ${SWARM_BIN} --forge $<TARGET_FILE:swarm_test_forge>
              --scenario ${PROJECT_SOURCE_DIR}/scenarios/paper_table2_pointmass.yaml
              --keys ${_sec_keys})
set(_sec_script ${CMAKE_CURRENT_LIST_DIR}/security/run_security.py)
add_test(NAME security.keystore
         COMMAND ${Python3_EXECUTABLE} ${_sec_script} ${_sec_args} --case keystore --domain 140
                 --out ${CMAKE_CURRENT_BINARY_DIR}/security/keystore)
set_tests_properties(security.keystore PROPERTIES LABELS integration TIMEOUT 120
                     FIXTURES_SETUP security_keys)
set(_sec_domain 141)
foreach(case rogue_cyclonedds rogue_fastdds interop_mixed replay_cyclonedds replay_fastdds)
  add_test(NAME security.${case}
           COMMAND ${Python3_EXECUTABLE} ${_sec_script} ${_sec_args} --case ${case}
                   --domain ${_sec_domain} --out ${CMAKE_CURRENT_BINARY_DIR}/security/${case})
  set_tests_properties(security.${case} PROPERTIES LABELS integration TIMEOUT 400 PROCESSORS 2
                       FIXTURES_REQUIRED security_keys)
  math(EXPR _sec_domain "${_sec_domain} + 1")
endforeach()

# A secured Table 2 run (realtime, 5x compressed, 60 s) converges like the unsecured dds.converge
# cases: the same driver and assertions, every process with the keystore. Label slow (3 min).
# Not mixed: a secured mixed swarm does not form (security.interop_mixed).
foreach(vendor cyclonedds fastdds)
  add_test(NAME security.converge_${vendor}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_LIST_DIR}/dds/run_case.py
                   --swarm ${SWARM_BIN}
                   --scenario ${PROJECT_SOURCE_DIR}/scenarios/paper_table2_pointmass.yaml
                   --case converge_${vendor} --domain ${_sec_domain} --security ${_sec_keys}
                   --out ${CMAKE_CURRENT_BINARY_DIR}/security/converge_${vendor})
  set_tests_properties(security.converge_${vendor} PROPERTIES LABELS "integration;slow"
                       TIMEOUT 240 PROCESSORS 2 FIXTURES_REQUIRED security_keys)
  math(EXPR _sec_domain "${_sec_domain} + 1")
endforeach()
