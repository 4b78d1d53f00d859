// One full control tick of the CLF-ECBF-QP controller (adapter, constrained dynamics,
// outputs, QP assembly and solve) on the real model over a recorded state sequence: the
// standing / weight-shift / foot-lift motion of the closed-loop test (5000 ticks, both
// domains), simulated once with real contact, then replayed tick by tick (qpos, qvel,
// ctrl restored and mj_forward run outside the timed region).
// Reports the median and 99th percentile of the tick time and the heap allocations per
// tick, counted by the project's counting allocator (core/allocation_counter.h).
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "core/allocation_counter.h"
#include "sim/clf_qp_controller.h"
#include "weight_shift_loop.h"

namespace stonewalk {
namespace {

struct Sample {
  std::vector<double> qpos, qvel, ctrl;
  double time = 0.0;
  StepContext context;
};

// Simulates the weight shift and foot lift once (5 s), recording every tick's state.
std::vector<Sample> RecordSequence(testing::WeightShiftLoop* loop) {
  const mjModel* m = loop->model();
  mjData* d = loop->data();
  std::vector<Sample> samples;
  TickRecord record;
  while (d->time < 5.0 - 1e-9) {
    Sample s;
    s.qpos.assign(d->qpos, d->qpos + m->nq);
    s.qvel.assign(d->qvel, d->qvel + m->nv);
    s.ctrl.assign(d->ctrl, d->ctrl + m->nu);
    s.time = d->time;
    loop->Step(&record);
    s.context = loop->context();
    samples.push_back(s);
  }
  return samples;
}

void BM_ControlTick(benchmark::State& bench) {
  testing::WeightShiftLoop loop;
  const std::vector<Sample> samples = RecordSequence(&loop);
  const mjModel* m = loop.model();
  mjData* d = loop.data();
  ClfQpController controller(m, loop.reference(), loop.settings());
  TickRecord record;
  std::vector<double> tick_us;
  tick_us.reserve(1 << 20);
  long allocations = 0, counted_ticks = 0;
  size_t index = 0;
  for (auto _ : bench) {
    bench.PauseTiming();
    const Sample& s = samples[index];
    index = (index + 1) % samples.size();
    std::copy(s.qpos.begin(), s.qpos.end(), d->qpos);
    std::copy(s.qvel.begin(), s.qvel.end(), d->qvel);
    std::copy(s.ctrl.begin(), s.ctrl.end(), d->ctrl);
    d->time = s.time;
    mj_forward(m, d);
    if (tick_us.size() == tick_us.capacity()) tick_us.clear();
    bench.ResumeTiming();
    const long allocations_before = HeapAllocations();
    const auto t0 = std::chrono::steady_clock::now();
    controller.Tick(d, s.context, record);
    const auto t1 = std::chrono::steady_clock::now();
    const long tick_allocations = HeapAllocations() - allocations_before;
    bench.PauseTiming();
    // The first tick sizes the controller's lazily sized parts; count the steady state.
    if (counted_ticks++ > 0) allocations += tick_allocations;
    tick_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    benchmark::DoNotOptimize(record.ctrl.data());
    bench.ResumeTiming();
  }
  std::sort(tick_us.begin(), tick_us.end());
  const auto at = [&](double q) {
    const size_t k = static_cast<size_t>(std::ceil(q * static_cast<double>(tick_us.size())));
    return tick_us[std::min(tick_us.size() - 1, k == 0 ? 0 : k - 1)];
  };
  bench.counters["median_us"] = at(0.5);
  bench.counters["p99_us"] = at(0.99);
  bench.counters["max_us"] = tick_us.back();
  bench.counters["allocations_per_tick"] =
      counted_ticks > 1 ? static_cast<double>(allocations) / static_cast<double>(counted_ticks - 1)
                        : 0.0;
  bench.counters["sequence_ticks"] = static_cast<double>(samples.size());
}
BENCHMARK(BM_ControlTick)->Iterations(20000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace stonewalk

BENCHMARK_MAIN();
