#include "render/replay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "core/error.h"
#include "core/interrupt.h"
#include "core/json_file.h"
#include "render/overlays.h"
#include "render/run_files.h"
#include "render/run_scene.h"
#include "render/video_stream.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;

// The chase camera at time t (from the trace's start): the video's frame steps of
// 1/fps up to the last frame at or before t, then the remainder.
mjvCamera ChaseCameraAt(RunScene& scene, const ChaseCameraSettings& settings, double fps,
                        double t) {
  ChaseCamera chase(settings);
  const int frame = static_cast<int>(std::floor(std::max(0.0, t) * fps + 1e-9));
  const TraceSamples& trace = scene.run().trace;
  chase.Reset(scene.PelvisAt(trace.RowAt(scene.start_time())));
  for (int i = 1; i <= frame; ++i) {
    chase.Update(scene.PelvisAt(trace.RowAt(scene.start_time() + i / fps)), 1.0 / fps);
  }
  const double remainder = t - frame / fps;
  if (remainder > 1e-9)
    chase.Update(scene.PelvisAt(trace.RowAt(scene.start_time() + t)), remainder);
  return chase.camera();
}

void WriteComparisonIndex(const SnapshotComparison& comparison, const std::string& out_dir) {
  const std::string path = (fs::path(out_dir) / "index.html").string();
  std::ofstream html(path);
  if (!html) throw std::runtime_error("cannot write " + path);
  html << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>snapshot comparison"
          "</title></head><body>\n<h1>snapshot comparison: "
       << (comparison.passed ? "pass" : "MISMATCH")
       << "</h1>\n<table border=\"1\"><tr><th>frame</th><th>SSIM</th><th>mismatching "
          "pixels</th><th>result</th></tr>\n";
  for (const FrameComparison& frame : comparison.frames) {
    char numbers[96];
    std::snprintf(numbers, sizeof(numbers), "<td>%.4f</td><td>%.3f%%</td>", frame.ssim,
                  100.0 * frame.mismatch_fraction);
    html << "<tr><td>" << frame.name << "</td>" << numbers << "<td>";
    if (frame.passed) {
      html << "pass";
    } else {
      html << "<a href=\"" << fs::path(frame.html).filename().string() << "\">mismatch</a>";
    }
    html << "</td></tr>\n";
  }
  html << "</table>\n</body></html>\n";
}

}  // namespace

int VideoFrameCount(double duration_s, double fps) {
  return std::max(1, static_cast<int>(std::lround(duration_s * fps)));
}

VideoSummary RenderVideo(const RunFiles& run, const std::string& path,
                         const VideoOptions& options) {
  VideoStream stream(run, path, options);
  return stream.Finish();
}

