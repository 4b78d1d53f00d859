// Visual-regression comparison of rendered frames against golden images. A frame
// passes when its structural similarity (SSIM, OpenCV contrib quality module, the
// smallest of the three colour channels' means) reaches a floor AND only a tiny
// fraction of pixels differ from the golden by more than a per-pixel tolerance. A
// failing frame gets a diff image and a side-by-side HTML page for a human to judge.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace stonewalk {

struct CompareThresholds {
  // Minimum SSIM (smallest per-channel mean SSIM) for a pass.
  double min_ssim = 0.99;
  // A pixel mismatches when any channel differs by more than this (0..255).
  int pixel_tolerance = 32;
  // Maximum fraction of mismatching pixels for a pass.
  double max_mismatch_fraction = 0.002;
};

struct FrameComparison {
  std::string name;
  double ssim = 0.0;
  double mismatch_fraction = 1.0;
  bool size_matches = false;
  bool passed = false;
  // Written only for a failing frame (empty otherwise).
  std::string diff_png;
  std::string html;
};

struct SnapshotComparison {
  std::vector<FrameComparison> frames;
  // True when there was at least one frame and every frame passed.
  bool passed = false;
};

// Compares two BGR images (no files written).
FrameComparison CompareImages(const cv::Mat& actual, const cv::Mat& golden,
                              const CompareThresholds& thresholds);

// Writes <out_dir>/<name>_diff.png (golden in grey, mismatching pixels in red) and
// <out_dir>/<name>.html (golden | actual | diff), copying both images next to them,
// and fills comparison.diff_png / comparison.html.
void WriteMismatchReport(const cv::Mat& actual, const cv::Mat& golden,
                         const CompareThresholds& thresholds, const std::string& out_dir,
                         FrameComparison& comparison);

}  // namespace stonewalk
