// Tests of the characterization parts (hybrid/prescribed_motion.h): the prescribed motions
// against their analytic derivatives (central differences), and the one loop with them and a
// linear viscous damper against the closed forms F = c v and W = π c ω X² per cycle.
#include "rths/hybrid/prescribed_motion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "rths/core/testing/limit_malloc.h"
#include "rths/dampers/linear_viscous.h"
#include "rths/hybrid/hybrid_test.h"

namespace rths::hybrid {
namespace prescribed_motion_test {

constexpr double kPi = std::numbers::pi;

MotionProfile Sine(double f, double X, int ramp) {
  MotionProfile p;
  p.shape = MotionProfile::Shape::kSine;
  p.frequency_hz = f;
  p.amplitude_m = X;
  p.ramp_cycles = ramp;
  return p;
}

// v and a are the derivatives of x and v: central differences agree to O(h²), inside the ramp
// and after it.
TEST(PrescribedMotion, SineVelocityAndAccelerationAreTheDerivatives) {
  const MotionProfile p = Sine(3.5, 0.02, 2);
  const double h = 1e-5, w = 2 * kPi * 3.5;
  for (double t : {0.013, 0.2, 0.41, 0.57, 0.6, 0.9, 1.7}) {
    const Motion m = p.At(t), lo = p.At(t - h), hi = p.At(t + h);
    EXPECT_NEAR(m.v, (hi.x - lo.x) / (2 * h), 1e-6 * 0.02 * w) << t;
    EXPECT_NEAR(m.a, (hi.v - lo.v) / (2 * h), 1e-6 * 0.02 * w * w) << t;
  }
  // After the ramp (2 cycles = 0.571 s): x = X sin ω t exactly.
  EXPECT_DOUBLE_EQ(p.At(1.0).x, 0.02 * std::sin(w * 1.0));
  EXPECT_DOUBLE_EQ(p.At(1.0).a, -0.02 * w * w * std::sin(w * 1.0));
  EXPECT_EQ(p.At(0.0).x, 0.0);
  EXPECT_EQ(p.At(0.0).v, 0.0);  // the taper starts from rest: no velocity spike
}

// Triangular: 0 → X over T/4, → −X at 3T/4, → 0 at T, at the constant speed 4 X f.
TEST(PrescribedMotion, TriangularReachesTheAmplitudeAtConstantSpeed) {
  MotionProfile p;
  p.shape = MotionProfile::Shape::kTriangular;
  p.frequency_hz = 0.25;  // 0.01 m/s over a 10 mm amplitude: T = 4X/v = 4 s
  p.amplitude_m = 0.01;
  EXPECT_NEAR(p.At(1.0).x, 0.01, 1e-15);
  EXPECT_NEAR(p.At(3.0).x, -0.01, 1e-15);
  EXPECT_NEAR(p.At(4.0).x, 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(p.At(0.5).v, 0.01);
  EXPECT_DOUBLE_EQ(p.At(2.0).v, -0.01);
  EXPECT_DOUBLE_EQ(p.At(3.5).v, 0.01);
  EXPECT_NEAR(p.At(2.5).x - p.At(2.0).x, -0.005, 1e-15);
}

TEST(PrescribedMotion, RecordIsInterpolatedLinearly) {
  MotionProfile p;
  p.shape = MotionProfile::Shape::kRecord;
  p.record_t_s = {0.0, 0.1, 0.3};
  p.record_x_m = {0.0, 0.002, -0.002};
  EXPECT_NEAR(p.At(0.05).x, 0.001, 1e-15);
  EXPECT_NEAR(p.At(0.05).v, 0.02, 1e-12);
  EXPECT_NEAR(p.At(0.2).x, 0.0, 1e-15);
  EXPECT_NEAR(p.At(0.2).v, -0.02, 1e-12);
  p.record_x_m.pop_back();
  EXPECT_THROW(PrescribedMotion(p, TimeBase(100.0)), std::invalid_argument);
}

struct CharRun {
  std::unique_ptr<HybridTest> test;
  double c, f, X;
};

// The loop with the characterization's parts: direct coupling, unit scale, no failsafe limit.
CharRun MakeRun(double rate, double c, double f, double X, int ramp, int cycles, double command) {
  TestParts p;
  p.time = TimeBase(rate);
  p.steps = p.time.StepsIn((ramp + cycles) / f);
  p.substructure = std::make_unique<PrescribedMotion>(Sine(f, X, ramp), p.time);
  dampers::LinearViscousParams lp;
  lp.c = c;
  p.damper = std::make_unique<dampers::LinearViscous>(lp);
  p.semi_active = std::make_unique<HeldCurrent>(command);
  p.scaling = {1.0, 1.0};
  p.safe_ramp_s = 0.0;
  p.channels = CharacterizationChannels();
  return {std::make_unique<HybridTest>(std::move(p)), c, f, X};
}

// F = c v at every sample (the fed-back force leaves the motion unchanged), and the energy per
// cycle of the last period is π c ω X².
TEST(PrescribedMotion, LinearViscousDamperGivesCvAndPiCOmegaXSquaredPerCycle) {
  // 4 Hz at 2000 Hz: the last period is 500 whole steps, where the trapezoid rule on the
  // periodic power is exact to rounding.
  CharRun r = MakeRun(2000.0, 3.0e4, 4.0, 0.45 / (2 * kPi * 4.0), 1, 3, 0.7);
  ASSERT_EQ(r.test->Run().reason, "completed");
  const Recording& rec = r.test->recording();
  auto t = rec.data(rec.Find("t")), x = rec.data(rec.Find("xm")), v = rec.data(rec.Find("vm"));
  auto fd = rec.data(rec.Find("fd")), fm = rec.data(rec.Find("fm")), i = rec.data(rec.Find("i_cmd"));
  const MotionProfile prof = Sine(r.f, r.X, 1);
  ASSERT_EQ(rec.size(), static_cast<std::size_t>(r.test->parts().steps + 1));
  for (std::size_t k = 1; k < rec.size(); ++k) {
    ASSERT_EQ(x[k], prof.At(t[k]).x) << k;
    ASSERT_EQ(v[k], prof.At(t[k]).v) << k;
    // The specimen's last substep ends on the sample's motion up to the interpolation's rounding.
    ASSERT_NEAR(fd[k], r.c * v[k], 1e-12 * r.c * 0.45) << k;
    ASSERT_EQ(fm[k], fd[k]) << k;
    ASSERT_EQ(i[k], 0.7) << k;
  }
  const double T = 1.0 / r.f, t_end = t.back(), w = 2 * kPi * r.f;
  double work = 0.0;
  for (std::size_t k = 1; k < rec.size(); ++k)
    if (t[k - 1] >= t_end - T - 1e-12) work += 0.5 * (fd[k - 1] * v[k - 1] + fd[k] * v[k]) * (t[k] - t[k - 1]);
  const double exact = kPi * r.c * w * r.X * r.X;
  EXPECT_NEAR(work, exact, 1e-9 * exact);
}

TEST(PrescribedMotion, StepAllocatesNothing) {
  CharRun r = MakeRun(1000.0, 1e3, 1.0, 0.01, 1, 2, 0.0);
  for (int k = 0; k < 10; ++k) r.test->Step();
  rths::testing::AllocationCounter counter;
  for (int k = 0; k < 500; ++k) ASSERT_TRUE(r.test->Step());
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace prescribed_motion_test
}  // namespace rths::hybrid