StripImage ComposeStrip(const RunFiles& run, const StripOptions& options) {
  RunScene scene(run);
  scene.Extend(true);
  const mjModel* m = scene.model();

  // The course box: stones, and the pelvis over the whole trace with room for the
  // legs below and the torso and head above.
  Vec3 low = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
              std::numeric_limits<double>::infinity()};
  Vec3 high = {-low[0], -low[1], -low[2]};
  const auto include = [&](const Vec3& p) {
    for (int i = 0; i < 3; ++i) {
      low[i] = std::min(low[i], p[i]);
      high[i] = std::max(high[i], p[i]);
    }
  };
  for (const StoneWindow& stone : run.stones) {
    include({stone.center[0] - stone.half_size[0], stone.center[1] - stone.half_size[1],
             stone.top_z - 0.3});
    include(
        {stone.center[0] + stone.half_size[0], stone.center[1] + stone.half_size[1], stone.top_z});
  }
  for (size_t r = 0; r < run.trace.rows(); r += 10) {
    const Vec3 pelvis = scene.PelvisAt(r);
    include({pelvis[0] - 0.6, pelvis[1], pelvis[2] - 1.2});
    include({pelvis[0] + 0.6, pelvis[1], pelvis[2] + 0.9});
  }

  const int height = options.height;
  const double aspect = (high[0] - low[0]) / (high[2] - low[2]);
  int width = std::clamp(static_cast<int>(std::lround(height * aspect)), height, options.max_width);
  width += width % 2;
  FrameSettings settings;
  settings.fovy_deg = options.fovy_deg;
  settings.shadow_half_width = 0.5 * (high[0] - low[0]) + 1.0;
  FrameRenderer renderer(m, width, height, settings);
  const mjvCamera camera = SideCamera(low, high, static_cast<double>(width) / height,
                                      options.fovy_deg, options.elevation_deg);

  StripImage strip;
  // Background: the course without the robot, every stone's window shown.
  scene.Pose(0);
  renderer.UpdateScene(scene.data(), camera);
  FilterSceneGeoms(renderer.scene(), [&](const mjvGeom& geom) {
    return !(geom.objtype == mjOBJ_GEOM && scene.IsRobotGeom(geom.objid));
  });
  scene.AddAllWindows(renderer.scene());
  strip.image = renderer.Render();
  strip.pose_index = cv::Mat(height, width, CV_32SC1, cv::Scalar(-1));

  std::vector<cv::Rect> boxes;
  for (size_t i = 0; i < run.touchdowns.size(); ++i) {
    ThrowIfInterrupted();
    scene.Pose(run.trace.RowAt(run.touchdowns[i].t));
    renderer.UpdateScene(scene.data(), camera);
    scene.AddAllWindows(renderer.scene());
    const cv::Mat colour = renderer.Render();
    const cv::Mat ids = renderer.RenderGeomIds();
    cv::Mat robot(height, width, CV_8UC1, cv::Scalar(0));
    for (int row = 0; row < height; ++row) {
      const int* id = ids.ptr<int>(row);
      unsigned char* mask = robot.ptr<unsigned char>(row);
      for (int col = 0; col < width; ++col) mask[col] = scene.IsRobotGeom(id[col]) ? 255 : 0;
    }
    colour.copyTo(strip.image, robot);
    strip.pose_index.setTo(cv::Scalar(static_cast<int>(i)), robot);
    strip.pose_pixels.push_back(cv::countNonZero(robot));
    boxes.push_back(cv::boundingRect(robot));
  }
  if (options.label_steps) {
    const double scale = height / 960.0;
    for (size_t i = 0; i < boxes.size(); ++i) {
      if (boxes[i].area() == 0) continue;
      const std::string label = std::to_string(run.touchdowns[i].step);
      const cv::Point anchor(boxes[i].x + boxes[i].width / 2 - static_cast<int>(10 * scale),
                             std::max(static_cast<int>(24 * scale), boxes[i].y - 6));
      // White with a dark outline reads on the sky and on the stones.
      const int thickness = std::max(1, static_cast<int>(2 * scale));
      cv::putText(strip.image, label, anchor, cv::FONT_HERSHEY_SIMPLEX, scale,
                  cv::Scalar(20, 20, 20), thickness + 2, cv::LINE_AA);
      cv::putText(strip.image, label, anchor, cv::FONT_HERSHEY_SIMPLEX, scale,
                  cv::Scalar(255, 255, 255), thickness, cv::LINE_AA);
    }
  }
  return strip;
}

std::string SnapshotName(double time) {
  char name[48];
  std::snprintf(name, sizeof(name), "snapshot_%06ldms.png", std::lround(time * 1000.0));
  return name;
}

