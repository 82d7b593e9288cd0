// Seed 003 HIL cycle, per 1 ms step (the seed's budget is 1 ms for "sensor signal sampling,
// control algorithm calculation, inverse model calculation"): the parts built so far, each and
// together — the skyhook (accelerometer integration + Eq. 20), the fuzzy PI current loop at its
// 0.1 ms rate (10 controller samples + coil per loop step), and the half-vehicle step (Eq. 19).
// The inverse model (issue 4 item 5) is not included here.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include "rths/control/fuzzy_pi_current.h"
#include "rths/control/skyhook.h"
#include "rths/structures/rail_vehicle.h"

namespace {

constexpr double kDt = 1e-3;

double Accel(int k) { return 0.3 * std::sin(2 * M_PI * 1.7 * k * kDt); }

void BM_SkyhookUpdate(benchmark::State& state) {
  rths::control::Skyhook sky(rths::control::SkyhookParams{}, kDt);
  int k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(sky.Update(Accel(k++)));
}
BENCHMARK(BM_SkyhookUpdate);

void BM_FuzzyPiCurrentLoopStep(benchmark::State& state) {
  rths::control::CurrentLoop loop(rths::control::FuzzyPiCurrentParams{},
                                  rths::dampers::CoilParams{}, kDt);
  int k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(loop.Advance(0.5 + 0.4 * std::sin(0.01 * k++)));
  state.counters["controller_samples_per_step"] = loop.substeps();
}
BENCHMARK(BM_FuzzyPiCurrentLoopStep);

void BM_RailVehicleStep(benchmark::State& state) {
  rths::structures::RailVehicleLateral car(rths::structures::Seed003RailVehicle(), kDt);
  int k = 0;
  for (auto _ : state) {
    const double y = 0.004 * std::sin(0.01 * k), y1 = 0.004 * std::sin(0.01 * (k + 1));
    car.Step(y, y1, 100.0, 100.0);
    ++k;
    benchmark::DoNotOptimize(car.carbody_acceleration());
  }
}
BENCHMARK(BM_RailVehicleStep);

// Skyhook + current loop + vehicle, the desired rod force mapped to a current by a plain
// saturation (stand-in for the inverse model, which is benchmarked with it in item 5).
void BM_SkyhookCurrentLoopVehicleStep(benchmark::State& state) {
  rths::control::Skyhook sky(rths::control::SkyhookParams{}, kDt);
  rths::control::CurrentLoop loop(rths::control::FuzzyPiCurrentParams{},
                                  rths::dampers::CoilParams{}, kDt);
  rths::structures::RailVehicleLateral car(rths::structures::Seed003RailVehicle(), kDt);
  int k = 0;
  double f = 0.0;
  for (auto _ : state) {
    const double y = 0.004 * std::sin(0.01 * k), y1 = 0.004 * std::sin(0.01 * (k + 1));
    car.Step(y, y1, f, f);
    sky.Update(car.carbody_acceleration());
    const double i_cmd = std::clamp(std::abs(sky.desired_rod_force()) / 1250.0, 0.0, 1.0);
    const double i = loop.Advance(i_cmd);
    f = -1250.0 * i * (car.DamperElongationRate() > 0 ? 1.0 : -1.0);
    ++k;
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_SkyhookCurrentLoopVehicleStep);

}  // namespace

BENCHMARK_MAIN();
