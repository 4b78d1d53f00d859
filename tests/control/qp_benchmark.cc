// Solve time of the dense QP on 2000 controller-shaped instances: median, p99 and
// max per solve (counters in µs), cold and warm started.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "control/qp.h"
#include "qp_instances.h"

namespace stonewalk {
namespace {

constexpr int kInstances = 2000;
constexpr int kRepeats = 10;

enum class Start { kCold, kWarm, kWarmSameProblem };

void SolveAll(benchmark::State& state, const std::vector<QpProblem>& problems, Start start) {
  QpSettings settings;
  settings.warm_start = start != Start::kCold;
  QpSolver plain(qp_instances::kVariables, 0, qp_instances::kInequalities, settings);
  QpSolver equalities(qp_instances::kVariables, 2, qp_instances::kInequalities, settings);
  std::vector<double> micros;
  micros.reserve(problems.size() * kRepeats);
  long iterations = 0;
  int failures = 0;
  size_t k = 0;
  for (auto _ : state) {
    const QpProblem& problem = problems[k];
    QpSolver& solver = problem.b_eq.size() > 0 ? equalities : plain;
    if (start == Start::kWarmSameProblem) solver.Solve(problem);
    const auto begin = std::chrono::steady_clock::now();
    const QpResult& result = solver.Solve(problem);
    const auto end = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(result.x.data());
    micros.push_back(std::chrono::duration<double, std::micro>(end - begin).count());
    iterations += result.iterations;
    failures += result.status != QpStatus::kOptimal;
    k = (k + 1) % problems.size();
  }
  std::sort(micros.begin(), micros.end());
  const auto quantile = [&](double q) {
    return micros[std::min(micros.size() - 1, static_cast<size_t>(q * micros.size()))];
  };
  state.counters["median_us"] = quantile(0.5);
  state.counters["p99_us"] = quantile(0.99);
  state.counters["max_us"] = micros.back();
  state.counters["mean_active_set_changes"] = static_cast<double>(iterations) / micros.size();
  state.counters["not_optimal"] = failures;
}

void BM_QpRandomInstancesCold(benchmark::State& state) {
  static const std::vector<QpProblem> problems = qp_instances::RandomInstances(kInstances, 2016);
  SolveAll(state, problems, Start::kCold);
}

void BM_QpRandomInstancesWarmFromSameProblem(benchmark::State& state) {
  static const std::vector<QpProblem> problems = qp_instances::RandomInstances(kInstances, 2016);
  SolveAll(state, problems, Start::kWarmSameProblem);
}

// 20 episodes of 100 consecutive ticks, each a 0.1 % drift of the previous one.
void BM_QpTickSequencesCold(benchmark::State& state) {
  static const std::vector<QpProblem> problems = qp_instances::TickSequences(20, 100, 17);
  SolveAll(state, problems, Start::kCold);
}

void BM_QpTickSequencesWarm(benchmark::State& state) {
  static const std::vector<QpProblem> problems = qp_instances::TickSequences(20, 100, 17);
  SolveAll(state, problems, Start::kWarm);
}

BENCHMARK(BM_QpRandomInstancesCold)->Iterations(kInstances* kRepeats);
BENCHMARK(BM_QpRandomInstancesWarmFromSameProblem)->Iterations(kInstances* kRepeats);
BENCHMARK(BM_QpTickSequencesCold)->Iterations(kInstances* kRepeats);
BENCHMARK(BM_QpTickSequencesWarm)->Iterations(kInstances* kRepeats);

}  // namespace
}  // namespace stonewalk

BENCHMARK_MAIN();
