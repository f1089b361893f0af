# The swarm in the field's own tools (issue 17): MCAP export read by the official @mcap/core
# reader, and `swarm view` pages in headless chromium. Node, npm packages (tools/node, `npm ci`
# by scripts/setup.sh) and chromium are test-time only. DDS domain 130 (range 130-139).
find_package(Python3 COMPONENTS Interpreter)
find_program(SWARM_NODE node)
if(NOT Python3_Interpreter_FOUND OR NOT SWARM_NODE OR NOT TARGET swarm_cmd_agent)
  message(WARNING "node or python3 not found: the MCAP and viewer tests are not registered")
  return()
endif()
set(_ft ${Python3_EXECUTABLE} ${CMAKE_CURRENT_LIST_DIR}/viewer/field_tools_it.py
        --swarm ${SWARM_BIN} --node ${SWARM_NODE} --tools ${PROJECT_SOURCE_DIR}/tools/node
        --source ${PROJECT_SOURCE_DIR})
add_test(NAME viewer.mcap_export COMMAND ${_ft} mcap --domain 130
         --work ${CMAKE_CURRENT_BINARY_DIR}/viewer/mcap)
set_tests_properties(viewer.mcap_export PROPERTIES LABELS integration TIMEOUT 600 PROCESSORS 2)
add_test(NAME viewer.table1_page COMMAND ${_ft} view
         --work ${CMAKE_CURRENT_BINARY_DIR}/viewer/table1)
set_tests_properties(viewer.table1_page PROPERTIES LABELS integration TIMEOUT 400)
# The same reader check on an export of 1e6 messages, with the throughput (scripts/bench-mcap.sh).
add_test(NAME viewer.mcap_1e6
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/bench-mcap.sh --build ${PROJECT_BINARY_DIR}
                 --work ${CMAKE_CURRENT_BINARY_DIR}/viewer/mcap_1e6)
set_tests_properties(viewer.mcap_1e6 PROPERTIES LABELS slow TIMEOUT 1200)
# The live view (Foxglove WebSocket protocol) with @foxglove/ws-protocol's client against a
# running 9-agent realtime swarm, and `swarm record --format mcap` of the same run. DDS domain 56
# (range 56-65). Realtime: the rate assertion allows a loaded machine (>= 50 % of 50 Hz).
add_test(NAME viewer.live_ws
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_LIST_DIR}/viewer/live_ws_it.py
                 --swarm ${SWARM_BIN} --node ${SWARM_NODE} --tools ${PROJECT_SOURCE_DIR}/tools/node
                 --source ${PROJECT_SOURCE_DIR} --domain 56
                 --work ${CMAKE_CURRENT_BINARY_DIR}/viewer/live_ws)
set_tests_properties(viewer.live_ws PROPERTIES LABELS integration TIMEOUT 300 PROCESSORS 2)
