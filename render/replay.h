// Rendering a finished run from its files alone (docs/method.md §7): the video with its
// overlays (video.mp4), the side-view strip of the robot at every touchdown
// (strip.png, as the paper's Figs. 14-16), snapshots at chosen times, and the visual
// regression check of snapshots against golden images. Each function takes a loaded
// run (run_files.h: scene.xml, trace.csv, stones.json, steps.csv, run.json), puts
// each sampled qpos through mj_forward and renders it; nothing is simulated again.
// Loading is separate from writing so a command can reject bad input before it
// creates any output.
#pragma once

#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/frame_renderer.h"
#include "render/image_compare.h"
#include "render/run_files.h"
#include "render/video_writer.h"

namespace stonewalk {

struct VideoOptions {
  // Frame size and rate; 0 takes the run's recorded format (RunFiles::format).
  int width = 0;
  int height = 0;
  double fps = 0.0;
  // Called after each encoded frame with (done, total); may be empty.
  std::function<void(int, int)> progress;
  // Frames waiting for the encoder at most.
  size_t queue_capacity = 8;
  // Called with each rendered BGR frame before it is encoded; may be empty.
  std::function<void(const cv::Mat&)> frame_rendered;
  ChaseCameraSettings camera;
  FrameSettings render;
};

struct VideoSummary {
  std::string path;
  std::string fourcc;
  int frames = 0;
  int width = 0;
  int height = 0;
  double fps = 0.0;
  PipelineTiming timing;
};

// Number of frames of a real-time video of a run lasting duration_s: round(T * fps),
// at least one.
int VideoFrameCount(double duration_s, double fps);

// Renders the run as a real-time video into `path` (an .mp4): VideoFrameCount frames,
// frame i showing the trace at t0 + i / fps, with the title, HUD and overlays.
VideoSummary RenderVideo(const RunFiles& run, const std::string& path,
                         const VideoOptions& options = {});

struct StripOptions {
  // Image height, pixels; the width follows the course's aspect, up to max_width.
  int height = 480;
  int max_width = 4096;
  // A narrow field of view from far away keeps the side view nearly orthographic.
  double fovy_deg = 20.0;
  // Looking slightly down so the stone tops and their windows are visible, degrees.
  double elevation_deg = -12.0;
  // Print the step number above each pose.
  bool label_steps = true;
};

struct StripImage {
  cv::Mat image;
  // CV_32SC1: per pixel, the index of the touchdown pose drawn there (-1: none).
  cv::Mat pose_index;
  // Robot pixels of each pose before later poses covered it.
  std::vector<int> pose_pixels;
};

// Composes the strip: one fixed side camera over the whole course; the robot-less
// course (stones, windows) rendered once as background; at each touchdown of
// steps.csv the robot's pixels (found by a segmentation render, mjRND_IDCOLOR) pasted
// onto it, later steps in front.
StripImage ComposeStrip(const RunFiles& run, const StripOptions& options = {});

struct SnapshotOptions {
  int width = 640;
  int height = 360;
  // The chase camera's filter advances at this rate, so a snapshot at t = i / fps
  // equals frame i of a video at this rate and size.
  double fps = 30.0;
  // Called after each rendered frame with (done, total); may be empty.
  std::function<void(int, int)> progress;
  ChaseCameraSettings camera;
  FrameSettings render;
};

// File name of the snapshot at time t (from the trace's start):
// "snapshot_<milliseconds, 6 digits>ms.png".
std::string SnapshotName(double time);
// The time a SnapshotName encodes, or NaN for any other name.
double SnapshotTime(const std::string& file_name);

// The fixed snapshot times of a run lasting duration_s: 0, T/4, T/2, 3T/4 and T,
// rounded down to whole milliseconds.
std::vector<double> DefaultSnapshotTimes(double duration_s);

// Renders video-style frames (chase camera, overlays, HUD) at the given times,
// seconds from the trace's start.
std::vector<cv::Mat> RenderSnapshots(const RunFiles& run, const std::vector<double>& times,
                                     const SnapshotOptions& options = {});

struct GoldenImage {
  std::string path;
  // SnapshotTime of its name (NaN when the name encodes none).
  double time = 0.0;
  cv::Mat image;
};

// Every PNG in golden_dir, sorted by name; throws InputError naming the directory
// when it holds none and naming the file when one cannot be read.
std::vector<GoldenImage> LoadGoldenImages(const std::string& golden_dir);

// Renders the run at each golden image's time and size and compares the frames
// (image_compare.h). When out_dir is not empty, writes into it the diff image and
// the side-by-side HTML page of each mismatch, and index.html over all frames. When
// `rendered` is set, it receives the frame rendered for each golden (empty for a golden
// whose name encodes no time), so a caller can replace the goldens that differ.
SnapshotComparison CompareSnapshots(const RunFiles& run, const std::vector<GoldenImage>& goldens,
                                    const std::string& out_dir,
                                    const CompareThresholds& thresholds = {},
                                    std::vector<cv::Mat>* rendered = nullptr);

}  // namespace stonewalk
