// rths identification: a BMM parameter set calibrated to the seed-003 Fig. 9 force level.
//
// The BMM with the seed's documented parameters (dampers/bmm_damper.h, Seed003BmmParams) gives
// 63.4 N mean |F| (78.6 N outward) at 0.4 A under the 0.01 m/s triangular motion where the seed's
// Fig. 9 shows about 500 N: its identified yield stress τ1 (622 Pa at 0.4 A) is ~20× below a
// working MR fluid's (docs/dampers.md, "BMM: the 500 N check"). That documented set stays the
// validation figure. For the HIL emulation a specimen of the seed's force level is needed, so
// this module identifies the one current-dependent parameter of the seed (τ1(I), Fig. 4) from the
// one published operating point:
//
//   τ1(I) = s · τ1,doc(I)      (the identified cubic's shape kept, its scale s free)
//   find s with  F_steady(s) = F_target   (500 N at 0.4 A, 0.01 m/s, 10 mm, 45 °C)
//
// F_steady is the simulated steady force of the scenario layer's characterization run
// (scenario/characterization.h, damper.steady_force_N): the damper is driven at 1 ms through
// `cycles` periods of the triangular motion x = X tri(t/T) (0 → X → −X → 0, |v| = 4 X f) and
// F_steady is the mean |F| over the samples of each constant-velocity segment after its first
// `settle_fraction`. Every other parameter is the documented one. F_steady is increasing in s
// (more yield stress, more pressure drop at the same flow), so s is bracketed by a geometric
// search and refined by the Illinois variant of regula falsi (superlinear, never leaves the
// bracket). The 500 N of the calibrated set is then true by construction; it validates nothing.
//
// Configure/analysis time only (allocates).
#pragma once

#include <utility>
#include <vector>

#include "rths/dampers/bmm_damper.h"

namespace rths::identification {

// The seed-003 Fig. 9 operating point (the bmm_characterization scenario's defaults).
struct Fig9OperatingPoint {
  double current_A = 0.4;
  double velocity_m_s = 0.01;
  double amplitude_m = 0.010;
  double rate_hz = 1000.0;
  int cycles = 2;
  double settle_fraction = 0.5;
  double target_force_N = 500.0;  // seed 003 Fig. 9, "about 500 N"
};

struct TriangularSteadyForce {
  double mean_abs_N = 0.0;  // mean |F| over the constant-velocity samples (damper.steady_force_N)
  double up_N = 0.0;        // mean F over the v > 0 samples (outward stroke)
  double down_N = 0.0;      // mean −F over the v < 0 samples
  long samples = 0;
  bool healthy = true;      // the damper stayed finite, no Newton failures
};

// Drives a BmmDamper with p through the triangular motion of op at op.current_A.
TriangularSteadyForce SimulateTriangularSteadyForce(const dampers::BmmParams& p, const Fig9OperatingPoint& op);

// p with its τ1 cubic multiplied by s.
dampers::BmmParams ScaleYieldStress(const dampers::BmmParams& p, double s);

struct YieldScaleCalibrationOptions {
  double initial_scale = 1.0;
  double max_scale = 200.0;      // give up bracketing above this (τ1(1 A) = 412 kPa)
  int max_evaluations = 40;
  double force_tolerance_N = 0.01;
};

struct YieldScaleCalibration {
  double scale = 0.0;
  TriangularSteadyForce force;   // at scale
  bool converged = false;        // |F − F_target| <= tolerance within the budget
  bool bracketed = false;        // F_target was reached inside [initial_scale, max_scale]
  int evaluations = 0;
  std::vector<std::pair<double, double>> history;  // (s, F_steady) in evaluation order
  dampers::BmmParams params;     // base with the τ1 cubic scaled by `scale`
};

// Finds s with SimulateTriangularSteadyForce(ScaleYieldStress(base, s), op).mean_abs_N =
// op.target_force_N. Throws ConfigError for a bad option or operating point.
YieldScaleCalibration CalibrateYieldStressScale(const dampers::BmmParams& base, const Fig9OperatingPoint& op,
                                                const YieldScaleCalibrationOptions& o = {});

}  // namespace rths::identification
