# Render tests: frames against golden images, video decoding, the touchdown strip,
# the snapshot command; plus the render benchmark and the fixture writer.
add_library(stonewalk_render_fixture STATIC render_fixture.cc)
target_include_directories(stonewalk_render_fixture PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stonewalk_render_fixture
  PUBLIC stonewalk_run_files stonewalk_terrain stonewalk_model stonewalk_core
  PRIVATE stonewalk_flags)

stonewalk_test(render_tests
  SOURCES render_test.cc video_quality_test.cc
  LIBS stonewalk_render stonewalk_render_fixture)
add_dependencies(render_tests stonewalk)

# `render_fixture OUT_DIR [SEED]` writes the fixture run (for the golden images).
add_executable(render_fixture render_fixture_main.cc)
target_link_libraries(render_fixture PRIVATE stonewalk_render_fixture stonewalk_flags)

find_package(benchmark REQUIRED CONFIG)
add_executable(render_benchmark render_benchmark.cc)
target_link_libraries(render_benchmark
  PRIVATE stonewalk_render stonewalk_render_fixture benchmark::benchmark stonewalk_flags)
target_include_directories(render_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # support/

# `cmake --build . --target record_sample_benchmark`: compiles MuJoCo's record.cc with
# -DMJ_OSMESA and times it beside render_benchmark on the same scene at 1280 x 720.
add_custom_target(record_sample_benchmark
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/record_sample_benchmark.sh
          $<TARGET_FILE:render_fixture> $<TARGET_FILE:render_benchmark>
          ${CMAKE_CURRENT_BINARY_DIR}/record_sample
  DEPENDS render_fixture render_benchmark
  USES_TERMINAL)
