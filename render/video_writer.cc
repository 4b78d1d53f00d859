#include "render/video_writer.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <memory>
#include <stdexcept>
#include <thread>

#include "core/interrupt.h"

namespace stonewalk {
namespace {

int Fourcc(const std::string& code) {
  return cv::VideoWriter::fourcc(code[0], code[1], code[2], code[3]);
}

double Seconds(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

}  // namespace

VideoEncoder::VideoEncoder(const std::string& path, int width, int height, double fps)
    : width_(width), height_(height) {
  const cv::Size size(width, height);
  for (const std::string code : {"avc1", "mp4v"}) {
    if (writer_.open(path, cv::CAP_FFMPEG, Fourcc(code), fps, size, true)) {
      fourcc_ = code;
      break;
    }
  }
  if (fourcc_.empty()) throw std::runtime_error("cannot open video writer for " + path);
  if (fourcc_ != "avc1") {
    std::fprintf(stderr, "warning: H.264 (avc1) encoding unavailable, wrote %s with %s\n",
                 path.c_str(), fourcc_.c_str());
  }
}

VideoEncoder::~VideoEncoder() { Close(); }

void VideoEncoder::Write(const cv::Mat& bgr) {
  if (bgr.cols != width_ || bgr.rows != height_ || bgr.type() != CV_8UC3) {
    throw std::runtime_error("VideoEncoder: frame is not " + std::to_string(width_) + "x" +
                             std::to_string(height_) + " BGR");
  }
  writer_.write(bgr);
  ++frames_written_;
}

void VideoEncoder::Close() { writer_.release(); }

std::function<void(int, int)> StderrFrameProgress(const std::string& label) {
  const bool terminal = isatty(STDERR_FILENO) == 1;
  auto last_tenth = std::make_shared<int>(0);
  return [label, terminal, last_tenth](int done, int total) {
    if (terminal) {
      std::fprintf(stderr, "\r%s: %d/%d frames", label.c_str(), done, total);
      if (done == total) std::fputc('\n', stderr);
      return;
    }
    // Print when `done` crosses the next tenth of the total (and at the end).
    const int tenth = static_cast<int>((10LL * done) / std::max(total, 1));
    if (tenth > *last_tenth || done == total) {
      std::fprintf(stderr, "%s: %d/%d frames\n", label.c_str(), done, total);
      *last_tenth = tenth;
    }
  };
}

PipelineTiming RenderAndEncode(int frame_count, const std::function<cv::Mat(int)>& render_frame,
                               VideoEncoder& encoder, size_t queue_capacity,
                               const std::function<void(int, int)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  BoundedQueue<cv::Mat> queue(queue_capacity);
  std::exception_ptr encode_error;
  std::thread encoding([&] {
    try {
      cv::Mat frame;
      int encoded = 0;
      while (queue.Pop(frame)) {
        encoder.Write(frame);
        ++encoded;
        if (progress) progress(encoded, frame_count);
      }
    } catch (...) {
      encode_error = std::current_exception();
      queue.Close();
    }
  });

  PipelineTiming timing;
  std::exception_ptr render_error;
  try {
    for (int i = 0; i < frame_count; ++i) {
      ThrowIfInterrupted();  // the frames so far are in a staged file that is discarded
      const auto render_start = std::chrono::steady_clock::now();
      cv::Mat frame = render_frame(i);
      timing.render_s += Seconds(std::chrono::steady_clock::now() - render_start);
      if (!queue.Push(std::move(frame))) break;
      ++timing.frames;
    }
  } catch (...) {
    render_error = std::current_exception();
    queue.Abort();  // the video is abandoned: no need to encode the queued frames
  }
  queue.Close();
  encoding.join();
  if (render_error) std::rethrow_exception(render_error);
  if (encode_error) std::rethrow_exception(encode_error);
  timing.wall_s = Seconds(std::chrono::steady_clock::now() - start);
  return timing;
}

}  // namespace stonewalk
