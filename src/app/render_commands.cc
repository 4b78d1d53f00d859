// `stonewalk render` and `stonewalk snapshot`: rendering a run directory again.
// Every input file is read (and rejected with InputError, exit 2) before any output
// exists; outputs are written into a staging directory and renamed into place.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "app/command_registry.h"
#include "core/error.h"
#include "core/run_directory.h"
#include "render/replay.h"
#include "render/run_files.h"
#include "render/run_media.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;

struct RenderCommandOptions {
  std::string run_dir;
};

struct SnapshotCommandOptions {
  std::string run_dir;
  std::string out;
  std::string compare;
  std::vector<double> times;
  int width = 0;
  int height = 0;
  CompareThresholds thresholds;
  bool update = false;  // with --compare: rewrite the goldens that differ
};

// Writes video.mp4 and strip.png into the run directory, each replacing the old file
// only once both are complete.
int RenderCommand(const RenderCommandOptions& options) {
  const RunFiles run = LoadRun(options.run_dir);
  StagedDirectory staged((fs::path(options.run_dir) / ".render").string());
  const fs::path video = fs::path(staged.path()) / "video.mp4";
  const fs::path strip = fs::path(staged.path()) / "strip.png";
  VideoOptions video_options;
  video_options.progress = StderrFrameProgress("render");
  const VideoSummary summary = RenderVideo(run, video.string(), video_options);
  const StripImage strip_image = ComposeStrip(run);
  if (!cv::imwrite(strip.string(), strip_image.image)) {
    throw std::runtime_error("cannot write " + strip.string());
  }
  fs::rename(video, fs::path(options.run_dir) / "video.mp4");
  fs::rename(strip, fs::path(options.run_dir) / "strip.png");
  std::printf("%s: %d frames %dx%d at %g fps (%s), %zu touchdowns in strip.png\n",
              (fs::path(options.run_dir) / "video.mp4").c_str(), summary.frames, summary.width,
              summary.height, summary.fps, summary.fourcc.c_str(), run.touchdowns.size());
  return 0;
}

int WriteSnapshotsCommand(const SnapshotCommandOptions& options, const RunFiles& run) {
  const std::vector<double> times =
      options.times.empty() ? DefaultSnapshotTimes(run.duration()) : options.times;
  for (double t : times) {
    if (!(t >= 0.0) || t > run.duration() + 1e-9) {
      throw InputError("<command line>", 0, "--times",
                       "each time must lie in [0, " + std::to_string(run.duration()) + "] s");
    }
  }
  SnapshotOptions snapshot;
  snapshot.progress = StderrFrameProgress("snapshot");
  if (options.width > 0) snapshot.width = options.width;
  if (options.height > 0) snapshot.height = options.height;
  if (options.width < 0 || options.height < 0 || snapshot.width % 2 != 0 ||
      snapshot.height % 2 != 0) {
    throw InputError("<command line>", 0, "--width/--height", "expected positive even sizes");
  }
  StagedDirectory staged(options.out);
  const std::vector<cv::Mat> frames = RenderSnapshots(run, times, snapshot);
  for (size_t i = 0; i < frames.size(); ++i) {
    const std::string path = (fs::path(staged.path()) / SnapshotName(times[i])).string();
    if (!cv::imwrite(path, frames[i])) throw std::runtime_error("cannot write " + path);
  }
  staged.Commit();
  std::printf("%zu snapshots %dx%d -> %s\n", frames.size(), snapshot.width, snapshot.height,
              staged.final_path().c_str());
  return 0;
}

int CompareSnapshotsCommand(const SnapshotCommandOptions& options, const RunFiles& run,
                            const std::vector<GoldenImage>& goldens) {
  std::unique_ptr<StagedDirectory> staged;
  if (!options.out.empty()) staged = std::make_unique<StagedDirectory>(options.out);
  const SnapshotComparison comparison =
      CompareSnapshots(run, goldens, staged ? staged->path() : "", options.thresholds);
  if (staged) staged->Commit();
  for (const FrameComparison& frame : comparison.frames) {
    std::printf("%s: SSIM %.4f, %.3f%% pixels differ: %s\n", frame.name.c_str(), frame.ssim,
                100.0 * frame.mismatch_fraction, frame.passed ? "match" : "MISMATCH");
  }
  std::printf("%s: %s%s%s\n", options.compare.c_str(),
              comparison.passed ? "all frames match" : "frames differ",
              staged ? ", report in " : "", staged ? staged->final_path().c_str() : "");
  return comparison.passed ? 0 : 1;
}

