// Issue 4 item 4: the BMM's parameters recovered from noisy emulated force records by the
// Eq. (15) RMSE fit (identification/force_fit.h), as seed 003 identifies F_f, F_c and the
// current-dependent parameters from its sweep tests.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "rths/core/random.h"
#include "rths/dampers/bmm_damper.h"
#include "rths/identification/force_fit.h"

namespace rths::identification {
namespace {

ForceRecord Sine(const std::string& name, double f_hz, double amp, double current, double seconds) {
  ForceRecord r;
  r.name = name;
  r.dt = 1e-3;
  const double w = 2 * std::numbers::pi * f_hz;
  const int n = static_cast<int>(std::lround(seconds / r.dt)) + 1;
  for (int i = 0; i < n; ++i) {
    r.x.push_back(amp * std::sin(w * i * r.dt));
    r.v.push_back(amp * w * std::cos(w * i * r.dt));
    r.command.push_back(current);
  }
  r.force.assign(n, 0.0);
  return r;
}

dampers::BmmParams With(const std::vector<double>& t) {
  dampers::BmmParams p = dampers::Seed003BmmParams();
  p.friction_force = t[0];
  p.correction_force = t[1];
  p.viscosity = t[2];
  for (double& a : p.yield_stress_cubic) a *= t[3];
  return p;
}

TEST(BmmIdentification, RecoversFrictionCorrectionViscosityAndYieldFromNoisyRecords) {
  const dampers::BmmParams truth = dampers::Seed003BmmParams();
  std::vector<ForceRecord> recs = {Sine("1 Hz 10 mm 0.2 A", 1.0, 0.01, 0.2, 1.0),
                                   Sine("3 Hz 10 mm 0.8 A", 3.0, 0.01, 0.8, 1.0)};
  NormalSource noise(11);
  for (ForceRecord& r : recs) {
    dampers::BmmDamper d(truth);
    r.force = SimulateForce(d, r);
    for (double& f : r.force) f += 3.0 * noise.Next();  // 3 N load-cell noise
  }
  const std::vector<double> t0 = {truth.friction_force, truth.correction_force, truth.viscosity, 1.0};
  // Seed 003 bounds for F_f [0, 150] N, F_c [-50, 50] N, μ1 [0, 30] cP (here from 1 cP); the
  // τ1 cubic scaled by [0.2, 5].
  const std::vector<FitParameter> ps = {{"F_f", 0.0, 150.0, false},
                                        {"F_c", -50.0, 50.0, false},
                                        {"mu1", 1e-3, 30e-3, true},
                                        {"tau1_scale", 0.2, 5.0, true}};
  ForceFitOptions o;
  o.global_evaluations = 160;
  o.local_evaluations = 160;
  o.seed = 5;
  const ForceFitResult r = FitDamperToRecords(
      [](const std::vector<double>& t) { return std::make_unique<dampers::BmmDamper>(With(t)); }, recs, ps, o);
  std::printf("BMM fit RMSE %.3f N (noise 3 N) in %d evaluations:", r.rmse, r.evaluations);
  for (std::size_t k = 0; k < ps.size(); ++k)
    std::printf(" %s %.4g (true %.4g)", ps[k].name.c_str(), r.params[k], t0[k]);
  std::printf("\n");
  EXPECT_LT(r.rmse, 3.3);
  EXPECT_NEAR(r.params[0], t0[0], 0.01 * t0[0]);  // F_f within 1 %
  EXPECT_NEAR(r.params[1], t0[1], 1.0);           // F_c within 1 N
  EXPECT_NEAR(r.params[2] / t0[2], 1.0, 0.05);    // μ1 within 5 %
  EXPECT_NEAR(r.params[3], 1.0, 0.05);            // τ1 within 5 %
}

}  // namespace
}  // namespace rths::identification
