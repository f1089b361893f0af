# Fuzz targets of every input path (docs/robustness.md): the samples of every topic, the scenario,
# sweep and airframe loaders, the recording reader. One source per target, two builds:
# - the default build: fuzz_replay_<target> runs the target once on every file of its corpus
#   tests/fuzz/<target>/ (the seeds and each input a fuzzer found, kept as a regression):
#   CTest fuzz_corpus.<target>, label unit.
# - SWARM_FUZZ=ON (preset `fuzz`: clang-14, ASan + UBSan, libFuzzer; build-fuzz/): fuzz_<target>,
#   and CTest fuzz.<target> runs each for 20 s (label fuzz, not in the default tests).
#   scripts/fuzz.sh runs them long.
set(fuzz_targets codec scenario sweep airframe recording)
set(fuzz_libs_codec swarm::agent_core swarm::codec swarm::sim)
set(fuzz_libs_scenario swarm::sim)
set(fuzz_libs_sweep swarm::sweep swarm::common)
set(fuzz_libs_airframe swarm::plant)
set(fuzz_libs_recording swarm::recorder_analysis swarm::recorder_storage swarm::codec swarm::sim)
# Largest input per target [bytes]: a recording seed is a whole SQLite file.
set(fuzz_max_len_codec 512)
set(fuzz_max_len_scenario 8192)
set(fuzz_max_len_sweep 4096)
set(fuzz_max_len_airframe 8192)
set(fuzz_max_len_recording 65536)

foreach(t IN LISTS fuzz_targets)
  if(SWARM_FUZZ)
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_link_libraries(fuzz_${t} PRIVATE ${fuzz_libs_${t}} swarm::sanitizers)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${t})
    file(MAKE_DIRECTORY ${corpus})
    add_test(NAME fuzz.${t}
             COMMAND fuzz_${t} -max_total_time=20 -max_len=${fuzz_max_len_${t}} -timeout=10
                     -rss_limit_mb=2048 ${corpus} ${CMAKE_CURRENT_SOURCE_DIR}/${t})
    set_tests_properties(fuzz.${t} PROPERTIES LABELS fuzz TIMEOUT 120)
  else()
    add_executable(fuzz_replay_${t} fuzz_${t}.cpp replay_main.cpp)
    target_link_libraries(fuzz_replay_${t} PRIVATE ${fuzz_libs_${t}} swarm::warnings
                          swarm::sanitizers)
    add_test(NAME fuzz_corpus.${t}
             COMMAND fuzz_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/${t})
    # The codec, airframe and recording targets use only pure libraries (label `pure`).
    set(labels unit)
    if(t MATCHES "^(codec|airframe|recording)$")
      set(labels "unit;pure")
    endif()
    set_tests_properties(fuzz_corpus.${t} PROPERTIES LABELS "${labels}" TIMEOUT 120)
    if(TARGET swarm_unit_tests)
      add_dependencies(swarm_unit_tests fuzz_replay_${t})
      if(t MATCHES "^(codec|airframe|recording)$")
        add_dependencies(swarm_pure_unit_tests fuzz_replay_${t})
      endif()
    endif()
  endif()
endforeach()