// Rewrites each golden that differs with the frame rendered now (each file replaced
// only once its new PNG is complete) and leaves the matching ones as they were.
int UpdateGoldensCommand(const SnapshotCommandOptions& options, const RunFiles& run,
                         const std::vector<GoldenImage>& goldens) {
  std::vector<cv::Mat> rendered;
  const SnapshotComparison comparison =
      CompareSnapshots(run, goldens, "", options.thresholds, &rendered);
  int changed = 0, kept = 0, stuck = 0;
  for (size_t i = 0; i < goldens.size(); ++i) {
    const FrameComparison& frame = comparison.frames[i];
    if (frame.passed) {
      ++kept;
      continue;
    }
    if (rendered[i].empty()) {
      std::printf("%s: SSIM %.4f, differs but its name gives no time: left as it was\n",
                  frame.name.c_str(), frame.ssim);
      ++stuck;
      continue;
    }
    const fs::path golden(goldens[i].path);
    const fs::path staging = golden.parent_path() / ("." + golden.stem().string() + ".partial-" +
                                                     std::to_string(getpid()) + ".png");
    if (!cv::imwrite(staging.string(), rendered[i])) {
      throw std::runtime_error("cannot write " + staging.string());
    }
    fs::rename(staging, golden);
    std::printf("%s: SSIM %.4f, %.3f%% pixels differ: updated\n", frame.name.c_str(), frame.ssim,
                100.0 * frame.mismatch_fraction);
    ++changed;
  }
  std::printf(
      "%s: %d golden%s updated, %d unchanged%s\n", options.compare.c_str(), changed,
      changed == 1 ? "" : "s", kept,
      stuck > 0 ? (", " + std::to_string(stuck) + " differ and cannot be updated").c_str() : "");
  return stuck > 0 ? 1 : 0;
}

int SnapshotCommand(const SnapshotCommandOptions& options) {
  if (options.compare.empty() && options.out.empty()) {
    throw InputError("<command line>", 0, "--out", "give --out DIR or --compare GOLDEN_DIR");
  }
  if (options.update && options.compare.empty()) {
    throw InputError("<command line>", 0, "--update", "needs --compare GOLDEN_DIR");
  }
  if (options.update && !options.out.empty()) {
    throw InputError("<command line>", 0, "--update", "writes no report: drop --out");
  }
  if (options.compare.empty()) return WriteSnapshotsCommand(options, LoadRun(options.run_dir));
  const std::vector<GoldenImage> goldens = LoadGoldenImages(options.compare);
  if (options.update) return UpdateGoldensCommand(options, LoadRun(options.run_dir), goldens);
  return CompareSnapshotsCommand(options, LoadRun(options.run_dir), goldens);
}

}  // namespace

void AddRenderCommands(CLI::App& app, CommandAction* selected) {
  auto render = std::make_shared<RenderCommandOptions>();
  CLI::App* render_cmd =
      app.add_subcommand("render", "Render video.mp4 and strip.png of a run directory again");
  render_cmd->add_option("RUN_DIR", render->run_dir, "run directory")->required();
  render_cmd->callback([=] { *selected = [render] { return RenderCommand(*render); }; });

  auto snapshot = std::make_shared<SnapshotCommandOptions>();
  CLI::App* snapshot_cmd = app.add_subcommand(
      "snapshot", "Write PNG frames of a run at fixed times, or compare them with golden images");
  snapshot_cmd->add_option("RUN_DIR", snapshot->run_dir, "run directory")->required();
  snapshot_cmd->add_option("--out", snapshot->out,
                           "directory for the frames (or, with --compare, for the diff report)");
  snapshot_cmd->add_option("--compare", snapshot->compare,
                           "directory of golden snapshot_<ms>ms.png images; exit 1 on a mismatch");
  snapshot_cmd
      ->add_option("--times", snapshot->times,
                   "seconds from the trace's start (default 0, T/4, T/2, 3T/4, T)")
      ->delimiter(',');
  snapshot_cmd->add_option("--width", snapshot->width, "frame width (default 640)");
  snapshot_cmd->add_option("--height", snapshot->height, "frame height (default 360)");
  snapshot_cmd->add_option("--min-ssim", snapshot->thresholds.min_ssim,
                           "smallest SSIM that matches (default 0.99)");
  snapshot_cmd->add_option("--pixel-tolerance", snapshot->thresholds.pixel_tolerance,
                           "per-channel difference that makes a pixel differ (default 32)");
  snapshot_cmd->add_flag("--update", snapshot->update,
                         "with --compare: rewrite the goldens that differ with the frames "
                         "rendered now, print them with their SSIM, exit 0");
  snapshot_cmd->callback([=] { *selected = [snapshot] { return SnapshotCommand(*snapshot); }; });
}

}  // namespace stonewalk
