#include "render/video_writer.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <exception>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

namespace stonewalk {
namespace {

// H.264 at constant quality; preset, crf and threads chosen by measuring speed, file size
// and SSIM against the rendered frames (docs/performance.md, the video).
constexpr const char* kX264Preset = "veryfast";
constexpr double kX264Crf = 19.0;
constexpr int kX264Threads = 1;
// The MPEG-4 Part 2 fallback's fixed quantiser (1 best to 31 worst).
constexpr int kMpeg4Quantiser = 3;

std::string LibavError(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof(text));
  return text;
}

// libx264 prints its statistics at the info level for every file: keep warnings and errors.
void LimitLibavLogging() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (av_log_get_level() > AV_LOG_WARNING) av_log_set_level(AV_LOG_WARNING);
  });
}

}  // namespace

void VideoEncoder::LibavDeleter::operator()(AVFormatContext* format) const {
  if (format->pb != nullptr && (format->oformat->flags & AVFMT_NOFILE) == 0) {
    avio_closep(&format->pb);
  }
  avformat_free_context(format);
}

void VideoEncoder::LibavDeleter::operator()(AVCodecContext* codec) const {
  avcodec_free_context(&codec);
}

void VideoEncoder::LibavDeleter::operator()(AVFrame* frame) const { av_frame_free(&frame); }

void VideoEncoder::LibavDeleter::operator()(AVPacket* packet) const { av_packet_free(&packet); }

void VideoEncoder::LibavDeleter::operator()(SwsContext* scaler) const { sws_freeContext(scaler); }

VideoEncoder::VideoEncoder(const std::string& path, int width, int height, double fps)
    : path_(path), width_(width), height_(height) {
  if (width <= 0 || height <= 0 || !(fps > 0.0)) {
    throw std::runtime_error("VideoEncoder: invalid format " + std::to_string(width) + "x" +
                             std::to_string(height) + " at " + std::to_string(fps) + " fps for " +
                             path);
  }
  LimitLibavLogging();
  OpenContainer();
  OpenCodec(fps);
  AddStream();
  AllocateFrames();
  WriteHeader();
  open_ = true;
}

VideoEncoder::~VideoEncoder() {
  try {
    Close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "warning: %s\n", e.what());
  }
}

void VideoEncoder::Check(int result, const char* call) const {
  if (result >= 0) return;
  throw std::runtime_error(std::string("VideoEncoder: ") + call + " failed for " + path_ + ": " +
                           LibavError(result));
}

void VideoEncoder::OpenContainer() {
  AVFormatContext* format = nullptr;
  Check(avformat_alloc_output_context2(&format, nullptr, "mp4", path_.c_str()),
        "avformat_alloc_output_context2");
  format_.reset(format);
}

void VideoEncoder::OpenCodec(double fps) {
  const int h264 = TryOpenCodec("libx264", fps);
  if (h264 >= 0) {
    fourcc_ = "avc1";
    return;
  }
  Check(TryOpenCodec("mpeg4", fps), "avcodec_open2 (libx264 and mpeg4)");
  fourcc_ = "mp4v";
  std::fprintf(stderr,
               "warning: H.264 (libx264) cannot be used (%s), writing %s with MPEG-4 Part 2 (%s)\n",
               LibavError(h264).c_str(), path_.c_str(), fourcc_.c_str());
}

// Returns avcodec_open2's result, or AVERROR_ENCODER_NOT_FOUND; codec_ is set on success.
int VideoEncoder::TryOpenCodec(const char* name, double fps) {
  const AVCodec* codec = avcodec_find_encoder_by_name(name);
  if (codec == nullptr) return AVERROR_ENCODER_NOT_FOUND;
  codec_.reset(avcodec_alloc_context3(codec));
  if (!codec_) Check(AVERROR(ENOMEM), "avcodec_alloc_context3");
  const AVRational rate = av_d2q(fps, 100000);
  codec_->width = width_;
  codec_->height = height_;
  codec_->pix_fmt = AV_PIX_FMT_YUV420P;
  codec_->framerate = rate;
  codec_->time_base = av_inv_q(rate);
  // What sws_scale produces from RGB by default: BT.601 coefficients, limited range.
  codec_->colorspace = AVCOL_SPC_SMPTE170M;
  codec_->color_range = AVCOL_RANGE_MPEG;
  if ((format_->oformat->flags & AVFMT_GLOBALHEADER) != 0) {
    codec_->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  }
  ConfigureCodec();
  const int result = avcodec_open2(codec_.get(), codec, nullptr);
  if (result < 0) codec_.reset();
  return result;
}