double SnapshotTime(const std::string& file_name) {
  int milliseconds = 0;
  char tail[8] = "";
  if (std::sscanf(file_name.c_str(), "snapshot_%dms%7s", &milliseconds, tail) == 2 &&
      std::string(tail) == ".png" && file_name == SnapshotName(milliseconds / 1000.0)) {
    return milliseconds / 1000.0;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

std::vector<double> DefaultSnapshotTimes(double duration_s) {
  std::vector<double> times;
  for (int quarter = 0; quarter <= 4; ++quarter) {
    times.push_back(std::floor(duration_s * quarter * 250.0 + 1e-6) / 1000.0);
  }
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

std::vector<cv::Mat> RenderSnapshots(const RunFiles& run, const std::vector<double>& times,
                                     const SnapshotOptions& options) {
  RunScene scene(run);
  scene.Extend(true);
  FrameRenderer renderer(scene.model(), options.width, options.height, options.render);
  std::vector<cv::Mat> frames;
  for (double t : times) {
    ThrowIfInterrupted();
    const mjvCamera camera = ChaseCameraAt(scene, options.camera, options.fps, t);
    frames.push_back(RenderRunFrame(scene, renderer, camera, scene.start_time() + t));
    if (options.progress) {
      options.progress(static_cast<int>(frames.size()), static_cast<int>(times.size()));
    }
  }
  return frames;
}

std::vector<GoldenImage> LoadGoldenImages(const std::string& golden_dir) {
  std::vector<GoldenImage> goldens;
  if (fs::is_directory(golden_dir)) {
    for (const auto& entry : fs::directory_iterator(golden_dir)) {
      if (!entry.is_regular_file() || entry.path().extension() != ".png") continue;
      GoldenImage golden;
      golden.path = entry.path().string();
      golden.time = SnapshotTime(entry.path().filename().string());
      goldens.push_back(golden);
    }
  }
  if (goldens.empty()) throw InputError(golden_dir, 0, "", "no golden PNG images");
  std::sort(goldens.begin(), goldens.end(),
            [](const GoldenImage& a, const GoldenImage& b) { return a.path < b.path; });
  for (GoldenImage& golden : goldens) {
    golden.image = cv::imread(golden.path, cv::IMREAD_COLOR);
    if (golden.image.empty()) throw InputError(golden.path, 0, "", "unreadable PNG");
    if (golden.image.cols % 2 != 0 || golden.image.rows % 2 != 0) {
      throw InputError(golden.path, 0, "", "image size must be even");
    }
  }
  return goldens;
}

SnapshotComparison CompareSnapshots(const RunFiles& run, const std::vector<GoldenImage>& goldens,
                                    const std::string& out_dir, const CompareThresholds& thresholds,
                                    std::vector<cv::Mat>* rendered_frames) {
  if (!out_dir.empty()) fs::create_directories(out_dir);
  // Render the frames of each golden size with one renderer.
  std::vector<cv::Mat> actual(goldens.size());
  std::vector<bool> rendered(goldens.size(), false);
  for (size_t i = 0; i < goldens.size(); ++i) {
    if (rendered[i]) continue;
    const cv::Size size = goldens[i].image.size();
    std::vector<size_t> group;
    std::vector<double> times;
    for (size_t j = i; j < goldens.size(); ++j) {
      // A golden whose name encodes no time has no frame to compare with.
      if (goldens[j].image.size() != size || !std::isfinite(goldens[j].time)) continue;
      group.push_back(j);
      times.push_back(goldens[j].time);
      rendered[j] = true;
    }
    if (times.empty()) continue;
    SnapshotOptions options;
    options.width = size.width;
    options.height = size.height;
    std::vector<cv::Mat> frames = RenderSnapshots(run, times, options);
    for (size_t k = 0; k < group.size(); ++k) actual[group[k]] = frames[k];
  }

  SnapshotComparison comparison;
  comparison.passed = !goldens.empty();
  for (size_t i = 0; i < goldens.size(); ++i) {
    FrameComparison frame = CompareImages(actual[i], goldens[i].image, thresholds);
    frame.name = fs::path(goldens[i].path).stem().string();
    if (!frame.passed && !out_dir.empty()) {
      WriteMismatchReport(actual[i], goldens[i].image, thresholds, out_dir, frame);
    }
    comparison.passed = comparison.passed && frame.passed;
    comparison.frames.push_back(frame);
  }
  if (!out_dir.empty()) WriteComparisonIndex(comparison, out_dir);
  if (rendered_frames) *rendered_frames = std::move(actual);
  return comparison;
}

}  // namespace stonewalk
