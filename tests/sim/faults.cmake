# The fault monitor's non-finite checks on the DURUS model; included by
# tests/sim/CMakeLists.txt.
stonewalk_test(fault_monitor_tests
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/fault_monitor_test.cc
  LIBS stonewalk_sim stonewalk_model)
