// rths bench: the per-step cost of the inverse models of seed 003 (the seed's budget is 1 ms for
// the whole HIL cycle: sampling, control algorithm and inverse model).
//
// BM_InverseStep/tf_bpnn: TfBpnnInverse::Current — H(s) filter step, the primary network (3-60-1)
//   and both secondary networks (2-120-1), Eq. (18) — with the committed data/inverse/tf_bpnn.json.
// BM_InverseStep/lookup: LookupTableInverse::Current with data/inverse/lookup_table.json
//   (interpolated row and first-crossing search).
// The inputs vary every step along a recorded-looking sequence (a 1.5 Hz sine) so that branch
// prediction and the search position are not constant.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "rths/core/error.h"
#include "rths/inverse/model_file.h"

namespace {

void Run(benchmark::State& state, const char* file) {
  std::unique_ptr<rths::inverse::InverseModel> inv;
  try {
    inv = rths::inverse::LoadInverseModel(std::string(RTHS_SOURCE_DIR) + "/data/inverse/" + file, 1e-3);
  } catch (const rths::ConfigError& e) {
    state.SkipWithError(e.what());
    return;
  }
  long k = 0;
  double sink = 0;
  for (auto _ : state) {
    const double t = 1e-3 * static_cast<double>(k++ % 4000), w = 2 * 3.14159265358979 * 1.5;
    const double v = 0.057 * std::cos(w * t);
    const double fd = 12000 * v, fm = 11000 * std::cos(w * t - 0.1) * 0.057, im = 0.5 + 0.4 * std::sin(w * t);
    sink += inv->Current(fd, im, fm, v);
    benchmark::DoNotOptimize(sink);
  }
}

void BM_InverseStep_TfBpnn(benchmark::State& s) { Run(s, "tf_bpnn.json"); }
void BM_InverseStep_Lookup(benchmark::State& s) { Run(s, "lookup_table.json"); }
BENCHMARK(BM_InverseStep_TfBpnn)->Name("BM_InverseStep/tf_bpnn");
BENCHMARK(BM_InverseStep_Lookup)->Name("BM_InverseStep/lookup");

}  // namespace

BENCHMARK_MAIN();
