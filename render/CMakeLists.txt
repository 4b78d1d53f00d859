# Off-screen rendering (OSMesa + MuJoCo), video encoding and visual regression.
add_library(stonewalk_render STATIC
  camera.cc
  frame_renderer.cc
  gl_context.cc
  image_compare.cc
  live_media.cc
  overlays.cc
  replay.cc
  run_files.cc
  run_media.cc
  run_scene.cc
  video_stream.cc
  video_writer.cc)
target_include_directories(stonewalk_render PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(stonewalk_render
  PUBLIC mujoco::mujoco ${OpenCV_LIBS} stonewalk_core stonewalk_model stonewalk_run_files
         nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::OSMESA PkgConfig::LIBAV Threads::Threads stonewalk_flags)
