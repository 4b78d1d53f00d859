# Reliability: malformed-input corpus, interrupts, determinism, core edge cases, faults
# and non-finite states. The corpus, interrupt, determinism and fault tests run the
# real binary ($STONEWALK_BIN).
stonewalk_test(reliability_tests
  SOURCES harness.cc corpus_test.cc interrupt_test.cc interrupt_commands_test.cc
          determinism_test.cc core_inputs_test.cc fault_test.cc non_finite_test.cc
  LIBS stonewalk_core stonewalk_run_files)
add_dependencies(reliability_tests stonewalk)
