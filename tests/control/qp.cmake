# QP solver tests (ALGLIB as the oracle) and benchmark; included by
# tests/control/CMakeLists.txt.
find_package(ALGLIB REQUIRED CONFIG)
find_package(benchmark REQUIRED CONFIG)

stonewalk_test(qp_tests SOURCES ${CMAKE_CURRENT_LIST_DIR}/qp_test.cc
               LIBS stonewalk_control stonewalk_allocation_counter ${ALGLIB_LIB})
target_include_directories(qp_tests SYSTEM PRIVATE ${ALGLIB_INCLUDE_DIRS})

add_executable(qp_benchmark ${CMAKE_CURRENT_LIST_DIR}/qp_benchmark.cc)
target_link_libraries(qp_benchmark PRIVATE stonewalk_control benchmark::benchmark stonewalk_flags)
