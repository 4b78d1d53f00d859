// MP4 video encoding with libavformat, libavcodec and libswscale, and a two-thread
// pipeline: the rendering thread (it owns the GL context) hands frames to an encoding
// thread through a bounded queue, so memory stays flat and encoding overlaps rendering.
// H.264 (libx264, 'avc1') is used when available; otherwise the writer falls back to
// MPEG-4 Part 2 (libavcodec's mpeg4, 'mp4v') and warns on stderr.
#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <string>
#include <thread>

#include "render/run_media.h"

struct AVCodecContext;
struct AVFormatContext;
struct AVFrame;
struct AVPacket;
struct AVStream;
struct SwsContext;

namespace stonewalk {

class VideoEncoder {
 public:
  // Opens `path` (an MP4 file) for width x height BGR frames at fps; throws
  // std::runtime_error, with libav's reason and the path, when it cannot.
  VideoEncoder(const std::string& path, int width, int height, double fps);
  // Finishes the file if Close was not called (a failure is reported on stderr).
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // Appends one frame; throws std::runtime_error on a size or type mismatch, after
  // Close, or when encoding or writing fails.
  void Write(const cv::Mat& bgr);
  // Flushes the encoder, writes the trailer and closes the file, releasing the
  // encoder's memory; later calls do nothing. Throws std::runtime_error on failure.
  void Close();

  // The fourcc in use: "avc1" or the fallback "mp4v".
  const std::string& fourcc() const { return fourcc_; }
  int frames_written() const { return frames_written_; }

 private:
  // Frees each libav object with its own function (the file's I/O closed first).
  struct LibavDeleter {
    void operator()(AVFormatContext* format) const;
    void operator()(AVCodecContext* codec) const;
    void operator()(AVFrame* frame) const;
    void operator()(AVPacket* packet) const;
    void operator()(SwsContext* scaler) const;
  };

  void OpenContainer();
  void OpenCodec(double fps);
  int TryOpenCodec(const char* name, double fps);
  void ConfigureCodec();
  void AddStream();
  void AllocateFrames();
  void WriteHeader();
  // Sends a frame (nullptr: the end of the stream) and writes the packets it yields.
  void Encode(const AVFrame* frame);
  void Check(int result, const char* call) const;
  void Release();

  std::string path_;
  int width_;
  int height_;
  std::string fourcc_;
  int frames_written_ = 0;
  bool open_ = false;
  std::unique_ptr<AVFormatContext, LibavDeleter> format_;
  std::unique_ptr<AVCodecContext, LibavDeleter> codec_;
  std::unique_ptr<AVFrame, LibavDeleter> frame_;
  std::unique_ptr<AVPacket, LibavDeleter> packet_;
  std::unique_ptr<SwsContext, LibavDeleter> scaler_;
  AVStream* stream_ = nullptr;  // owned by format_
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
  // Wall-clock seconds from the first frame's rendering to the last frame's encoding,
  // and the seconds of those spent rendering.
  double wall_s = 0.0;
  double render_s = 0.0;
};

// Encodes frames on a thread of its own, fed through a queue of at most `capacity`
// frames, so encoding overlaps the caller's rendering and memory stays flat. Calls
// encoded(count), when given, on the encoding thread after each frame.
class EncodingThread {
 public:
  EncodingThread(VideoEncoder& encoder, size_t capacity, std::function<void(int)> encoded = {});
  // Without Finish (an abandoned video): drops the queued frames and stops the thread.
  ~EncodingThread();
  EncodingThread(const EncodingThread&) = delete;
  EncodingThread& operator=(const EncodingThread&) = delete;

  // Queues a frame (blocks while the queue is full); rethrows an encoding error.
  void Push(cv::Mat frame);
  // Waits until every queued frame is encoded; rethrows an encoding error.
  void Finish();

 private:
  void Encode();

  VideoEncoder& encoder_;
  std::function<void(int)> encoded_;
  BoundedQueue<cv::Mat> queue_;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace stonewalk
