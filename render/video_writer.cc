#include "render/video_writer.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <memory>
#include <stdexcept>
#include <utility>

namespace stonewalk {
namespace {

int Fourcc(const std::string& code) {
  return cv::VideoWriter::fourcc(code[0], code[1], code[2], code[3]);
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

EncodingThread::EncodingThread(VideoEncoder& encoder, size_t capacity,
                               std::function<void(int)> encoded)
    : encoder_(encoder), encoded_(std::move(encoded)), queue_(capacity) {
  thread_ = std::thread([this] { Encode(); });
}

EncodingThread::~EncodingThread() {
  queue_.Abort();
  if (thread_.joinable()) thread_.join();
}

void EncodingThread::Encode() {
  try {
    cv::Mat frame;
    int count = 0;
    while (queue_.Pop(frame)) {
      encoder_.Write(frame);
      if (encoded_) encoded_(++count);
    }
  } catch (...) {
    error_ = std::current_exception();
    queue_.Close();
  }
}

void EncodingThread::Push(cv::Mat frame) {
  // A closed queue refuses the frame: the encoder failed, and Finish says why.
  if (!queue_.Push(std::move(frame))) Finish();
}

void EncodingThread::Finish() {
  queue_.Close();
  if (thread_.joinable()) thread_.join();
  if (error_) std::rethrow_exception(error_);
}

}  // namespace stonewalk
