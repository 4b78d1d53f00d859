// The figure set: every figure is written as SVG (well-formed XML) and PNG (decodes,
// not blank), for a walking run and for a standing run without barriers or steps;
// and a figure drawn from known values shows those values.
#include "report/figures.h"

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>

#include "report/run_data.h"
#include "synthetic_run.h"
#include "test_util.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;

// --- Reading a MathGL SVG back: every stroked path as (stroke colour, points).

struct Polyline {
  std::string stroke;
  std::vector<cv::Point2d> points;
  double width() const {
    double lo = points.front().x, hi = lo;
    for (const auto& p : points) lo = std::min(lo, p.x), hi = std::max(hi, p.x);
    return hi - lo;
  }
  bool vertical() const {
    for (const auto& p : points) {
      if (std::abs(p.x - points.front().x) > 1e-6) return false;
    }
    return points.size() >= 2;
  }
};

void CollectPaths(const tinyxml2::XMLElement* element, const std::string& stroke,
                  std::vector<Polyline>& out) {
  for (; element != nullptr; element = element->NextSiblingElement()) {
    std::string own = stroke;
    if (const char* attribute = element->Attribute("stroke")) own = attribute;
    if (std::string(element->Name()) == "path" && element->Attribute("d") != nullptr &&
        own != "none") {
      Polyline line{own, {}};
      std::istringstream d(element->Attribute("d"));
      std::string token;
      std::vector<double> numbers;
      while (d >> token) {
        if (std::isalpha(static_cast<unsigned char>(token[0]))) continue;  // M, L, Z
        numbers.push_back(std::stod(token));
      }
      for (size_t i = 0; i + 1 < numbers.size(); i += 2) {
        line.points.emplace_back(numbers[i], numbers[i + 1]);
      }
      if (!line.points.empty()) out.push_back(line);
    }
    CollectPaths(element->FirstChildElement(), own, out);
  }
}

std::vector<Polyline> ReadPaths(const fs::path& svg) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.LoadFile(svg.string().c_str()), tinyxml2::XML_SUCCESS);
  std::vector<Polyline> paths;
  if (doc.RootElement() != nullptr)
    CollectPaths(doc.RootElement()->FirstChildElement(), "none", paths);
  return paths;
}

std::vector<Polyline> WithStroke(const std::vector<Polyline>& paths, const char* stroke) {
  std::vector<Polyline> out;
  for (const auto& p : paths) {
    if (p.stroke == stroke) out.push_back(p);
  }
  return out;
}

// The data-to-pixel map of one panel: the grid's outline is the frame, whose edges
// stand for the panel's range.
struct AxisMap {
  double left = 0, right = 0, top = 0, bottom = 0;
  PanelRange range;
  double px(double x) const {
    return left + (x - range.x_lo) / (range.x_hi - range.x_lo) * (right - left);
  }
  double py(double y) const {
    return bottom - (y - range.y_lo) / (range.y_hi - range.y_lo) * (bottom - top);
  }
  double x_of(double px) const {
    return range.x_lo + (px - left) / (right - left) * (range.x_hi - range.x_lo);
  }
  double y_of(double py) const {
    return range.y_lo + (bottom - py) / (bottom - top) * (range.y_hi - range.y_lo);
  }
  double x_per_pixel() const { return (range.x_hi - range.x_lo) / (right - left); }
  double y_per_pixel() const { return (range.y_hi - range.y_lo) / (bottom - top); }
};

AxisMap MapOf(const std::vector<Polyline>& paths, const PanelRange& range) {
  AxisMap map;
  map.range = range;
  map.left = map.top = 1e9;
  map.right = map.bottom = -1e9;
  for (const auto& path : WithStroke(paths, kGridColor)) {
    for (const auto& p : path.points) {
      map.left = std::min(map.left, p.x);
      map.right = std::max(map.right, p.x);
      map.top = std::min(map.top, p.y);
      map.bottom = std::max(map.bottom, p.y);
    }
  }
  EXPECT_GT(map.right - map.left, 500) << "no grid frame found";
  EXPECT_GT(map.bottom - map.top, 300) << "no grid frame found";
  return map;
}

