// MP4 video encoding with OpenCV's VideoWriter (FFMPEG backend) and a two-thread
// pipeline: the calling thread renders frames (it owns the GL context) while an
// encoding thread writes them, joined by a bounded queue so memory stays flat and
// encoding overlaps rendering. H.264 ('avc1') is tried first; if the backend refuses
// it the writer falls back to MPEG-4 Part 2 ('mp4v') and warns on stderr.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>

#include "render/run_media.h"

namespace stonewalk {

class VideoEncoder {
 public:
  // Opens `path` for width x height BGR frames at fps; throws std::runtime_error when
  // no codec can be opened.
  VideoEncoder(const std::string& path, int width, int height, double fps);
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // Appends one frame; throws std::runtime_error on a size or type mismatch.
  void Write(const cv::Mat& bgr);
  // Finishes the file (also done by the destructor).
  void Close();

  // The fourcc in use: "avc1" or the fallback "mp4v".
  const std::string& fourcc() const { return fourcc_; }
  int frames_written() const { return frames_written_; }

 private:
  cv::VideoWriter writer_;
  std::string fourcc_;
  int width_;
  int height_;
  int frames_written_ = 0;
};

// A first-in first-out queue of at most `capacity` items; Push blocks while full,
// Pop blocks while empty and returns false once the queue is closed and drained.
template <class T>
class BoundedQueue {
 public:
  explicit BoundedQueue(size_t capacity) : capacity_(capacity) {}

  // Returns false (dropping the item) when the queue was closed.
  bool Push(T item) {
    std::unique_lock<std::mutex> lock(mutex_);
    not_full_.wait(lock, [&] { return closed_ || items_.size() < capacity_; });
    if (closed_) return false;
    items_.push_back(std::move(item));
    not_empty_.notify_one();
    return true;
  }

  bool Pop(T& item) {
    std::unique_lock<std::mutex> lock(mutex_);
    not_empty_.wait(lock, [&] { return closed_ || !items_.empty(); });
    if (items_.empty()) return false;
    item = std::move(items_.front());
    items_.pop_front();
    not_full_.notify_one();
    return true;
  }

  void Close() {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
    not_empty_.notify_all();
    not_full_.notify_all();
  }

  // Closes the queue and drops what it holds, so the consumer stops at once.
  void Abort() {
    std::lock_guard<std::mutex> lock(mutex_);
    items_.clear();
    closed_ = true;
    not_empty_.notify_all();
    not_full_.notify_all();
  }

 private:
  size_t capacity_;
  std::deque<T> items_;
  bool closed_ = false;
  std::mutex mutex_;
  std::condition_variable not_empty_;
  std::condition_variable not_full_;
};

struct PipelineTiming {
  int frames = 0;
  // Wall-clock seconds of the whole pipeline, and the seconds the calling thread
  // spent inside render_frame.
  double wall_s = 0.0;
  double render_s = 0.0;
};

// Renders frames 0..frame_count-1 with render_frame (on the calling thread) and
// encodes them on a second thread through a queue of queue_capacity frames; calls
// progress(done, frame_count), when given, on the encoding thread after each encoded
// frame. Rethrows the first exception of either thread.
PipelineTiming RenderAndEncode(int frame_count, const std::function<cv::Mat(int)>& render_frame,
                               VideoEncoder& encoder, size_t queue_capacity = 8,
                               const std::function<void(int, int)>& progress = {});

}  // namespace stonewalk
