// Seed 003 HIL cycle, per 1 ms step (the seed's budget is 1 ms for "sensor signal sampling,
// control algorithm calculation, inverse model calculation"): the parts built so far, each and
// together — the skyhook (accelerometer integration + Eq. 20), the fuzzy PI current loop at its
// 0.1 ms rate (10 controller samples + coil per loop step), and the half-vehicle step (Eq. 19);
// BM_ControlCycle/<model> is the whole controller-side cycle with the committed inverse models
// (data/inverse/): skyhook → inverse model → current loop (the vehicle step excluded: in the
// HIL it is the numerical substructure; BM_FullCycle/<model> includes it).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "rths/hybrid/loop_parts.h"
#include "rths/control/fuzzy_pi_current.h"
#include "rths/control/skyhook.h"
#include "rths/inverse/model_file.h"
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
const rths::hybrid::InterfaceScaling kScale{1.0, 6.0};  // the seed's ×6 (hybrid/loop_parts.h)
// The rail vehicle's conventions (hybrid/rail_substructure.h): the carbody feels −s × the rod
// force, and a desired carbody force F_d is asked of the damper as the rod force −F_d / s.
double ToVehicle(double rod_force) { return -kScale.ToModelForce(rod_force); }
double ToDamper(double carbody_force) { return kScale.ToSpecimenForce(-carbody_force); }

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
    const double i_cmd = std::clamp(std::abs(ToDamper(sky.desired_force())) / 1250.0, 0.0, 1.0);
    const double i = loop.Advance(i_cmd);
    f = ToVehicle(1250.0 * i * (car.DamperElongationRate() > 0 ? 1.0 : -1.0));
    ++k;
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_SkyhookCurrentLoopVehicleStep);

// Skyhook → inverse model (measured current and force as the HIL feeds them) → current loop,
// with or without the vehicle step.
void Cycle(benchmark::State& state, const char* file, bool vehicle) {
  auto inv = rths::inverse::LoadInverseModel(std::string(RTHS_SOURCE_DIR) + "/data/inverse/" + file, kDt);
  rths::control::Skyhook sky(rths::control::SkyhookParams{}, kDt);
  rths::control::CurrentLoop loop(rths::control::FuzzyPiCurrentParams{},
                                  rths::dampers::CoilParams{}, kDt);
  rths::structures::RailVehicleLateral car(rths::structures::Seed003RailVehicle(), kDt);
  int k = 0;
  double i = 0.0, f_meas = 0.0;
  for (auto _ : state) {
    const double y = 0.004 * std::sin(0.01 * k), y1 = 0.004 * std::sin(0.01 * (k + 1));
    double a = Accel(k);
    if (vehicle) {
      car.Step(y, y1, ToVehicle(f_meas), ToVehicle(f_meas));
      a = car.carbody_acceleration();
    }
    sky.Update(a);
    const double v = 0.05 * std::cos(0.01 * k);
    const double i_cmd = inv->Current(ToDamper(sky.desired_force()), i, f_meas, v);
    i = loop.Advance(i_cmd);
    f_meas = 400.0 * i * (v > 0 ? 1.0 : -1.0);  // a stand-in specimen reading
    ++k;
    benchmark::DoNotOptimize(i);
  }
}
void BM_ControlCycle_TfBpnn(benchmark::State& s) { Cycle(s, "tf_bpnn.json", false); }
void BM_ControlCycle_Lookup(benchmark::State& s) { Cycle(s, "lookup_table.json", false); }
void BM_FullCycle_TfBpnn(benchmark::State& s) { Cycle(s, "tf_bpnn.json", true); }
void BM_FullCycle_Lookup(benchmark::State& s) { Cycle(s, "lookup_table.json", true); }
BENCHMARK(BM_ControlCycle_TfBpnn);
BENCHMARK(BM_ControlCycle_Lookup);
BENCHMARK(BM_FullCycle_TfBpnn);
BENCHMARK(BM_FullCycle_Lookup);

}  // namespace

BENCHMARK_MAIN();
