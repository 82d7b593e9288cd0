#include "rths/analysis/sync_subspace.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "rths/analysis/test/test_signals.h"
#include "rths/core/error.h"

namespace rths::analysis {
namespace sync_subspace_test {

using test::MultiSine;
using test::Sine;

constexpr double kDt = 1.0 / 1024.0;

TEST(SyncSubspace, AffineMapIsRecoveredExactly) {
  const std::vector<double> xd = MultiSine(5000, kDt);
  std::vector<double> xm(xd.size());
  for (std::size_t k = 0; k < xd.size(); ++k) xm[k] = 0.9 * xd[k] + 0.001;
  const SyncSubspace s = AnalyzeSyncSubspace(xd, xm, kDt);
  EXPECT_NEAR(s.slope, 0.9, 1e-12);
  EXPECT_NEAR(s.intercept, 0.001, 1e-12);
  EXPECT_NEAR(s.r_squared, 1.0, 1e-12);
  EXPECT_NEAR(s.delay.lag_s, 0.0, 1e-4);
}

TEST(SyncSubspace, DelayedSineOpensAnEllipseOfKnownSlopeAndArea) {
  // xd = A sin(wt), xm = A sin(wt - phi), phi = w tau, over 5 whole periods:
  // LS slope = cos(phi), R^2 = cos^2(phi), enclosed area = 5 pi A^2 sin(phi).
  const double f = 1.25, a = 0.02, tau = 0.015;
  const double phi = 2.0 * std::numbers::pi * f * tau;
  const std::vector<double> xd = Sine(4096, kDt, f, a);
  const std::vector<double> xm = Sine(4096, kDt, f, a, tau);
  const SyncSubspace s = AnalyzeSyncSubspace(xd, xm, kDt);
  EXPECT_NEAR(s.slope, std::cos(phi), 1e-12);
  EXPECT_NEAR(s.r_squared, std::cos(phi) * std::cos(phi), 1e-12);
  EXPECT_NEAR(s.delay.lag_s, tau, 1e-4);
  // A lead gives a negative delay.
  const SyncSubspace lead = AnalyzeSyncSubspace(xm, xd, kDt);
  EXPECT_NEAR(lead.delay.lag_s, -tau, 1e-4);
  // The area needs the closed loop: 4096 + 1 samples. The sampled path is a polygon inscribed in
  // the ellipse, short of it by the factor sinc-like (1 - (2 pi / M)^2 / 6), M = 819.2 samples
  // per cycle.
  const std::vector<double> xd_closed = Sine(4097, kDt, f, a);
  const std::vector<double> xm_closed = Sine(4097, kDt, f, a, tau);
  const double area = 5.0 * std::numbers::pi * a * a * std::sin(phi);
  const SyncSubspace closed = AnalyzeSyncSubspace(xd_closed, xm_closed, kDt);
  EXPECT_NEAR(closed.enclosed_area, area, 2e-5 * area);
  const SyncSubspace closed_lead = AnalyzeSyncSubspace(xm_closed, xd_closed, kDt);
  EXPECT_NEAR(closed_lead.enclosed_area, -area, 2e-5 * area);
}

TEST(SyncSubspace, ConstantDesiredThrows) {
  const std::vector<double> c(100, 0.3), x = Sine(100, kDt, 5.0, 1.0);
  EXPECT_THAT([&] { AnalyzeSyncSubspace(c, x, kDt); },
              testing::ThrowsMessage<ConfigError>(testing::HasSubstr("constant")));
}

}  // namespace sync_subspace_test
}  // namespace rths::analysis
