#include "render/replay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/interrupt.h"
#include "core/json_file.h"
#include "render/overlays.h"
#include "render/run_files.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;

const Rgba kNextWindow = {0.15f, 0.95f, 0.25f, 0.6f};
const Rgba kLaterWindow = {0.2f, 0.6f, 1.0f, 0.45f};
const Rgba kSwingPath = {1.0f, 0.45f, 0.05f, 0.9f};
constexpr double kSwingPathRadius = 0.006;
// Spacing of the swing path's samples, s.
constexpr double kPathSampleInterval = 0.01;

// One swing phase: consecutive "ss" rows [begin, end] with the same stance foot.
struct SwingPhase {
  size_t begin = 0;
  size_t end = 0;
  int sole_site = -1;
};

// A loaded run ready to be posed at any trace row, with the per-row quantities the
// overlays need precomputed.
class RunScene {
 public:
  explicit RunScene(const RunFiles& run) : run_(run), data_(MakeData(run.model.get())) {
    const mjModel* m = run_.model.get();
    pelvis_body_ = mj_name2id(m, mjOBJ_BODY, "pelvis");
    if (pelvis_body_ < 0) pelvis_body_ = m->nbody > 1 ? 1 : 0;
    robot_root_ = m->body_rootid[pelvis_body_];
    FindSwingPhases();
    SampleSwingPaths();
    AccumulateBarrierMinima();
  }

  const RunFiles& run() const { return run_; }
  const mjModel* model() const { return run_.model.get(); }
  const mjData* data() const { return data_.get(); }
  double start_time() const { return run_.start_time(); }

  // Sets the pose of a trace row and computes positions (mj_forward).
  void Pose(size_t row) {
    SetQpos(row);
    mj_forward(run_.model.get(), data_.get());
  }

  Vec3 PelvisAt(size_t row) {
    SetQpos(row);
    mj_kinematics(run_.model.get(), data_.get());
    const mjtNum* p = data_->xpos + 3 * pelvis_body_;
    return {p[0], p[1], p[2]};
  }

  bool IsRobotGeom(int geom_id) const {
    return geom_id >= 0 && run_.model->body_rootid[run_.model->geom_bodyid[geom_id]] == robot_root_;
  }

  int TouchdownsBy(double time) const {
    return static_cast<int>(
        std::count_if(run_.touchdowns.begin(), run_.touchdowns.end(),
                      [&](const Touchdown& td) { return td.t <= time + 1e-9; }));
  }

  // Windows of the stones not stepped on yet, the next one highlighted.
  void AddUpcomingWindows(mjvScene& scene, int touchdowns) const {
    for (const StoneWindow& stone : run_.stones) {
      if (stone.index < touchdowns) continue;
      AddFootholdWindow(scene, stone.target, stone.tolerance, stone.top_z,
                        stone.index == touchdowns ? kNextWindow : kLaterWindow);
    }
  }

  void AddAllWindows(mjvScene& scene) const {
    for (const StoneWindow& stone : run_.stones) {
      AddFootholdWindow(scene, stone.target, stone.tolerance, stone.top_z, kLaterWindow);
    }
  }

  // The path of the latest swing phase that began at or before `row`, up to `row`.
  void AddSwingPath(mjvScene& scene, size_t row) const {
    const SwingPhase* phase = nullptr;
    for (const SwingPhase& candidate : phases_) {
      if (candidate.begin <= row) phase = &candidate;
    }
    if (phase == nullptr || phase->sole_site < 0) return;
    std::vector<std::array<double, 3>> points;
    const size_t last = std::min(row, phase->end);
    for (const auto& [sample_row, position] : path_samples_) {
      if (sample_row < phase->begin || sample_row > last) continue;
      points.push_back(position[phase->sole_site == left_sole_ ? 0 : 1]);
    }
    AddPolyline(scene, points, kSwingPathRadius, kSwingPath);
  }

  HudText Hud(double time, size_t row) const {
    HudText hud;
    hud.title = run_.title;
    hud.step = TouchdownsBy(time);
    hud.steps = static_cast<int>(run_.stones.size());
    hud.time = time;
    hud.barriers_ok = true;
    for (double h : run_.trace.barriers[row]) {
      if (std::isfinite(h) && h < 0.0) hud.barriers_ok = false;
    }
    hud.barrier_min = barrier_min_so_far_[row];
    hud.barrier_min_known = std::isfinite(hud.barrier_min);
    return hud;
  }

 private:
  void SetQpos(size_t row) {
    const mjModel* m = run_.model.get();
    std::copy_n(run_.trace.qpos_row(row), m->nq, data_->qpos);
    mju_zero(data_->qvel, m->nv);
  }

