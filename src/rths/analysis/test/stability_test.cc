#include "rths/analysis/stability.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "rths/core/error.h"

namespace rths::analysis {
namespace stability_test {

// Simulates m x'' + c x' + k x + c_e x'(t - tau) + k_e x(t - tau) = 0 from x = 1, v = 0 (constant
// history for t <= 0) with RK4, the delayed state at half steps linearly interpolated, and
// returns max|x| over the last quarter of the run divided by max|x| over the first quarter: > 1
// when the response grows, < 1 when it decays. An independent check of the critical delay: it
// does not use the characteristic equation.
double GrowthRatio(const DelayedSdof& s, double tau, double duration) {
  const double period = 2.0 * std::numbers::pi / std::sqrt((s.k + std::abs(s.k_e)) / s.m);
  const int nd = std::max(1, static_cast<int>(std::ceil(tau / (period / 400.0))));
  const double h = tau / nd;
  const int steps = static_cast<int>(duration / h);
  std::vector<double> xs(steps + 1), vs(steps + 1);
  auto hist = [&](int i, double frac, double& x, double& v) {  // state at (i + frac) h
    if (i < 0) {
      x = 1.0;
      v = 0.0;
      return;
    }
    x = frac == 0.0 ? xs[i] : xs[i] + frac * (xs[i + 1] - xs[i]);
    v = frac == 0.0 ? vs[i] : vs[i] + frac * (vs[i + 1] - vs[i]);
  };
  auto acc = [&](double x, double v, double xd, double vd) {
    return -(s.c * v + s.k * x + s.c_e * vd + s.k_e * xd) / s.m;
  };
  xs[0] = 1.0;
  vs[0] = 0.0;
  for (int n = 0; n < steps; ++n) {
    double xd0, vd0, xdm, vdm, xd1, vd1;
    const int j = n - nd;
    hist(j, 0.0, xd0, vd0);
    if (j < 0) {
      hist(-1, 0.0, xdm, vdm);
    } else {
      hist(j, 0.5, xdm, vdm);
    }
    if (j + 1 < 0) {
      hist(-1, 0.0, xd1, vd1);
    } else {
      hist(j + 1, 0.0, xd1, vd1);
    }
    const double x = xs[n], v = vs[n];
    const double k1x = v, k1v = acc(x, v, xd0, vd0);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, k2x, xdm, vdm);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, k3x, xdm, vdm);
    const double k4x = v + h * k3v, k4v = acc(x + h * k3x, k4x, xd1, vd1);
    xs[n + 1] = x + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    vs[n + 1] = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
  const int q = steps / 4;
  double first = 0.0, last = 0.0;
  for (int n = 0; n < q; ++n) first = std::max(first, std::abs(xs[n]));
  for (int n = steps - q; n <= steps; ++n) last = std::max(last, std::abs(xs[n]));
  return last / first;
}

TEST(CriticalDelay, DelayedViscousSpecimenLikeSeed000Eq19) {
  // A 5 Hz mode with 1 % numerical damping and a delayed damper c_e (seed 000 Eq. (19)).
  const double wn = 2.0 * std::numbers::pi * 5.0;
  const DelayedSdof s{.m = 1.0, .c = 2.0 * 0.01 * wn, .k = wn * wn, .c_e = 2.0 * 0.2 * wn};
  const CriticalDelay cd = ComputeCriticalDelay(s);
  ASSERT_FALSE(cd.delay_independent);
  EXPECT_GT(cd.tau_s, 0.0);
  EXPECT_LT(cd.tau_s, 0.2);
  EXPECT_LT(GrowthRatio(s, 0.97 * cd.tau_s, 20.0), 1.0);
  EXPECT_GT(GrowthRatio(s, 1.03 * cd.tau_s, 20.0), 1.0);
  // The crossing root satisfies the characteristic equation at tau_c.
  const std::complex<double> iw(0.0, cd.omega_rad_s);
  const std::complex<double> r =
      s.m * iw * iw + s.c * iw + s.k + (s.c_e * iw + s.k_e) * std::exp(-iw * cd.tau_s);
  EXPECT_LT(std::abs(r), 1e-9 * s.k);
}

TEST(CriticalDelay, DelayedStiffSpecimen) {
  // Wallace et al. type: the specimen carries most of the stiffness.
  const double wn = 2.0 * std::numbers::pi * 2.0;
  const DelayedSdof s{.m = 1.0, .c = 2.0 * 0.05 * wn, .k = 0.3 * wn * wn, .k_e = 0.7 * wn * wn};
  const CriticalDelay cd = ComputeCriticalDelay(s);
  ASSERT_FALSE(cd.delay_independent);
  EXPECT_LT(GrowthRatio(s, 0.97 * cd.tau_s, 30.0), 1.0);
  EXPECT_GT(GrowthRatio(s, 1.03 * cd.tau_s, 30.0), 1.0);
  EXPECT_NEAR(cd.omega_rad_s, std::sqrt((s.k + s.k_e) / s.m), 0.5 * cd.omega_rad_s);
}

TEST(CriticalDelay, DelayIndependentCasesDecayAtLongDelays) {
  // Viscous specimen weaker than the numerical damping: |P| > |Q| at every frequency.
  const DelayedSdof viscous{.m = 2.0, .c = 3.0, .k = 400.0, .c_e = 2.5};
  const CriticalDelay a = ComputeCriticalDelay(viscous);
  EXPECT_TRUE(a.delay_independent);
  EXPECT_TRUE(std::isinf(a.tau_s));
  EXPECT_LT(GrowthRatio(viscous, 0.37, 30.0), 1.0);
  // Soft specimen (k_e < k) with heavy numerical damping (c^2 > 2 m k).
  const DelayedSdof soft{.m = 1.0, .c = 30.0, .k = 400.0, .k_e = 150.0};
  EXPECT_TRUE(ComputeCriticalDelay(soft).delay_independent);
  EXPECT_LT(GrowthRatio(soft, 0.5, 30.0), 1.0);
}

TEST(CriticalDelay, UnstableWithoutDelayThrows) {
  EXPECT_THAT([] { ComputeCriticalDelay({.m = 1.0, .c = -1.0, .k = 10.0}); },
              testing::ThrowsMessage<ConfigError>(testing::HasSubstr("not stable without delay")));
  EXPECT_THAT([] { ComputeCriticalDelay({.m = 0.0, .c = 1.0, .k = 10.0}); },
              testing::ThrowsMessage<ConfigError>(testing::HasSubstr("key 'm' = 0")));
}

}  // namespace stability_test
}  // namespace rths::analysis