// Constant quality: x264's crf at the chosen preset, or the fallback's fixed quantiser.
void VideoEncoder::ConfigureCodec() {
  if (codec_->codec_id == AV_CODEC_ID_H264) {
    Check(av_opt_set(codec_->priv_data, "preset", kX264Preset, 0), "av_opt_set(preset)");
    Check(av_opt_set_double(codec_->priv_data, "crf", kX264Crf, 0), "av_opt_set(crf)");
    codec_->thread_count = kX264Threads;
    return;
  }
  codec_->flags |= AV_CODEC_FLAG_QSCALE;
  codec_->global_quality = FF_QP2LAMBDA * kMpeg4Quantiser;
}

void VideoEncoder::AddStream() {
  stream_ = avformat_new_stream(format_.get(), nullptr);
  if (stream_ == nullptr) Check(AVERROR(ENOMEM), "avformat_new_stream");
  stream_->time_base = codec_->time_base;
  stream_->avg_frame_rate = codec_->framerate;
  Check(avcodec_parameters_from_context(stream_->codecpar, codec_.get()),
        "avcodec_parameters_from_context");
}

void VideoEncoder::AllocateFrames() {
  frame_.reset(av_frame_alloc());
  if (!frame_) Check(AVERROR(ENOMEM), "av_frame_alloc");
  frame_->format = codec_->pix_fmt;
  frame_->width = width_;
  frame_->height = height_;
  Check(av_frame_get_buffer(frame_.get(), 0), "av_frame_get_buffer");
  packet_.reset(av_packet_alloc());
  if (!packet_) Check(AVERROR(ENOMEM), "av_packet_alloc");
  scaler_.reset(sws_getContext(width_, height_, AV_PIX_FMT_BGR24, width_, height_, codec_->pix_fmt,
                               SWS_BICUBIC, nullptr, nullptr, nullptr));
  if (!scaler_) Check(AVERROR(EINVAL), "sws_getContext");
}

// Opens the file and writes the header; faststart puts the index first for streaming.
void VideoEncoder::WriteHeader() {
  Check(avio_open(&format_->pb, path_.c_str(), AVIO_FLAG_WRITE), "avio_open");
  AVDictionary* options = nullptr;
  Check(av_dict_set(&options, "movflags", "+faststart", 0), "av_dict_set(movflags)");
  const int result = avformat_write_header(format_.get(), &options);
  av_dict_free(&options);
  Check(result, "avformat_write_header");
}

void VideoEncoder::Write(const cv::Mat& bgr) {
  if (bgr.cols != width_ || bgr.rows != height_ || bgr.type() != CV_8UC3) {
    throw std::runtime_error("VideoEncoder: frame is not " + std::to_string(width_) + "x" +
                             std::to_string(height_) + " BGR");
  }
  if (!open_) throw std::runtime_error("VideoEncoder: " + path_ + " is already closed");
  // The encoder may still hold the previous frame's buffer; then this gives a new one.
  Check(av_frame_make_writable(frame_.get()), "av_frame_make_writable");
  const uint8_t* const planes[] = {bgr.data};
  const int strides[] = {static_cast<int>(bgr.step[0])};
  Check(sws_scale(scaler_.get(), planes, strides, 0, height_, frame_->data, frame_->linesize),
        "sws_scale");
  frame_->pts = frames_written_;
  Encode(frame_.get());
  ++frames_written_;
}

void VideoEncoder::Encode(const AVFrame* frame) {
  Check(avcodec_send_frame(codec_.get(), frame), "avcodec_send_frame");
  while (true) {
    const int received = avcodec_receive_packet(codec_.get(), packet_.get());
    if (received == AVERROR(EAGAIN) || received == AVERROR_EOF) return;
    Check(received, "avcodec_receive_packet");
    packet_->duration = 1;  // one frame, in the codec's time base
    av_packet_rescale_ts(packet_.get(), codec_->time_base, stream_->time_base);
    packet_->stream_index = stream_->index;
    Check(av_interleaved_write_frame(format_.get(), packet_.get()), "av_interleaved_write_frame");
  }
}

void VideoEncoder::Close() {
  if (!open_) return;
  open_ = false;  // a failure below leaves the file unfinished; it is not retried
  Encode(nullptr);
  Check(av_write_trailer(format_.get()), "av_write_trailer");
  Check(avio_closep(&format_->pb), "avio_closep");
  Release();
}

void VideoEncoder::Release() {
  scaler_.reset();
  packet_.reset();
  frame_.reset();
  codec_.reset();
  stream_ = nullptr;
  format_.reset();
}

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
