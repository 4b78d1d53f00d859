# Fuzz targets for the scenario parser and the run-directory readers.
# Normal build (any compiler): each target's entry point is linked with a replay
# main and run over its corpus under tests/corpus/ (seeds and the crashes fuzzing
# found), so every found crash stays fixed. With clang and -DSTONEWALK_FUZZ=ON
# (.ci/fuzz.sh) the same sources become libFuzzer binaries instead.
set(STONEWALK_FUZZ_TARGETS scenario csv json)
set(corpus_root ${PROJECT_SOURCE_DIR}/tests/corpus)
set(scenario_corpus ${corpus_root}/scenario ${corpus_root}/fuzz/scenario
    ${PROJECT_SOURCE_DIR}/assets/scenarios)
set(csv_corpus ${corpus_root}/fuzz/csv)
set(json_corpus ${corpus_root}/fuzz/json)

if(STONEWALK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "STONEWALK_FUZZ needs clang (libFuzzer)")
  endif()
  # The code under test gets coverage instrumentation; the fuzzers get libFuzzer.
  target_compile_options(stonewalk_core PRIVATE -fsanitize=fuzzer-no-link)
  foreach(t ${STONEWALK_FUZZ_TARGETS})
    add_executable(${t}_fuzzer ${t}_fuzzer.cc)
    target_link_libraries(${t}_fuzzer PRIVATE stonewalk_core stonewalk_flags)
    target_compile_options(${t}_fuzzer PRIVATE -fsanitize=fuzzer)
    target_link_options(${t}_fuzzer PRIVATE -fsanitize=fuzzer)
  endforeach()
else()
  foreach(t ${STONEWALK_FUZZ_TARGETS})
    add_executable(${t}_fuzz_replay ${t}_fuzzer.cc replay_main.cc)
    target_link_libraries(${t}_fuzz_replay PRIVATE stonewalk_core stonewalk_flags)
    add_test(NAME fuzz_replay.${t} COMMAND ${t}_fuzz_replay ${${t}_corpus})
  endforeach()
endif()
