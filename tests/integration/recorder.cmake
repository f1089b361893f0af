# Recorder integration tests: real `swarm record/info/replay/export/analyze` processes and a test
# publisher standing in for a swarm run, DDS domains 60-79, loopback only (the middleware's
# default configuration). Driven by tests/integration/recorder/recorder_it.py.
find_package(Python3 COMPONENTS Interpreter REQUIRED)

add_executable(recorder_test_publisher recorder/test_publisher.cpp)
target_link_libraries(recorder_test_publisher PRIVATE swarm::mw CLI11::CLI11
                      nlohmann_json::nlohmann_json swarm::warnings swarm::sanitizers)

add_executable(recorder_trajectory_to_recording recorder/trajectory_to_recording.cpp)
target_link_libraries(recorder_trajectory_to_recording PRIVATE swarm::recorder_storage swarm::mw
                      swarm::sim swarm::warnings swarm::sanitizers)

set(recorder_it ${CMAKE_CURRENT_SOURCE_DIR}/recorder/recorder_it.py)
set(recorder_work ${CMAKE_CURRENT_BINARY_DIR}/recorder_it)

# name  case  domain  timeout  extra arguments
function(recorder_it name case domain timeout)
  add_test(NAME recorder.${name}
           COMMAND ${Python3_EXECUTABLE} ${recorder_it} ${case} --swarm $<TARGET_FILE:swarm>
                   --publisher $<TARGET_FILE:recorder_test_publisher> --domain ${domain}
                   --work ${recorder_work}/${name}
                   --traj2rec $<TARGET_FILE:recorder_trajectory_to_recording>
                   --scenario-dir ${CMAKE_CURRENT_SOURCE_DIR}/recorder ${ARGN})
  set_tests_properties(recorder.${name} PROPERTIES LABELS integration TIMEOUT ${timeout})
endfunction()

recorder_it(record.fastdds record 60 120 --vendor fastdds)
recorder_it(record.cyclonedds record 61 120 --vendor cyclonedds)
# Cross-vendor replays into a second recorder (domain + 1), at rate 1 and rate 4.
recorder_it(replay.fastdds_to_cyclonedds.rate1 replay 62 120 --vendor fastdds --vendor cyclonedds
            --rate 1)
recorder_it(replay.cyclonedds_to_fastdds.rate4 replay 64 120 --vendor cyclonedds --vendor fastdds
            --rate 4)
recorder_it(sigkill.cyclonedds sigkill 66 120 --vendor cyclonedds)
recorder_it(sigkill.fastdds sigkill 67 120 --vendor fastdds)
recorder_it(badfiles badfiles 68 120 --vendor cyclonedds --with-analyze)
recorder_it(analyze analyze 69 120)
