# Deployment tests (docker/, scripts/netns-launch.sh): label `integration`, each with a TIMEOUT.
# Scripts exit 77 to skip (no docker-compose, not root, no network namespaces); DDS domains 80-99
# (the container tests at the end: 100-119).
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

# netns-launch.sh inside a Debian 12 chroot: its namespace hosts see the chroot's files. Shares
# the debootstrap tree with the container tests (RESOURCE_LOCK: one debootstrap at a time).
swarm_deploy_test(deploy_netns_chroot 600
  ${SWARM_DEPLOY_TESTS}/netns_chroot.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(deploy_netns_chroot PROPERTIES RESOURCE_LOCK docker-rootfs)

# Containers on a real Docker engine: the tests' own dockerd (docker_engine.sh), the debian:12
# base image made with debootstrap, the fixture image from this build's binaries
# (docker/Dockerfile.prebuilt), then the compose files run for real. Label `docker`; serial and
# alone on the machine (PROCESSORS 2: one swarm is 11-13 containers); they skip with the setup's
# reason where no engine can run (not root, no docker.io, dockerd does not start). DDS domains
# 100-119 (each compose network is its own bridge; nothing reaches the host's loopback).
set(_docker_args ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
add_test(NAME deploy_docker_engine
         COMMAND bash ${SWARM_DEPLOY_TESTS}/docker_setup.sh ${_docker_args} $<TARGET_FILE_DIR:swarm> start)
add_test(NAME deploy_docker_stop
         COMMAND bash ${SWARM_DEPLOY_TESTS}/docker_setup.sh ${_docker_args} $<TARGET_FILE_DIR:swarm> stop)
set_tests_properties(deploy_docker_engine PROPERTIES FIXTURES_SETUP docker TIMEOUT 900
                     RESOURCE_LOCK docker-rootfs)
set_tests_properties(deploy_docker_stop PROPERTIES FIXTURES_CLEANUP docker TIMEOUT 120)
set(_compose_domain 100)
foreach(_case cyclone12 fastdds mixed discovery kill stack)
  add_test(NAME deploy_compose_${_case}
           COMMAND bash ${SWARM_DEPLOY_TESTS}/compose_run.sh ${_docker_args} ${SWARM_BIN}
                   ${_compose_domain} ${_case})
  set_tests_properties(deploy_compose_${_case} PROPERTIES FIXTURES_REQUIRED docker TIMEOUT 300)
  math(EXPR _compose_domain "${_compose_domain} + 1")
endforeach()
# netns-launch.sh inside a container of the fixture image (CAP_SYS_ADMIN + CAP_NET_ADMIN).
add_test(NAME deploy_netns_container
         COMMAND bash ${SWARM_DEPLOY_TESTS}/netns_container.sh ${_docker_args})
set_tests_properties(deploy_netns_container PROPERTIES FIXTURES_REQUIRED docker TIMEOUT 120)
# The full multi-stage docker/Dockerfile (~13 min on 2 cores) and a mixed swarm on that image:
# `slow`, not in the default test command; run it before resolving an issue that touches docker/
# (ctest --preset all -R deploy_docker_image_full).
add_test(NAME deploy_docker_image_full
         COMMAND bash ${SWARM_DEPLOY_TESTS}/docker_setup.sh ${_docker_args} $<TARGET_FILE_DIR:swarm> full)
set_tests_properties(deploy_docker_image_full PROPERTIES FIXTURES_REQUIRED docker TIMEOUT 2400)
set_tests_properties(deploy_docker_engine deploy_docker_stop deploy_compose_cyclone12
  deploy_compose_fastdds deploy_compose_mixed deploy_compose_discovery deploy_compose_kill
  deploy_compose_stack deploy_netns_container
  PROPERTIES LABELS "integration;docker")
set_tests_properties(deploy_docker_image_full PROPERTIES LABELS "slow;docker")
set_tests_properties(deploy_docker_engine deploy_docker_stop deploy_compose_cyclone12
  deploy_compose_fastdds deploy_compose_mixed deploy_compose_discovery deploy_compose_kill
  deploy_compose_stack deploy_netns_container
  deploy_docker_image_full
  PROPERTIES SKIP_RETURN_CODE 77 RESOURCE_LOCK docker PROCESSORS 2)