// The series' curve: the widest stroked path of that colour (the legend's sample
// line is short; MathGL may reduce a straight curve to its two ends).
Polyline Curve(const std::vector<Polyline>& paths, const char* stroke) {
  Polyline best{stroke, {}};
  for (const auto& p : WithStroke(paths, stroke)) {
    if (best.points.empty() || p.width() > best.width()) best = p;
  }
  return best;
}

cv::Vec3b Bgr(const char* hex) {
  const unsigned value = static_cast<unsigned>(std::stoul(hex + 1, nullptr, 16));
  return {static_cast<unsigned char>(value & 0xff), static_cast<unsigned char>((value >> 8) & 0xff),
          static_cast<unsigned char>(value >> 16)};
}

// True when a pixel within `radius` of (x, y) has nearly the colour `hex`.
bool PngShowsColourNear(const cv::Mat& image, double x, double y, const char* hex, int radius) {
  const cv::Vec3b want = Bgr(hex);
  for (int r = static_cast<int>(y) - radius; r <= static_cast<int>(y) + radius; ++r) {
    for (int c = static_cast<int>(x) - radius; c <= static_cast<int>(x) + radius; ++c) {
      if (r < 0 || c < 0 || r >= image.rows || c >= image.cols) continue;
      const cv::Vec3b got = image.at<cv::Vec3b>(r, c);
      int distance = 0;
      for (int k = 0; k < 3; ++k) distance += std::abs(int(got[k]) - int(want[k]));
      if (distance < 60) return true;
    }
  }
  return false;
}

// The frames of a figure's `count` panels in its SVG (= PNG pixels), top to bottom: the
// grid's points split at the count − 1 widest vertical gaps (between panels).
std::vector<cv::Rect2d> PanelFrames(const std::vector<Polyline>& paths, size_t count) {
  std::vector<cv::Point2d> points;
  for (const auto& path : WithStroke(paths, kGridColor)) {
    points.insert(points.end(), path.points.begin(), path.points.end());
  }
  std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) { return a.y < b.y; });
  std::vector<size_t> cuts;  // a panel starts at each
  for (size_t i = 1; i < points.size(); ++i) cuts.push_back(i);
  std::sort(cuts.begin(), cuts.end(), [&](size_t a, size_t b) {
    return points[a].y - points[a - 1].y > points[b].y - points[b - 1].y;
  });
  cuts.resize(std::min(cuts.size(), count - 1));
  cuts.push_back(0);
  cuts.push_back(points.size());
  std::sort(cuts.begin(), cuts.end());
  std::vector<cv::Rect2d> frames;
  for (size_t k = 0; k + 1 < cuts.size(); ++k) {
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (size_t i = cuts[k]; i < cuts[k + 1]; ++i) {
      x0 = std::min(x0, points[i].x), x1 = std::max(x1, points[i].x);
      y0 = std::min(y0, points[i].y), y1 = std::max(y1, points[i].y);
    }
    frames.emplace_back(x0, y0, x1 - x0, y1 - y0);
  }
  return frames;
}

// The rows and columns with dark (text-coloured) pixels in a band across the middle of
// `frame`: a line of text there covers many of both, a drawn line or curve only a few of
// one of them.
cv::Size DarkExtentAtTheMiddle(const cv::Mat& image, const cv::Rect2d& frame) {
  const cv::Point2d centre = (frame.tl() + frame.br()) * 0.5;
  const cv::Rect band = cv::Rect(cv::Point(static_cast<int>(centre.x - 0.4 * frame.width),
                                           static_cast<int>(centre.y - 20)),
                                 cv::Point(static_cast<int>(centre.x + 0.4 * frame.width),
                                           static_cast<int>(centre.y + 20))) &
                        cv::Rect(0, 0, image.cols, image.rows);
  std::vector<bool> rows(static_cast<size_t>(band.height), false),
      cols(static_cast<size_t>(band.width), false);
  for (int r = 0; r < band.height; ++r) {
    for (int c = 0; c < band.width; ++c) {
      const cv::Vec3b px = image.at<cv::Vec3b>(band.y + r, band.x + c);
      if (px[0] < 90 && px[1] < 90 && px[2] < 90)
        rows[static_cast<size_t>(r)] = cols[static_cast<size_t>(c)] = true;
    }
  }
  return {static_cast<int>(std::count(cols.begin(), cols.end(), true)),
          static_cast<int>(std::count(rows.begin(), rows.end(), true))};
}

