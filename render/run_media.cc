#include "render/run_media.h"

#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "render/replay.h"
#include "render/run_files.h"

namespace stonewalk {

void WriteRunVideo(const std::string& run_dir, const std::string& video_path,
                   const std::function<void(int done, int total)>& progress) {
  const RunFiles run = LoadRun(run_dir);
  VideoOptions options;
  options.progress = progress;
  RenderVideo(run, video_path, options);
}

void WriteStrip(const std::string& run_dir, const std::string& png_path) {
  const RunFiles run = LoadRun(run_dir);
  const StripImage strip = ComposeStrip(run);
  if (!cv::imwrite(png_path, strip.image)) throw std::runtime_error("cannot write " + png_path);
}

}  // namespace stonewalk
