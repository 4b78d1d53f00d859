// The command line's media: report.html plays the run's video in headless Chromium (its
// duration is the run's), and `snapshot --compare --update` rewrites only the goldens
// that differ, after which a compare passes.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>
#include <string>

#include "run_files/run_json.h"
#include "support/shell_command.h"
#include "support/time_scale.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;
constexpr const char* kChromium = "/usr/bin/chromium";

using test::Command;
using test::ReadText;
using test::Scratch;
using test::Shell;
using test::Stonewalk;

// One step of case1's stones, at a small video size.
fs::path ShortRun(const fs::path& dir, const std::string& flags) {
  fs::create_directories(dir);
  std::ofstream(dir / "short.toml") << "[walk]\nsteps = 1\n[terrain]\nseed = 3\n"
                                       "length = { min = 0.22, max = 0.50 }\n"
                                       "[render]\nwidth = 320\nheight = 180\nfps = 10\n";
  const fs::path run = dir / "run";
  const Command c =
      Stonewalk("run " + (dir / "short.toml").string() + " --out " + run.string() + flags);
  EXPECT_LE(c.status, 1) << c.err;
  return run;
}

TEST(MediaCli, ReportVideoLoadsInChromiumWithTheRunsDuration) {
  if (!fs::exists(kChromium)) GTEST_SKIP() << kChromium << " is not installed";
  const fs::path dir = Scratch("video");
  fs::remove_all(dir);
  const fs::path run = ShortRun(dir, "");
  const std::string html = ReadText(run / "report.html");
  EXPECT_NE(html.find("<video id=\"run-video\" src=\"video.mp4\" poster=\"strip.png\""),
            std::string::npos);
  const Command dom = Shell(
      test::ShellTimeout(90) + kChromium +
      " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
      " --disable-background-networking --disable-component-update --disable-sync --mute-audio"
      " --user-data-dir=" +
      (dir / "profile").string() + " --virtual-time-budget=10000 --dump-dom 'file://" +
      (run / "report.html").string() + "'");
  ASSERT_EQ(dom.status, 0) << dom.err;
  std::smatch match;
  ASSERT_TRUE(std::regex_search(dom.out, match, std::regex("data-video-duration=\"([0-9.]+)\"")))
      << "the video's metadata did not load; "
      << (std::regex_search(dom.out, match, std::regex("data-video-error=\"[0-9]+\""))
              ? match[0].str()
              : std::string("no error either"));
  const double duration = std::stod(match[1].str());
  // round(T * fps) frames at fps (render/replay.h), T the simulated time.
  const run_files::RunJson summary = run_files::RunJson::Read((run / "run.json").string());
  const double fps = summary.render().fps;
  const double expected = std::round(summary.simulated_time_s() * fps) / fps;
  EXPECT_NEAR(duration, expected, 1.0 / fps + 1e-3) << dom.out.substr(0, 400);
  fs::remove_all(dir);
}

TEST(MediaCli, SnapshotUpdateRewritesOnlyTheGoldensThatDiffer) {
  const fs::path dir = Scratch("update");
  fs::remove_all(dir);
  const fs::path run = ShortRun(dir, " --no-video --no-report");
  const fs::path goldens = dir / "goldens";
  ASSERT_EQ(Stonewalk("snapshot " + run.string() + " --out " + goldens.string() +
                      " --width 320 --height 180 --times 0.2,0.6,1.0")
                .status,
            0);
  // Spoil one golden; the others must come through byte for byte.
  const fs::path spoiled = goldens / "snapshot_000600ms.png";
  cv::Mat image = cv::imread(spoiled.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  cv::rectangle(image, cv::Rect(40, 30, 200, 100), cv::Scalar(0, 0, 255), cv::FILLED);
  ASSERT_TRUE(cv::imwrite(spoiled.string(), image));
  const std::string kept_before = ReadText(goldens / "snapshot_000200ms.png");
  const std::string spoiled_before = ReadText(spoiled);
  ASSERT_EQ(Stonewalk("snapshot " + run.string() + " --compare " + goldens.string()).status, 1);

  const Command update =
      Stonewalk("snapshot " + run.string() + " --compare " + goldens.string() + " --update");
  EXPECT_EQ(update.status, 0) << update.out << update.err;
  EXPECT_TRUE(
      std::regex_search(update.out, std::regex("snapshot_000600ms: SSIM 0\\.[0-9]+.*updated")))
      << update.out;
  EXPECT_EQ(update.out.find("snapshot_000200ms"), std::string::npos) << update.out;
  EXPECT_NE(update.out.find("1 golden updated, 2 unchanged"), std::string::npos) << update.out;
  EXPECT_EQ(ReadText(goldens / "snapshot_000200ms.png"), kept_before);
  EXPECT_NE(ReadText(spoiled), spoiled_before);
  int pngs = 0;
  for (const auto& entry : fs::directory_iterator(goldens)) {
    pngs += entry.path().extension() == ".png";
    EXPECT_EQ(entry.path().string().find("partial"), std::string::npos) << entry.path();
  }
  EXPECT_EQ(pngs, 3);

  const Command compare = Stonewalk("snapshot " + run.string() + " --compare " + goldens.string());
  EXPECT_EQ(compare.status, 0) << compare.out;
  EXPECT_NE(compare.out.find("all frames match"), std::string::npos) << compare.out;
  // --update needs --compare.
  EXPECT_EQ(
      Stonewalk("snapshot " + run.string() + " --out " + (dir / "x").string() + " --update").status,
      2);
  EXPECT_FALSE(fs::exists(dir / "x"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace stonewalk
