// bmm_step_bench: one BMM Advance at the 1 ms HIL rate (seed 003: the whole sensing + control +
// inverse-model cycle must fit in 1 ms). The damper follows a 1 Hz, 10 mm sine (seed 003 Fig. 6)
// at 0.4 A, or a 0.01 m/s constant-velocity motion; with 1 and 4 internal substeps.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "rths/dampers/bmm_damper.h"

namespace {

using rths::Motion;
using rths::dampers::BmmDamper;
using rths::dampers::BmmParams;
using rths::dampers::Seed003BmmParams;

void BmmStepSine(benchmark::State& state) {
  BmmParams p = Seed003BmmParams();
  p.substeps = static_cast<int>(state.range(0));
  BmmDamper d(p);
  const double h = 1e-3, w = 2 * std::numbers::pi, x_amp = 0.01;
  long k = 0;
  Motion m{0.0, x_amp * w, 0.0};
  for (auto _ : state) {
    ++k;
    const double t = k * h;
    const Motion next{x_amp * std::sin(w * t), x_amp * w * std::cos(w * t), 0.0};
    d.Advance(h, m, next, 0.4);
    m = next;
    benchmark::DoNotOptimize(d.force());
  }
  state.counters["newton_per_step"] =
      benchmark::Counter(static_cast<double>(d.newton_iterations()) / static_cast<double>(k));
  state.counters["newton_failures"] = static_cast<double>(d.newton_failures());
}
BENCHMARK(BmmStepSine)->Arg(1)->Arg(4)->Unit(benchmark::kMicrosecond);

void BmmStepConstantVelocity(benchmark::State& state) {
  BmmDamper d(Seed003BmmParams());
  const double h = 1e-3, v = 0.01;
  long k = 0;
  Motion m{};
  for (auto _ : state) {
    ++k;
    // A triangle of ±10 mm at 0.01 m/s (period 4 s).
    const double ph = std::fmod(k * h * 0.25, 1.0);
    const double x = ph < 0.25 ? 0.04 * ph : ph < 0.75 ? 0.01 * (2 - 4 * ph) : 0.01 * (4 * ph - 4);
    const Motion next{x, v, 0.0};
    d.Advance(h, m, next, 0.4);
    m = next;
    benchmark::DoNotOptimize(d.force());
  }
}
BENCHMARK(BmmStepConstantVelocity)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
