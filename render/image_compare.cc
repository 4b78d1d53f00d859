#include "render/image_compare.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/quality/qualityssim.hpp>
#include <stdexcept>

namespace stonewalk {
namespace {

// Per-pixel mask (CV_8U, 255 = mismatch) of pixels differing by more than tolerance.
cv::Mat MismatchMask(const cv::Mat& actual, const cv::Mat& golden, int tolerance) {
  cv::Mat diff;
  cv::absdiff(actual, golden, diff);
  std::vector<cv::Mat> channels;
  cv::split(diff, channels);
  cv::Mat largest = channels[0];
  for (size_t c = 1; c < channels.size(); ++c) largest = cv::max(largest, channels[c]);
  return largest > tolerance;
}

}  // namespace

FrameComparison CompareImages(const cv::Mat& actual, const cv::Mat& golden,
                              const CompareThresholds& thresholds) {
  FrameComparison result;
  result.size_matches =
      !actual.empty() && actual.size() == golden.size() && actual.type() == golden.type();
  if (!result.size_matches) return result;
  const cv::Scalar per_channel = cv::quality::QualitySSIM::compute(actual, golden, cv::noArray());
  result.ssim = per_channel[0];
  for (int c = 1; c < actual.channels(); ++c) result.ssim = std::min(result.ssim, per_channel[c]);
  const cv::Mat mask = MismatchMask(actual, golden, thresholds.pixel_tolerance);
  result.mismatch_fraction =
      static_cast<double>(cv::countNonZero(mask)) / static_cast<double>(mask.total());
  result.passed = result.ssim >= thresholds.min_ssim &&
                  result.mismatch_fraction <= thresholds.max_mismatch_fraction;
  return result;
}

void WriteMismatchReport(const cv::Mat& actual, const cv::Mat& golden,
                         const CompareThresholds& thresholds, const std::string& out_dir,
                         FrameComparison& comparison) {
  namespace fs = std::filesystem;
  fs::create_directories(out_dir);
  const std::string stem = (fs::path(out_dir) / comparison.name).string();
  const std::string golden_png = stem + "_golden.png";
  const std::string actual_png = stem + "_actual.png";
  comparison.diff_png = stem + "_diff.png";
  comparison.html = stem + ".html";

  cv::Mat diff;
  if (comparison.size_matches) {
    cv::Mat grey;
    cv::cvtColor(golden, grey, cv::COLOR_BGR2GRAY);
    cv::cvtColor(grey / 2 + 64, diff, cv::COLOR_GRAY2BGR);
    diff.setTo(cv::Scalar(0, 0, 255), MismatchMask(actual, golden, thresholds.pixel_tolerance));
  } else {
    diff =
        cv::Mat(std::max(1, golden.rows), std::max(1, golden.cols), CV_8UC3, cv::Scalar(0, 0, 255));
  }
  if (!cv::imwrite(golden_png, golden) || !cv::imwrite(comparison.diff_png, diff) ||
      (!actual.empty() && !cv::imwrite(actual_png, actual))) {
    throw std::runtime_error("cannot write comparison images in " + out_dir);
  }

  std::ofstream html(comparison.html);
  if (!html) throw std::runtime_error("cannot write " + comparison.html);
  char numbers[160];
  std::snprintf(numbers, sizeof(numbers),
                "SSIM %.4f (pass &ge; %.4f), mismatching pixels %.3f%% (pass &le; %.3f%%)%s",
                comparison.ssim, thresholds.min_ssim, 100.0 * comparison.mismatch_fraction,
                100.0 * thresholds.max_mismatch_fraction,
                comparison.size_matches ? "" : ", sizes differ");
  const auto file = [](const std::string& path) { return fs::path(path).filename().string(); };
  html << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" << comparison.name
       << " mismatch</title>\n<style>body{font-family:sans-serif}td{vertical-align:top;"
          "padding:4px}img{max-width:100%}</style></head><body>\n"
       << "<h1>" << comparison.name << ": mismatch</h1>\n<p>" << numbers << "</p>\n"
       << "<table><tr><th>golden</th><th>actual</th><th>diff (red: &gt; "
       << thresholds.pixel_tolerance << " levels)</th></tr>\n<tr><td><img src=\""
       << file(golden_png) << "\"></td><td>"
       << (actual.empty() ? std::string("(missing)") : "<img src=\"" + file(actual_png) + "\">")
       << "</td><td><img src=\"" << file(comparison.diff_png)
       << "\"></td></tr></table>\n</body></html>\n";
}

}  // namespace stonewalk