  void FindSwingPhases() {
    const mjModel* m = run_.model.get();
    left_sole_ = mj_name2id(m, mjOBJ_SITE, "left_sole");
    right_sole_ = mj_name2id(m, mjOBJ_SITE, "right_sole");
    const TraceSamples& trace = run_.trace;
    for (size_t r = 0; r < trace.rows(); ++r) {
      if (trace.domain[r] != "ss") continue;
      const bool continues = !phases_.empty() && phases_.back().end + 1 == r &&
                             trace.stance[phases_.back().end] == trace.stance[r];
      if (continues) {
        phases_.back().end = r;
        continue;
      }
      SwingPhase phase;
      phase.begin = phase.end = r;
      phase.sole_site = trace.stance[r] == "left" ? right_sole_ : left_sole_;
      phases_.push_back(phase);
    }
  }

  void SampleSwingPaths() {
    if (left_sole_ < 0 || right_sole_ < 0) return;
    const TraceSamples& trace = run_.trace;
    double next_time = -std::numeric_limits<double>::infinity();
    for (size_t r = 0; r < trace.rows(); ++r) {
      const bool phase_edge = std::any_of(phases_.begin(), phases_.end(), [&](const SwingPhase& p) {
        return p.begin == r || p.end == r;
      });
      if (trace.t[r] < next_time && !phase_edge) continue;
      next_time = trace.t[r] + kPathSampleInterval;
      PelvisAt(r);
      std::array<std::array<double, 3>, 2> soles{};
      for (int i = 0; i < 3; ++i) {
        soles[0][i] = data_->site_xpos[3 * left_sole_ + i];
        soles[1][i] = data_->site_xpos[3 * right_sole_ + i];
      }
      path_samples_.emplace_back(r, soles);
    }
  }

  void AccumulateBarrierMinima() {
    double lowest = std::numeric_limits<double>::infinity();
    for (const auto& row : run_.trace.barriers) {
      for (double h : row) {
        if (std::isfinite(h)) lowest = std::min(lowest, h);
      }
      barrier_min_so_far_.push_back(lowest);
    }
  }

  const RunFiles& run_;
  DataPtr data_;
  int pelvis_body_ = 0;
  int robot_root_ = 0;
  int left_sole_ = -1;
  int right_sole_ = -1;
  std::vector<SwingPhase> phases_;
  std::vector<std::pair<size_t, std::array<std::array<double, 3>, 2>>> path_samples_;
  std::vector<double> barrier_min_so_far_;
};

// The chase camera after each frame step of 1/fps from the trace's start.
std::vector<mjvCamera> ChaseTrack(RunScene& scene, const ChaseCameraSettings& settings, double fps,
                                  int frames) {
  ChaseCamera chase(settings);
  std::vector<mjvCamera> cameras;
  for (int i = 0; i < frames; ++i) {
    const Vec3 pelvis = scene.PelvisAt(scene.run().trace.RowAt(scene.start_time() + i / fps));
    if (i == 0) {
      chase.Reset(pelvis);
    } else {
      chase.Update(pelvis, 1.0 / fps);
    }
    cameras.push_back(chase.camera());
  }
  return cameras;
}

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

// A video-style frame: chase camera, windows, swing path, HUD.
cv::Mat RenderRunFrame(RunScene& scene, FrameRenderer& renderer, const mjvCamera& camera,
                       double time) {
  const size_t row = scene.run().trace.RowAt(time);
  scene.Pose(row);
  renderer.UpdateScene(scene.data(), camera);
  scene.AddUpcomingWindows(renderer.scene(), scene.TouchdownsBy(time));
  scene.AddSwingPath(renderer.scene(), row);
  cv::Mat frame = renderer.Render();
  DrawHud(frame, scene.Hud(time, row));
  return frame;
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
  VideoSummary summary;
  summary.path = path;
  summary.width = options.width > 0 ? options.width : run.format.width;
  summary.height = options.height > 0 ? options.height : run.format.height;
  summary.fps = options.fps > 0.0 ? options.fps : run.format.fps;
  summary.frames = VideoFrameCount(run.duration(), summary.fps);
  RunScene scene(run);
  const std::vector<mjvCamera> cameras =
      ChaseTrack(scene, options.camera, summary.fps, summary.frames);
  FrameRenderer renderer(scene.model(), summary.width, summary.height, options.render);
  VideoEncoder encoder(path, summary.width, summary.height, summary.fps);
  summary.fourcc = encoder.fourcc();
  const auto render_frame = [&](int i) {
    return RenderRunFrame(scene, renderer, cameras[static_cast<size_t>(i)],
                          scene.start_time() + i / summary.fps);
  };
  summary.timing = RenderAndEncode(summary.frames, render_frame, encoder, options.queue_capacity,
                                   options.progress);
  encoder.Close();
  return summary;
}

StripImage ComposeStrip(const RunFiles& run, const StripOptions& options) {
  RunScene scene(run);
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
                                    const std::string& out_dir,
                                    const CompareThresholds& thresholds) {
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
  return comparison;
}

}  // namespace stonewalk