void ExpectFigureSetValid(const fs::path& figures) {
  for (const auto& figure : FigureSet()) {
    SCOPED_TRACE(figure.name);
    const fs::path svg = figures / (std::string(figure.name) + ".svg");
    const fs::path png = figures / (std::string(figure.name) + ".png");
    ASSERT_TRUE(fs::is_regular_file(svg));
    ASSERT_TRUE(fs::is_regular_file(png));
    tinyxml2::XMLDocument doc;
    ASSERT_EQ(doc.LoadFile(svg.string().c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
    ASSERT_NE(doc.RootElement(), nullptr);
    EXPECT_STREQ(doc.RootElement()->Name(), "svg");
    const cv::Mat image = cv::imread(png.string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(image.empty()) << png << " does not decode";
    EXPECT_GE(image.cols, 800);
    EXPECT_GE(image.rows, 500);
    // Axes, labels and curves cover a few per cent of a white canvas.
    EXPECT_TRUE(testing::HasContent(image, 0.01));
  }
}

TEST(Figures, WalkingRunFiguresParseAndAreNotBlank) {
  const fs::path dir = testing::ScratchPath("figures_walk");
  testing::WriteSyntheticRun(dir.string());
  const fs::path figures = dir / "figures";
  fs::create_directories(figures);
  WriteFigures(ReadRunData(dir.string()).figures, figures.string());
  ExpectFigureSetValid(figures);
  fs::remove_all(dir);
}

// A standing run has no barrier values, touchdowns, QP solves or V and δ: the panels of
// those figures carry the "no data in this run" note at their middle, and the panels
// with data (torques, joints, hip velocity, knee phase) do not.
TEST(Figures, StandingRunFiguresSayNoData) {
  const fs::path dir = testing::ScratchPath("figures_stand");
  testing::WriteStandingRun(dir.string(), true);
  const fs::path figures = dir / "figures";
  fs::create_directories(figures);
  const FigureData data = ReadRunData(dir.string()).figures;
  WriteFigures(data, figures.string());
  ExpectFigureSetValid(figures);
  const std::set<std::string> without_data = {"barriers", "placement", "placement_error_hist",
                                              "qp_times", "clf"};
  int notes = 0;
  for (const auto& figure : FigureSet()) {
    SCOPED_TRACE(figure.name);
    const std::string stem = (figures / figure.name).string();
    const size_t panels = figure.plot(data, stem).size();
    const cv::Mat png = cv::imread(stem + ".png", cv::IMREAD_COLOR);
    ASSERT_FALSE(png.empty());
    const std::vector<cv::Rect2d> frames = PanelFrames(ReadPaths(stem + ".svg"), panels);
    ASSERT_EQ(frames.size(), panels);
    for (size_t k = 0; k < frames.size(); ++k) {
      const cv::Size dark = DarkExtentAtTheMiddle(png, frames[k]);
      // The note is a line of text some 350 px wide and 20 px high.
      const bool note = dark.width >= 150 && dark.height >= 12;
      EXPECT_EQ(note, without_data.count(figure.name) == 1)
          << "panel " << k << ": dark pixels over " << dark.width << " columns, " << dark.height
          << " rows";
      notes += note;
    }
  }
  EXPECT_EQ(notes, 8);  // 1 + 2 + 2 + 1 + 2 panels
  fs::remove_all(dir);
}

// The barrier figure of a trace with known minima, read back from the SVG through
// the frame's mapping: the lowest point of each curve is the trace's minimum, at
// the time it occurs; the zero line sits at h = 0 and the dashed step boundaries at
// the touchdown times. The PNG shows the curve's colour at the same place.
TEST(Figures, BarrierFigureShowsTheTraceMinima) {
  const fs::path dir = testing::ScratchPath("figures_known");
  const testing::SyntheticRun known = testing::WriteSyntheticRun(dir.string());
  const FigureData data = ReadRunData(dir.string()).figures;
  const std::string stem = (dir / "barriers").string();
  const std::vector<PanelRange> ranges = PlotBarriers(data, stem);
  ASSERT_EQ(ranges.size(), 1u);
  const std::vector<Polyline> paths = ReadPaths(stem + ".svg");
  const AxisMap map = MapOf(paths, ranges[0]);
  const cv::Mat png = cv::imread(stem + ".png", cv::IMREAD_COLOR);
  ASSERT_FALSE(png.empty());

  constexpr double kCm = 100.0;
  for (int i = 0; i < 4; ++i) {
    SCOPED_TRACE("h" + std::to_string(i + 1));
    const Polyline curve = Curve(paths, kBarrierColors[i]);
    ASSERT_GE(curve.points.size(), 2u);
    EXPECT_NEAR(curve.width(), map.right - map.left, 1.0);  // spans the whole run
    const auto lowest = std::max_element(curve.points.begin(), curve.points.end(),
                                         [](const auto& a, const auto& b) { return a.y < b.y; });
    EXPECT_NEAR(map.y_of(lowest->y), known.h_min[i] * kCm, 1.0 * map.y_per_pixel());
    EXPECT_NEAR(map.x_of(lowest->x), known.h_min_time[i], 3.0 * map.x_per_pixel());
    EXPECT_TRUE(PngShowsColourNear(png, map.px(known.h_min_time[i]), map.py(known.h_min[i] * kCm),
                                   kBarrierColors[i], 3));
  }
  // h3 dips below zero: its lowest point is drawn below the zero line.
  const Polyline zero = [&] {
    Polyline widest{kZeroLineColor, {}};
    for (const auto& p : WithStroke(paths, kZeroLineColor)) {
      if (widest.points.empty() || p.width() > widest.width()) widest = p;
    }
    return widest;
  }();
  ASSERT_FALSE(zero.points.empty());
  EXPECT_NEAR(zero.width(), map.right - map.left, 1.0);
  for (const auto& p : zero.points) EXPECT_NEAR(p.y, map.py(0.0), 0.5);

  std::vector<double> boundaries;
  for (const auto& p : WithStroke(paths, kStepLineColor)) {
    if (p.vertical()) boundaries.push_back(map.x_of(p.points.front().x));
  }
  std::sort(boundaries.begin(), boundaries.end());
  ASSERT_EQ(boundaries.size(), known.touchdown_times.size());
  for (size_t k = 0; k < boundaries.size(); ++k) {
    EXPECT_NEAR(boundaries[k], known.touchdown_times[k], 0.5 * map.x_per_pixel());
  }
  fs::remove_all(dir);
}

// The torque-norm curve peaks at the largest ||ctrl|| of the trace.
TEST(Figures, TorqueNormFigureShowsThePeak) {
  const fs::path dir = testing::ScratchPath("figures_torque");
  const testing::SyntheticRun known = testing::WriteSyntheticRun(dir.string());
  const std::string stem = (dir / "torque").string();
  const std::vector<PanelRange> ranges = PlotTorqueNorm(ReadRunData(dir.string()).figures, stem);
  const std::vector<Polyline> paths = ReadPaths(stem + ".svg");
  const AxisMap map = MapOf(paths, ranges.at(0));
  const Polyline curve = Curve(paths, "#0072b2");
  ASSERT_GT(curve.points.size(), 20u);
  const auto highest = std::min_element(curve.points.begin(), curve.points.end(),
                                        [](const auto& a, const auto& b) { return a.y < b.y; });
  EXPECT_NEAR(map.y_of(highest->y), known.torque_norm_max, 1.0 * map.y_per_pixel());
  fs::remove_all(dir);
}

// Without barrier values the figure draws no barrier curve (only legend samples).
TEST(Figures, StandingRunDrawsNoBarrierCurve) {
  const fs::path dir = testing::ScratchPath("figures_nocurve");
  testing::WriteStandingRun(dir.string(), false);
  const std::string stem = (dir / "barriers").string();
  PlotBarriers(ReadRunData(dir.string()).figures, stem);
  const std::vector<Polyline> paths = ReadPaths(stem + ".svg");
  for (const char* colour : kBarrierColors) {
    const std::vector<Polyline> drawn = WithStroke(paths, colour);
    // The legend's sample line is there, so the series was plotted (and found empty).
    ASSERT_FALSE(drawn.empty()) << colour << " is not in the figure at all";
    for (const auto& p : drawn) EXPECT_LE(p.points.size(), 2u) << colour;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace stonewalk
