// The run's video (video.mp4, docs/method.md §7) rendered as its trace grows: each frame is
// rendered as soon as the trace covers its time, and encoded on a second thread.
// RenderVideo (replay.h) uses it on a finished run, and the run command beside a running
// simulation (live_media.h); both give the same bytes because a frame needs only the
// rows up to one past its time and the touchdowns up to its time.
#pragma once

#include <atomic>
#include <memory>
#include <string>

#include "render/replay.h"
#include "render/run_scene.h"

namespace stonewalk {

class VideoStream {
 public:
  // Opens the video at the options' format (0: the run's). `run` must outlive the stream;
  // its trace may be empty now and grow, touchdowns appended no later than the first row
  // after them. Call from one thread, which then owns the GL context.
  VideoStream(const RunFiles& run, const std::string& path, const VideoOptions& options);
  ~VideoStream();

  // Renders every frame the trace covers now.
  void Advance();
  // The trace is complete: renders the remaining frames and closes the file.
  VideoSummary Finish();

 private:
  void RenderCovered(bool complete);

  const RunFiles& run_;
  VideoOptions options_;
  VideoSummary summary_;
  RunScene scene_;
  FrameRenderer renderer_;
  VideoEncoder encoder_;
  std::unique_ptr<EncodingThread> encoding_;
  ChaseCamera chase_;
  int next_frame_ = 0;
  std::atomic<int> total_frames_{0};  // known once the trace is complete (for progress)
  double started_ = 0.0;              // steady clock at the first frame [s]
};

}  // namespace stonewalk
