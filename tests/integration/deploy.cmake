# Deployment tests (docker/, scripts/netns-launch.sh): label `integration`, each with a TIMEOUT.
# Scripts exit 77 to skip (no docker-compose, not root, no network namespaces); DDS domains 80-99.
set(SWARM_DEPLOY_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/deploy)

function(swarm_deploy_test name timeout)
  add_test(NAME ${name} COMMAND bash ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS integration TIMEOUT ${timeout}
                       SKIP_RETURN_CODE 77)
endfunction()

swarm_deploy_test(deploy_compose_config 60
  ${SWARM_DEPLOY_TESTS}/compose_config.sh ${PROJECT_SOURCE_DIR})
swarm_deploy_test(deploy_dockerfile_lint 120
  ${SWARM_DEPLOY_TESTS}/dockerfile_lint.sh ${PROJECT_SOURCE_DIR} ${SWARM_BIN})
swarm_deploy_test(deploy_entrypoint 30
  ${SWARM_DEPLOY_TESTS}/entrypoint.sh ${PROJECT_SOURCE_DIR})
# Cross-namespace DDS discovery with ddsperf (multicast, unicast without multicast, interrupt).
swarm_deploy_test(deploy_netns_discovery 120
  ${SWARM_DEPLOY_TESTS}/netns_discovery.sh ${PROJECT_SOURCE_DIR} 83)

# Fast DDS stand-in participant (ddsperf plays that part for Cyclone).
find_package(fastrtps QUIET)
if(fastrtps_FOUND)
  add_executable(deploy_fastdds_probe ${SWARM_DEPLOY_TESTS}/fastdds_probe.cpp)
  target_link_libraries(deploy_fastdds_probe PRIVATE fastrtps swarm::warnings)
  # Fast DDS across namespaces: multicast, unicast peers (multicast off), Discovery Server.
  swarm_deploy_test(deploy_netns_fastdds 120
    ${SWARM_DEPLOY_TESTS}/netns_fastdds.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:deploy_fastdds_probe> 84)
endif()

# Link cut and restore between namespace hosts (stand-in participants).
swarm_deploy_test(deploy_netns_partition 90
  ${SWARM_DEPLOY_TESTS}/netns_partition.sh ${PROJECT_SOURCE_DIR} 86)

# The swarm's own backends (mw_probe from mw.cmake) across namespaces, both vendor directions.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mw/mw_probe.cpp)
  swarm_deploy_test(deploy_netns_mixed 90
    ${SWARM_DEPLOY_TESTS}/netns_mixed.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:mw_probe> 87 88)
endif()

# The real swarm on 3 namespace hosts (mixed vendors): converges and is fully recorded; and the
# same with host 3's link cut mid-run. Skipped until `swarm agent/supervisor/record` exist.
swarm_deploy_test(deploy_netns_swarm 200
  ${SWARM_DEPLOY_TESTS}/netns_swarm.sh ${PROJECT_SOURCE_DIR} ${SWARM_BIN} 89 converge)
swarm_deploy_test(deploy_netns_swarm_partition 200
  ${SWARM_DEPLOY_TESTS}/netns_swarm.sh ${PROJECT_SOURCE_DIR} ${SWARM_BIN} 90 partition)

# Swarm-mode placement, vendor assignment, end of run and failure propagation (stand-in swarm).
swarm_deploy_test(deploy_netns_placement 90
  ${SWARM_DEPLOY_TESTS}/netns_placement.sh ${PROJECT_SOURCE_DIR})
