#include "render/live_media.h"

#include <filesystem>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <utility>

#include "core/csv.h"
#include "core/error.h"
#include "render/replay.h"
#include "render/video_stream.h"

namespace stonewalk {
namespace {

constexpr size_t kRowsPerChunk = 100;  // 0.1 s of simulation per hand-over
constexpr size_t kQueuedChunks = 256;  // the simulation may run ~25 s ahead (a few MB)

}  // namespace

LiveRunMedia::LiveRunMedia(std::string run_dir, std::string title, VideoFormat format)
    : dir_(std::move(run_dir)), title_(std::move(title)), format_(format), queue_(kQueuedChunks) {}

LiveRunMedia::~LiveRunMedia() {
  abandoned_ = true;
  queue_.Close();
  if (thread_.joinable()) thread_.join();
}

void LiveRunMedia::Start(int nq) {
  nq_ = nq;
  pending_.rows.nq = nq;
  thread_ = std::thread([this] { Render(); });
}

void LiveRunMedia::AddRow(double t, const double* qpos, const char* domain, const char* stance,
                          const std::array<double, 4>& barriers) {
  TraceSamples& rows = pending_.rows;
  rows.t.push_back(t);
  rows.qpos.insert(rows.qpos.end(), qpos, qpos + nq_);
  rows.domain.emplace_back(domain);
  rows.stance.emplace_back(stance);
  rows.barriers.push_back(barriers);
  if (rows.rows() >= kRowsPerChunk) Send();
}

void LiveRunMedia::AddTouchdown(int step, const char* foot, double t) {
  pending_.touchdowns.push_back(Touchdown{step, foot, t});
}

void LiveRunMedia::Send() {
  Chunk chunk = std::move(pending_);
  pending_ = Chunk{};
  pending_.rows.nq = nq_;
  // Refused once the rendering thread has stopped on an error; Finish rethrows it.
  queue_.Push(std::move(chunk));
}

void LiveRunMedia::Finish() {
  if (!thread_.joinable()) throw std::logic_error("LiveRunMedia::Finish before Start");
  Send();
  finishing_ = true;
  queue_.Close();
  thread_.join();
  if (error_) std::rethrow_exception(error_);
}

void LiveRunMedia::Render() {
  namespace fs = std::filesystem;
  try {
    RunFiles run = LoadRunSetup(dir_);
    run.title = title_;
    run.format = format_;
    auto video =
        std::make_unique<VideoStream>(run, (fs::path(dir_) / "video.mp4").string(), VideoOptions{});
    TraceSamples& trace = run.trace;
    Chunk chunk;
    while (!abandoned_ && queue_.Pop(chunk)) {
      // Touchdowns first: each precedes the row of its tick.
      for (Touchdown& touchdown : chunk.touchdowns) {
        touchdown.t = AsWritten(touchdown.t);
        run.touchdowns.push_back(std::move(touchdown));
      }
      const TraceSamples& rows = chunk.rows;
      for (size_t r = 0; r < rows.rows(); ++r) {
        trace.t.push_back(AsWritten(rows.t[r]));
        const double* qpos = rows.qpos_row(r);
        for (int i = 0; i < trace.nq; ++i) trace.qpos.push_back(AsWritten(qpos[i]));
        trace.domain.push_back(rows.domain[r]);
        trace.stance.push_back(rows.stance[r]);
        std::array<double, 4> barriers = rows.barriers[r];
        for (double& h : barriers) h = AsWritten(h);
        trace.barriers.push_back(barriers);
      }
      video->Advance();
    }
    if (abandoned_ || !finishing_) return;
    // As LoadRun would refuse the run's trace.csv.
    if (trace.rows() == 0)
      throw InputError((fs::path(dir_) / "trace.csv").string(), 0, "", "no rows");
    video->Finish();
    video.reset();  // its GL context goes before the strip's comes
    const StripImage strip = ComposeStrip(run);
    const std::string strip_path = (fs::path(dir_) / "strip.png").string();
    if (!cv::imwrite(strip_path, strip.image))
      throw std::runtime_error("cannot write " + strip_path);
  } catch (...) {
    error_ = std::current_exception();
    queue_.Close();
  }
}

}  // namespace stonewalk
