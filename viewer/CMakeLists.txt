# `swarm view`: a self-contained HTML page of a run (three.js inlined). three.js comes from npm
# (tools/node, installed by scripts/setup.sh with `npm ci`) and is embedded into the executable
# at build time; `swarm` needs neither Node nor the network at run time.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

set(three_dir ${PROJECT_SOURCE_DIR}/tools/node/node_modules/three)
set(three_files ${three_dir}/build/three.core.js ${three_dir}/build/three.module.js
                ${three_dir}/examples/jsm/controls/OrbitControls.js)
set(have_three ON)
foreach(f IN LISTS three_files)
  if(NOT EXISTS ${f})
    set(have_three OFF)
  endif()
endforeach()
if(NOT have_three)
  message(WARNING "three.js not found in ${three_dir} (run scripts/setup.sh): `swarm view` is "
                  "built without it and reports that when run")
  set(empty ${CMAKE_CURRENT_BINARY_DIR}/empty.js)
  file(WRITE ${empty} "")
  set(three_files ${empty} ${empty} ${empty})
endif()
list(GET three_files 0 three_core)
list(GET three_files 1 three_module)
list(GET three_files 2 three_orbit)

set(assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp)
add_custom_command(
  OUTPUT ${assets_cpp}
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/embed.py ${assets_cpp} swarm::viewer
          page_html=${CMAKE_CURRENT_SOURCE_DIR}/page/viewer.html
          page_js=${CMAKE_CURRENT_SOURCE_DIR}/page/viewer.js
          three_core=${three_core} three_module=${three_module}
          three_orbit_controls=${three_orbit}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/embed.py ${CMAKE_CURRENT_SOURCE_DIR}/page/viewer.html
          ${CMAKE_CURRENT_SOURCE_DIR}/page/viewer.js ${three_files}
  COMMENT "Embedding the viewer page and three.js"
  VERBATIM)
add_library(swarm_viewer_assets STATIC ${assets_cpp})
target_include_directories(swarm_viewer_assets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)

swarm_add_command(swarm_cmd_view SOURCES src/view_command.cpp
                  LIBS swarm_viewer_assets swarm::recorder_analysis swarm::recorder_live
                       swarm::recorder swarm::sim
                       nlohmann_json::nlohmann_json spdlog::spdlog)
if(have_three)
  target_compile_definitions(swarm_cmd_view PRIVATE SWARM_VIEWER_HAVE_THREE)
endif()
