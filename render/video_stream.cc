#include "render/video_stream.h"

#include <chrono>
#include <utility>

#include "core/interrupt.h"

namespace stonewalk {
namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

int Pick(int option, int recorded) { return option > 0 ? option : recorded; }

}  // namespace

VideoStream::VideoStream(const RunFiles& run, const std::string& path, const VideoOptions& options)
    : run_(run),
      options_(options),
      scene_(run),
      renderer_(run.model.get(), Pick(options.width, run.format.width),
                Pick(options.height, run.format.height), options.render),
      encoder_(path, renderer_.width(), renderer_.height(),
               options.fps > 0.0 ? options.fps : run.format.fps),
      chase_(options.camera) {
  summary_.path = path;
  summary_.width = renderer_.width();
  summary_.height = renderer_.height();
  summary_.fps = options.fps > 0.0 ? options.fps : run.format.fps;
  summary_.fourcc = encoder_.fourcc();
  encoding_ =
      std::make_unique<EncodingThread>(encoder_, options.queue_capacity, [this](int encoded) {
        // Progress needs the total, which only the complete trace gives.
        const int total = total_frames_.load();
        if (options_.progress && total > 0) options_.progress(encoded, total);
      });
}

VideoStream::~VideoStream() = default;

void VideoStream::Advance() { RenderCovered(false); }

VideoSummary VideoStream::Finish() {
  RenderCovered(true);
  encoding_->Finish();
  encoder_.Close();
  summary_.frames = next_frame_;
  summary_.timing.frames = next_frame_;
  summary_.timing.wall_s = next_frame_ > 0 ? Now() - started_ : 0.0;
  return summary_;
}

void VideoStream::RenderCovered(bool complete) {
  scene_.Extend(complete);
  const TraceSamples& trace = run_.trace;
  if (trace.rows() == 0) return;
  const double fps = summary_.fps;
  // The frame count grows with the trace's duration and is final once it is complete.
  const int frames = VideoFrameCount(run_.duration(), fps);
  if (complete) total_frames_ = frames;
  for (; next_frame_ < frames; ++next_frame_) {
    const double time = scene_.start_time() + next_frame_ / fps;
    // A later row may still be the one RowAt picks (it allows 1e-9 s), and touchdowns
    // arrive before their row: wait for a row past the frame's time.
    if (!complete && !(trace.t.back() > time + 1e-9)) break;
    ThrowIfInterrupted();  // the frames so far are in a staged file that is discarded
    if (next_frame_ == 0) started_ = Now();
    const Vec3 pelvis = scene_.PelvisAt(trace.RowAt(time));
    if (next_frame_ == 0) {
      chase_.Reset(pelvis);
    } else {
      chase_.Update(pelvis, 1.0 / fps);
    }
    const double render_start = Now();
    cv::Mat frame = RenderRunFrame(scene_, renderer_, chase_.camera(), time);
    if (options_.frame_rendered) options_.frame_rendered(frame);
    summary_.timing.render_s += Now() - render_start;
    encoding_->Push(std::move(frame));
  }
}

}  // namespace stonewalk
