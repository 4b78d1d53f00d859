// video.mp4 and strip.png made while the run is simulated (the run command's default):
// the simulating thread hands trace rows and touchdowns over, in chunks through a
// bounded queue, to a rendering thread that renders each video frame as soon as the
// trace covers it and the strip at the end. The values pass through the CSV number
// format first (AsWritten), so the rendering thread sees exactly what WriteRunVideo and
// WriteStrip would read back from the finished files, and writes the same bytes.
#pragma once

#include <array>
#include <atomic>
#include <exception>
#include <string>
#include <thread>

#include "render/run_files.h"
#include "render/video_writer.h"

namespace stonewalk {

class LiveRunMedia {
 public:
  // The media of run_dir, titled and formatted as run.json will record them.
  LiveRunMedia(std::string run_dir, std::string title, VideoFormat format);
  // Stops the rendering thread without finishing the files (an interrupted run).
  ~LiveRunMedia();
  LiveRunMedia(const LiveRunMedia&) = delete;
  LiveRunMedia& operator=(const LiveRunMedia&) = delete;

  // scene.xml and stones.json are written: starts the rendering thread. nq: the
  // length of each row's qpos.
  void Start(int nq);
  // One trace.csv row: t, qpos (nq values), domain, stance, h1..h4.
  void AddRow(double t, const double* qpos, const char* domain, const char* stance,
              const std::array<double, 4>& barriers);
  // One steps.csv row (step, foot, t), given before the trace row of its tick.
  void AddTouchdown(int step, const char* foot, double t);
  // The trace is complete: waits for video.mp4 and strip.png; rethrows a rendering error.
  void Finish();

 private:
  // Rows and touchdowns handed over at once (a queue item).
  struct Chunk {
    TraceSamples rows;
    std::vector<Touchdown> touchdowns;
  };

  void Render();
  void Send();

  std::string dir_;
  std::string title_;
  VideoFormat format_;
  int nq_ = 0;
  Chunk pending_;
  BoundedQueue<Chunk> queue_;
  std::atomic<bool> finishing_{false};
  std::atomic<bool> abandoned_{false};
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace stonewalk
