swarm_unit_test(sweep_unit_test SOURCES sweep_test.cpp results_test.cpp threshold_test.cpp LIBS swarm::sweep swarm::common)
# The study's table script (issue 19): its arithmetic and the committed bursty-loss / jitter
# sweep files (mean loss, burst length, mean latency of every grid); < 1 s.
add_test(NAME study.tables_check
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/study2_tables.py --self-test)
set_tests_properties(study.tables_check PROPERTIES LABELS unit TIMEOUT 60)
# scripts/loss_theory.py's geometric ages and velocity-deviation kernel (issue 19): 1 s.
add_test(NAME theory.loss_check COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/loss_theory.py
                                        --self-test)
set_tests_properties(theory.loss_check PROPERTIES LABELS unit TIMEOUT 60)
