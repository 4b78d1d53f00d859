find_package(GTest REQUIRED CONFIG)
include(GoogleTest)

# stonewalk_test(NAME SOURCES ... LIBS ...): one GoogleTest binary, each TEST a ctest entry.
function(stonewalk_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main stonewalk_flags)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "STONEWALK_BIN=$<TARGET_FILE:stonewalk>")
endfunction()

foreach(dir core model terrain control gait sim app render report)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
