// Render throughput at 1280 x 720 on the fixture scene (render_fixture.h): frames per
// second of rendering alone (scene update, overlays, mjr_render, read-back, HUD) and
// of rendering plus H.264 encoding (the two-thread pipeline of video_writer.h).
// record_sample_benchmark.sh runs MuJoCo's record.cc on the same scene beside it.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "model/model.h"
#include "render/frame_renderer.h"
#include "render/replay.h"
#include "render/run_files.h"
#include "support/scratch.h"
#include "tests/render/render_fixture.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;

// The fixture run, written once (or taken from $STONEWALK_BENCH_RUN).
const RunFiles& BenchmarkRun() {
  static const RunFiles run = [] {
    const char* given = std::getenv("STONEWALK_BENCH_RUN");
    std::string dir = given ? given : "";
    if (dir.empty()) {
      dir = test::ScratchPath("render-benchmark-run").string();
      // 4 s, like the record.cc run of record_sample_benchmark.sh.
      testing::FixtureSpec spec;
      spec.duration = 4.0;
      testing::WriteFixtureRun(dir, spec);
    }
    return LoadRun(dir);
  }();
  return run;
}

// fps: frames per wall-clock second (the machine's load shows here), the renderer's
// setup (GL context, mjr_makeContext) included, as a command pays it.
void SetFrameCounters(benchmark::State& state, int frames) {
  state.counters["fps"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
  state.counters["frames"] = frames;
}

void BM_Render1280x720(benchmark::State& state) {
  const RunFiles& run = BenchmarkRun();
  SnapshotOptions options;
  options.width = 1280;
  options.height = 720;
  // One batch of frames over the whole trace per iteration, one renderer each.
  const int frames = VideoFrameCount(run.duration(), options.fps);
  std::vector<double> times;
  for (int i = 0; i < frames; ++i) times.push_back(i / options.fps);
  for (auto _ : state) {
    std::vector<cv::Mat> images = RenderSnapshots(run, times, options);
    benchmark::DoNotOptimize(images.back().data);
  }
  SetFrameCounters(state, frames * static_cast<int>(state.iterations()));
}

// The setup a batch pays once (GL context, mjr_makeContext, the chase track) and one
// frame, to subtract from the batches for the steady-state rate.
void BM_RenderSetupAndOneFrame1280x720(benchmark::State& state) {
  const RunFiles& run = BenchmarkRun();
  SnapshotOptions options;
  options.width = 1280;
  options.height = 720;
  for (auto _ : state) {
    std::vector<cv::Mat> images = RenderSnapshots(run, {0.0}, options);
    benchmark::DoNotOptimize(images.back().data);
  }
  SetFrameCounters(state, static_cast<int>(state.iterations()));
}

// The bare FrameRenderer (no overlays, no HUD) with record.cc's camera
// (mjv_defaultFreeCamera: the whole model from afar), for a like-for-like comparison
// with the sample: how many pixels are covered sets llvmpipe's cost.
void BM_RenderSampleCamera1280x720(benchmark::State& state) {
  const RunFiles& run = BenchmarkRun();
  const mjModel* m = run.model.get();
  DataPtr data = MakeData(m);
  mjvCamera camera;
  mjv_defaultFreeCamera(m, &camera);
  const int frames = VideoFrameCount(run.duration(), 30.0);
  for (auto _ : state) {
    FrameRenderer renderer(m, 1280, 720);
    for (int i = 0; i < frames; ++i) {
      std::copy_n(run.trace.qpos_row(run.trace.RowAt(run.start_time() + i / 30.0)), m->nq,
                  data->qpos);
      mj_forward(m, data.get());
      renderer.UpdateScene(data.get(), camera);
      cv::Mat image = renderer.Render();
      benchmark::DoNotOptimize(image.data);
    }
  }
  SetFrameCounters(state, frames * static_cast<int>(state.iterations()));
}

void BM_RenderEncode1280x720(benchmark::State& state) {
  const RunFiles& run = BenchmarkRun();
  const std::string path = test::ScratchPath("render-benchmark.mp4").string();
  VideoOptions options;
  options.width = 1280;
  options.height = 720;
  options.fps = 30.0;
  int frames = 0;
  for (auto _ : state) frames += RenderVideo(run, path, options).frames;
  SetFrameCounters(state, frames);
}

BENCHMARK(BM_Render1280x720)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Iterations(1);
BENCHMARK(BM_RenderSetupAndOneFrame1280x720)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Iterations(3);
BENCHMARK(BM_RenderSampleCamera1280x720)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Iterations(1);
BENCHMARK(BM_RenderEncode1280x720)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Iterations(1);

}  // namespace
}  // namespace stonewalk

BENCHMARK_MAIN();
