add_executable(stonewalk main.cc commands.cc render_commands.cc report_commands.cc
               gait_commands.cc bench_commands.cc suite_commands.cc robustness_commands.cc)
target_include_directories(stonewalk PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(stonewalk PRIVATE stonewalk_sim stonewalk_render stonewalk_report
                      stonewalk_suite stonewalk_gait CLI11::CLI11 stonewalk_allocation_counter stonewalk_flags)
set_target_properties(stonewalk PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
