find_package(GTest REQUIRED CONFIG)
include(GoogleTest)

# stonewalk_test(NAME SOURCES ... LIBS ... [LABELS ...]): one GoogleTest binary, each TEST
# a ctest entry, with the ctest LABELS given (`ctest -L long` runs the tests labelled long;
# a plain `ctest` runs every test). STONEWALK_BIN names the command-line binary (a plain
# path, so only the tests that run it depend on it, through add_dependencies).
function(stonewalk_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main stonewalk_flags)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # support/
  set(properties ENVIRONMENT "STONEWALK_BIN=${CMAKE_BINARY_DIR}/stonewalk")
  if(ARG_LABELS)
    list(APPEND properties LABELS "${ARG_LABELS}")
  endif()
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60
                       PROPERTIES ${properties})
endfunction()

foreach(dir core model terrain run_files control gait sim app render report suite ci reliability
        fuzz)
  add_subdirectory(${dir})
endforeach()
