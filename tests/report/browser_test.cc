// The report renders in headless Chromium: every image loads (the page's load handler
// counts them) and a screenshot shows the page with its coloured plots.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>

#include "report/figures.h"
#include "report/html_report.h"
#include "support/time_scale.h"
#include "synthetic_run.h"
#include "test_util.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;
constexpr const char* kChromium = "/usr/bin/chromium";

std::string Chromium(const fs::path& profile, const std::string& flags, const fs::path& page) {
  return test::ShellTimeout(90) + kChromium +
         " --headless --no-sandbox --disable-gpu --hide-scrollbars --mute-audio"
         " --no-first-run --user-data-dir=" +
         profile.string() + " --virtual-time-budget=10000 " + flags + " 'file://" +
         fs::absolute(page).string() + "'";
}

int Attribute(const std::string& dom, const std::string& name) {
  const std::regex pattern(name + "=\"([0-9]+)\"");
  std::smatch match;
  if (!std::regex_search(dom, match, pattern)) return -1;
  return std::stoi(match[1].str());
}

TEST(Browser, ReportRendersWithEveryImage) {
  if (!fs::exists(kChromium)) GTEST_SKIP() << kChromium << " is not installed";
  const fs::path dir = testing::ScratchPath("browser");
  testing::WriteSyntheticRun(dir.string());
  // A grey strip, so the colour check below sees only the figures.
  cv::Mat strip(80, 400, CV_8UC3, cv::Scalar(128, 128, 128));
  ASSERT_TRUE(cv::imwrite((dir / "strip.png").string(), strip));
  WriteRunReport(dir.string());
  const fs::path page = dir / "report.html";
  const fs::path profile = dir.string() + "_profile";

  // The DOM after load: the page marks how many images it has and how many failed.
  const testing::Command dom = testing::RunShell(Chromium(profile, "--dump-dom", page));
  ASSERT_EQ(dom.status, 0) << dom.err;
  const int expected_images = static_cast<int>(FigureSet().size()) + 1;  // + strip
  EXPECT_EQ(Attribute(dom.out, "data-images"), expected_images) << dom.out.substr(0, 2000);
  EXPECT_EQ(Attribute(dom.out, "data-images-failed"), 0);
  EXPECT_EQ(dom.out.find("data-loaded=\"no\""), std::string::npos);

  // Kept in the working directory (the build directory under ctest) to be looked at.
  const fs::path shot = fs::absolute("report_browser_screenshot.png");
  fs::remove(shot);
  const testing::Command screenshot = testing::RunShell(
      Chromium(profile, "--window-size=1280,2400 --screenshot=" + shot.string(), page));
  ASSERT_EQ(screenshot.status, 0) << screenshot.err;
  const cv::Mat image = cv::imread(shot.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty()) << shot << " does not decode";
  EXPECT_EQ(image.cols, 1280);
  EXPECT_EQ(image.rows, 2400);
  EXPECT_TRUE(testing::HasContent(image, 0.02));
  // The plots are drawn in colour; the page's own text is black on white. Strongly
  // coloured pixels show the figure images were painted, not only their frames.
  cv::Mat hsv;
  cv::cvtColor(image, hsv, cv::COLOR_BGR2HSV);
  cv::Mat saturated;
  cv::inRange(hsv, cv::Scalar(0, 120, 60), cv::Scalar(180, 255, 255), saturated);
  EXPECT_GT(cv::countNonZero(saturated), 2000);
  std::printf("screenshot: %s\n", shot.string().c_str());

  fs::remove_all(dir);
  fs::remove_all(profile);
}

}  // namespace
}  // namespace stonewalk
