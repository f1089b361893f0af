# Middleware integration tests (label integration, own DDS domain per test in the mw range
# 10-29, loopback-only network configs from qos/, always a TIMEOUT).
set(mw_it_dir ${CMAKE_CURRENT_SOURCE_DIR}/mw)

# Every vendor pair in one process (two participants): all types, >10 instances, late joiners.
add_executable(mw_pubsub_test ${mw_it_dir}/pubsub_test.cpp)
target_link_libraries(mw_pubsub_test PRIVATE swarm::mw GTest::gtest GTest::gtest_main
                      swarm::warnings swarm::sanitizers)
gtest_discover_tests(mw_pubsub_test PROPERTIES LABELS integration TIMEOUT 60
                     DISCOVERY_TIMEOUT 30)

# Partitions (interest management, issue 14): exclusion, wildcard, re-created readers; every
# vendor pair, domains 24-27.
add_executable(mw_partition_test ${mw_it_dir}/partition_test.cpp)
target_link_libraries(mw_partition_test PRIVATE swarm::mw GTest::gtest GTest::gtest_main
                      swarm::warnings swarm::sanitizers)
gtest_discover_tests(mw_partition_test PROPERTIES LABELS integration TIMEOUT 60
                     DISCOVERY_TIMEOUT 30)

# Separate processes across vendors (and a latency probe: `mw_probe ping/pong`, see
# docs/middleware.md; a benchmark, not a test).
add_executable(mw_probe ${mw_it_dir}/mw_probe.cpp)
target_link_libraries(mw_probe PRIVATE swarm::mw CLI11::CLI11 swarm::warnings swarm::sanitizers)

set(mw_domain 18)
foreach(pair "fastdds;cyclonedds" "cyclonedds;fastdds")
  list(GET pair 0 pub)
  list(GET pair 1 sub)
  add_test(NAME mw_two_process_${pub}_to_${sub}
           COMMAND ${mw_it_dir}/two_process.sh $<TARGET_FILE:mw_probe> ${pub} ${sub}
                   ${mw_domain} 25)
  set_tests_properties(mw_two_process_${pub}_to_${sub} PROPERTIES LABELS integration TIMEOUT 60)
  math(EXPR mw_domain "${mw_domain} + 1")
endforeach()

# Malformed payloads from a raw Fast DDS writer: readers of both vendors survive.
if(SWARM_WITH_FASTDDS)
  add_executable(mw_hostile_test ${mw_it_dir}/hostile_test.cpp)
  target_link_libraries(mw_hostile_test PRIVATE swarm::mw swarm_mw_fastdds_internal GTest::gtest
                        GTest::gtest_main swarm::warnings swarm::sanitizers)
  gtest_discover_tests(mw_hostile_test PROPERTIES LABELS integration TIMEOUT 60
                       DISCOVERY_TIMEOUT 30)
endif()

# 16 participants on one host, mixed vendors (Cyclone's default index range allows 10).
add_test(NAME mw_many_participants
         COMMAND ${mw_it_dir}/many_participants.sh $<TARGET_FILE:mw_probe> 20 12 3)
set_tests_properties(mw_many_participants PROPERTIES LABELS integration TIMEOUT 90)
