#include "rths/dampers/piecewise_linear_relief.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "rths/core/error.h"
#include "rths/core/testing/limit_malloc.h"

namespace rths::dampers {
namespace piecewise_linear_relief_test {

constexpr double kPi = 3.14159265358979323846;

TEST(PiecewiseLinearRelief, ConstantSpeedMatchesMaxwellSolutionAcrossValveOpening) {
  PiecewiseLinearReliefParams p;
  PiecewiseLinearRelief d(p);
  const double v = 0.1, k = p.fluid_stiffness, fc = p.c1 * p.critical_velocity;
  const double tau1 = p.c1 / k, tau2 = p.c2 / k;
  // Regime 0: F = c1 v (1 - e^{-t/τ1}) until F = F_c at t_c; then F = F_c + c2 (v - v_c)(1 -
  // e^{-(t-t_c)/τ2}).
  const double tc = -tau1 * std::log(1 - fc / (p.c1 * v));
  const double h = 1e-3;
  Motion m{0, v};
  double worst = 0;
  for (int j = 1; j <= 200; ++j) {
    d.Advance(h, m, m, 0);
    const double t = j * h;
    const double exact =
        t < tc ? p.c1 * v * -std::expm1(-t / tau1)
               : fc + p.c2 * (v - p.critical_velocity) * -std::expm1(-(t - tc) / tau2);
    worst = std::max(worst, std::abs(d.force() - exact));
  }
  std::printf("  valve opens at %.6f ms; worst force error %.3e N\n", 1e3 * tc, worst);
  EXPECT_LT(worst, 1e-7);
  EXPECT_EQ(d.regime(), 1);
}

TEST(PiecewiseLinearRelief, LowFrequencyFollowsStaticCharacteristicAndLagsAt3p5Hz) {
  PiecewiseLinearReliefParams p;
  PiecewiseLinearRelief d(p);
  // 0.005 Hz, 350 mm/s peak: quasi-static (the lag error at the kink is c1^2 a_max / k_f = 94 N,
  // 0.63 %).
  {
    const double w = 2 * kPi * 0.005, X = 0.35 / w, h = 1e-2;
    Motion m0{0, X * w};
    double worst = 0;
    for (int j = 1; j <= 20000; ++j) {
      const double t = j * h;
      Motion m1{X * std::sin(w * t), X * w * std::cos(w * t)};
      d.Advance(h, m0, m1, 0);
      if (j > 100) worst = std::max(worst, std::abs(d.force() - d.StaticForce(m1.v)) / 15e3);
      m0 = m1;
    }
    std::printf("  0.005 Hz: worst deviation from static curve %.3f %% of 15 kN\n", 100 * worst);
    EXPECT_LT(worst, 0.01);
    EXPECT_NEAR(d.StaticForce(0.35), 15e3, 1.0);
  }
  // 3.5 Hz, 450 mm/s (seed 000 Sec. 2.3 test 2): at the velocity reversal the force is still
  // far from zero (hysteresis after reversal), and ∮F dx equals the dashpot dissipation.
  d.Reset();
  const double w = 2 * kPi * 3.5, X = 0.45 / w;
  const int per = 4000;
  const double h = 1 / (3.5 * per);
  Motion m0{0, X * w};
  double loop = 0, f_prev = 0, diss0 = 0, e0 = 0, f_at_reversal = 0;
  for (int j = 1; j <= 3 * per; ++j) {
    const double t = j * h;
    Motion m1{X * std::sin(w * t), X * w * std::cos(w * t)};
    d.Advance(h, m0, m1, 0);
    if (j == 2 * per) {
      diss0 = d.dissipated();
      e0 = d.stored_energy();
    }
    if (j > 2 * per) loop += 0.5 * (f_prev + d.force()) * (m1.x - m0.x);
    if (j == 2 * per + per / 4) f_at_reversal = d.force();  // v = 0 crossing
    f_prev = d.force();
    m0 = m1;
  }
  const double balance = d.dissipated() - diss0 + d.stored_energy() - e0;
  std::printf("  3.5 Hz 450 mm/s: F at v = 0: %.0f N; loop %.3f J, dissipated %.3f J (%.4f %%)\n",
              f_at_reversal, loop, balance, 100 * (loop - balance) / balance);
  EXPECT_GT(std::abs(f_at_reversal), 0.3 * d.critical_force());
  EXPECT_NEAR(loop, balance, 0.005 * balance);
}

TEST(PiecewiseLinearRelief, AdvanceAllocatesNothingAndRejectsBadInput) {
  PiecewiseLinearRelief d({});
  const double w = 2 * kPi * 3.5, X = 0.45 / w, h = 1e-3;
  Motion m0{0, X * w};
  testing::AllocationCounter counter;
  for (int j = 1; j <= 600; ++j) {
    Motion m1{X * std::sin(w * j * h), X * w * std::cos(w * j * h)};
    d.Advance(h, m0, m1, 0);
    m0 = m1;
  }
  EXPECT_EQ(counter.count(), 0u);
  PiecewiseLinearReliefParams bad;
  bad.fluid_stiffness = 0;
  EXPECT_THROW(PiecewiseLinearRelief{bad}, ConfigError);
  bad = {};
  bad.c2 = NAN;
  EXPECT_THROW(PiecewiseLinearRelief{bad}, ConfigError);
}

}  // namespace piecewise_linear_relief_test
}  // namespace rths::dampers
