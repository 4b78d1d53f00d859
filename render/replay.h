// Rendering a finished run from its directory alone (BRIEF §7): the video with its
// overlays (video.mp4), the side-view strip of the robot at every touchdown
// (strip.png, as the paper's Figs. 14-16), snapshots at chosen times, and the visual
// regression check of snapshots against golden images. Each function loads
// scene.xml, trace.csv, stones.json and steps.csv (run_files.h), puts each sampled
// qpos through mj_forward and renders it; nothing is simulated again.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/frame_renderer.h"
#include "render/image_compare.h"
#include "render/video_writer.h"

namespace stonewalk {

struct RenderOptions {
  // Frame size and rate; 0 takes run.json's "render" {width, height, fps} when it has
  // one, else 1280 x 720 at 30 fps.
  int width = 0;
  int height = 0;
  double fps = 0.0;
  // Output file; empty writes <run_dir>/video.mp4.
  std::string output;
  // Print "render: i/n frames" on stderr.
  bool progress = true;
  // Frames waiting for the encoder at most.
  size_t queue_capacity = 8;
  ChaseCameraSettings camera;
  RenderSettings render;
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

// Renders the run as a real-time video: round(T * fps) frames for a trace of T s,
// frame i showing the trace at t0 + i / fps. Returns what was written.
VideoSummary RenderVideo(const std::string& run_dir, const RenderOptions& options = {});

struct StripOptions {
  // Image height, pixels; the width follows the course's aspect, up to max_width.
  int height = 480;
  int max_width = 4096;
  // A narrow field of view from far away keeps the side view nearly orthographic.
  double fovy_deg = 20.0;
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
StripImage ComposeStrip(const std::string& run_dir, const StripOptions& options = {});
// Writes ComposeStrip's image to out_png.
void RenderStrip(const std::string& run_dir, const std::string& out_png,
                 const StripOptions& options = {});

struct SnapshotOptions {
  int width = 640;
  int height = 360;
  // The chase camera's filter advances at this rate, so a snapshot at t = i / fps
  // equals frame i of a video at this rate and size.
  double fps = 30.0;
  ChaseCameraSettings camera;
  RenderSettings render;
};

// File name of the snapshot at time t: "snapshot_<milliseconds, 6 digits>ms.png".
std::string SnapshotName(double time);

// Renders video-style frames (chase camera, overlays, HUD) at the given times and
// writes them to out_dir/SnapshotName(t); returns the paths written.
std::vector<std::string> WriteSnapshots(const std::string& run_dir, const std::string& out_dir,
                                        const std::vector<double>& times,
                                        const SnapshotOptions& options = {});

// Compares every PNG in golden_dir with the same-named image of a candidate:
// `run_dir_or_frames` is either a run directory (it has trace.csv; the snapshots are
// rendered at the times and size the golden names and images give, into
// out_dir/actual/) or a directory of frames. For each failing frame writes the diff
// image and HTML page into out_dir; always writes out_dir/index.html. Throws
// InputError when golden_dir holds no PNG.
SnapshotComparison CompareSnapshots(const std::string& run_dir_or_frames,
                                    const std::string& golden_dir, const std::string& out_dir,
                                    const CompareThresholds& thresholds = {});

}  // namespace stonewalk
