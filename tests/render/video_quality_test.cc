// The encoded video keeps the rendered frames: every frame decoded from video.mp4 has an
// SSIM of at least 0.97 against the frame the renderer produced for it (the fixture run
// at 640 x 360, the encoder's own settings).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/videoio.hpp>
#include <vector>

#include "render/image_compare.h"
#include "render/replay.h"
#include "tests/render/render_fixture.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;

TEST(VideoQuality, DecodedFramesMatchTheRenderedOnes) {
  const fs::path dir =
      fs::temp_directory_path() / ("stonewalk-video-quality-" + std::to_string(getpid()));
  fs::remove_all(dir);
  testing::FixtureSpec spec;
  spec.duration = 2.0;
  testing::WriteFixtureRun(dir.string(), spec);
  const RunFiles run = LoadRun(dir.string());
  VideoOptions options;
  options.width = 640;
  options.height = 360;
  options.fps = 30.0;
  std::vector<cv::Mat> rendered;
  options.frame_rendered = [&](const cv::Mat& frame) { rendered.push_back(frame.clone()); };
  const std::string path = (dir / "video.mp4").string();
  const VideoSummary summary = RenderVideo(run, path, options);
  ASSERT_EQ(static_cast<int>(rendered.size()), summary.frames);
  ASSERT_EQ(summary.frames, 60);

  cv::VideoCapture capture(path, cv::CAP_FFMPEG);
  ASSERT_TRUE(capture.isOpened());
  CompareThresholds thresholds;
  thresholds.min_ssim = 0.97;
  double lowest = 1.0;
  int decoded = 0;
  for (cv::Mat frame; capture.read(frame); ++decoded) {
    ASSERT_LT(decoded, summary.frames);
    const FrameComparison c =
        CompareImages(frame, rendered[static_cast<size_t>(decoded)], thresholds);
    lowest = std::min(lowest, c.ssim);
    EXPECT_GE(c.ssim, 0.97) << "frame " << decoded;
  }
  EXPECT_EQ(decoded, summary.frames);
  // A frame against another one (a second later) does not pass: the check sees motion.
  const FrameComparison other = CompareImages(rendered[0], rendered[30], thresholds);
  EXPECT_LT(other.ssim, lowest);
  RecordProperty("lowest_ssim", std::to_string(lowest));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace stonewalk
