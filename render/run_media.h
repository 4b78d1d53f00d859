// The media `stonewalk run` and `stonewalk render` write into a run directory
// (docs/method.md §7): video.mp4 (chase camera, overlays, title "<scenario>  seed <seed>", at
// the run's recorded [render] size and fps, real time) and strip.png (the robot at
// every touchdown, side view, as the paper's Figs. 14-16). Both read only the run's
// files (scene.xml, trace.csv, stones.json, steps.csv, run.json), so they work on a
// staged directory before it is committed. This header is deliberately light (no
// MuJoCo, OpenCV or GL types) so command code can include it next to core/scenario.h.
#pragma once

#include <functional>
#include <string>

namespace stonewalk {

// Renders run_dir's trace into video_path (H.264 MP4; T simulated seconds give
// round(T * fps) frames). progress(done, total), when given, is called after each
// encoded frame. Throws InputError (core/error.h) naming the file for a bad run
// directory, std::runtime_error when no video can be written.
void WriteRunVideo(const std::string& run_dir, const std::string& video_path,
                   const std::function<void(int done, int total)>& progress = {});

// Renders the touchdown strip of run_dir into png_path. Same errors as WriteRunVideo.
void WriteStrip(const std::string& run_dir, const std::string& png_path);

// A progress callback for WriteRunVideo printing "<label>: i/n frames" on stderr
// (rewriting one line on a terminal, every tenth otherwise).
std::function<void(int done, int total)> StderrFrameProgress(const std::string& label);

}  // namespace stonewalk
