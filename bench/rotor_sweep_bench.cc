// Coupled rotor–damper steady state (seed 001 Sec. IV) and the 17 × 17 3/rev semi-active sweep
// (Sec. V.B): wall time of one steady-state run from rest at 360:10 and 3600:1 (same 0.1° damper
// substep), and of the whole `rths sweep scenarios/rotor_semi_active_sweep_grid.toml` computation
// (reference plus the feasible grid points; no files) on 1 and 2 threads. Real time: the sweep is
// a thread pool. Target (issue 3): the sweep under 10 s on two cores.
#include <benchmark/benchmark.h>

#include <string>

#include "rths/scenario/rotor_steady_state.h"
#include "rths/scenario/scenario.h"
#include "rths/scenario/sweep.h"

namespace {

const std::string kDir = std::string(RTHS_SOURCE_DIR) + "/scenarios/";

void BM_SteadyState(benchmark::State& state) {
  const int nr = static_cast<int>(state.range(0)), nd = static_cast<int>(state.range(1));
  auto s = rths::scenario::LoadScenario(kDir + "rotor_semi_active_sweep.toml",
                                        {"coupling.rotor_steps_per_rev=" + std::to_string(nr),
                                         "coupling.damper_substeps=" + std::to_string(nd)});
  auto b = rths::scenario::BuildRotorSteadyState(s);
  int revs = 0;
  for (auto _ : state) {
    const auto& r = b.model->Run();
    revs = r.revolutions;
    benchmark::DoNotOptimize(b.model->JXY());
  }
  state.counters["revolutions"] = revs;
  state.SetLabel(std::to_string(nr) + ":" + std::to_string(nd));
}
BENCHMARK(BM_SteadyState)->Args({360, 10})->Args({3600, 1})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Sweep17x17(benchmark::State& state) {
  const auto spec = rths::scenario::ReadSweep(kDir + "rotor_semi_active_sweep_grid.toml");
  rths::scenario::SweepOptions o;
  o.threads = static_cast<int>(state.range(0));
  int computed = 0;
  for (auto _ : state) {
    const auto r = rths::scenario::RunSweep(spec, o);
    computed = 0;
    for (const auto& p : r.points) computed += p.computed;
  }
  state.counters["points_computed"] = computed;
}
BENCHMARK(BM_Sweep17x17)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
