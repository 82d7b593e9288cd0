#include "rths/analysis/delay.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "rths/analysis/test/test_signals.h"
#include "rths/core/error.h"

namespace rths::analysis {
namespace delay_test {

using test::MultiSine;
using test::Sine;

constexpr double kDt = 1.0 / 1024.0;

TEST(EstimateDelay, SineDelayedByAFractionOfASample) {
  // 12.3 ms = 12.595 samples at 1024 Hz: the sample-resolution answer alone would be off by
  // 0.4 ms; the parabolic refinement must bring it within 0.2 ms (in fact much closer).
  for (double f : {0.7, 2.0, 5.0, 10.0}) {
    const std::vector<double> xt = Sine(10 * 1024, kDt, f, 0.01);
    const std::vector<double> xm = Sine(10 * 1024, kDt, f, 0.01, 0.0123);
    const DelayEstimate d = EstimateDelay(xt, xm, kDt, 0.0, 0.05);
    EXPECT_NEAR(d.lag_s * 1e3, 12.3, 0.2) << "f = " << f;
    EXPECT_NEAR(d.lag_s * 1e3, 12.3, 0.02) << "f = " << f;
    EXPECT_EQ(d.lag_samples, 13);
    EXPECT_FALSE(d.at_bound);
    EXPECT_GT(d.correlation, 0.99);
  }
}

TEST(EstimateDelay, WholeSampleDelayIsRecoveredExactly) {
  // xm[n] = 0.8 xt[n - 20] where both exist: rho(20) = 1 by Cauchy-Schwarz.
  const std::vector<double> xt = MultiSine(8192, kDt);
  const std::vector<double> xm = MultiSine(8192, kDt, 20 * kDt);
  std::vector<double> xm_scaled(xm);
  for (double& v : xm_scaled) v *= 0.8;
  const DelayEstimate d = EstimateDelay(xt, xm_scaled, kDt, 0.0, 0.05);
  EXPECT_EQ(d.lag_samples, 20);
  EXPECT_NEAR(d.correlation, 1.0, 1e-12);
  EXPECT_NEAR(d.lag_s / kDt, 20.0, 0.01);
}

TEST(EstimateDelay, BroadbandSignalWithNoise) {
  const std::vector<double> xt = MultiSine(20 * 1024, kDt);
  std::vector<double> xm = MultiSine(20 * 1024, kDt, 0.0123);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);  // about 5 % of the signal RMS
  for (double& v : xm) v += noise(rng);
  const DelayEstimate d = EstimateDelay(xt, xm, kDt, 0.0, 0.05);
  EXPECT_NEAR(d.lag_s * 1e3, 12.3, 0.2);
}

TEST(EstimateDelay, LeadIsFoundWithASymmetricRangeAndFlaggedAtTheBoundOtherwise) {
  const std::vector<double> xt = Sine(8192, kDt, 3.0, 1.0);
  const std::vector<double> xm = Sine(8192, kDt, 3.0, 1.0, -0.0071);  // leads by 7.1 ms
  const DelayEstimate sym = EstimateDelay(xt, xm, kDt, -0.05, 0.05);
  EXPECT_NEAR(sym.lag_s * 1e3, -7.1, 0.05);
  EXPECT_FALSE(sym.at_bound);
  const DelayEstimate one_sided = EstimateDelay(xt, xm, kDt, 0.0, 0.05);
  EXPECT_TRUE(one_sided.at_bound);
  EXPECT_EQ(one_sided.lag_samples, 0);
  // A delay beyond the range is reported at the upper bound, flagged.
  const std::vector<double> slow = Sine(8192, kDt, 1.0, 1.0);
  const std::vector<double> late = Sine(8192, kDt, 1.0, 1.0, 0.080);
  const DelayEstimate beyond = EstimateDelay(slow, late, kDt, 0.0, 0.05);
  EXPECT_TRUE(beyond.at_bound);
  EXPECT_EQ(beyond.lag_samples, 51);  // floor(0.05 * 1024)
}

TEST(EstimateDelay, BadInputsThrow) {
  const std::vector<double> a = Sine(100, kDt, 3.0, 1.0), b(99, 0.0), zero(100, 0.0);
  EXPECT_THAT([&] { EstimateDelay(a, b, kDt, 0.0, 0.05); },
              testing::ThrowsMessage<ConfigError>(testing::HasSubstr("key 'measured'")));
  EXPECT_THAT([&] { EstimateDelay(a, a, kDt, 0.05, 0.0); },
              testing::ThrowsMessage<ConfigError>(testing::HasSubstr("lag range")));
  EXPECT_THAT([&] { EstimateDelay(a, a, kDt, 0.0, 1.0); },
              testing::ThrowsMessage<ConfigError>(testing::HasSubstr("overlapping")));
  EXPECT_THAT([&] { EstimateDelay(zero, zero, kDt, 0.0, 0.05); },
              testing::ThrowsMessage<ConfigError>(testing::HasSubstr("identically zero")));
}

}  // namespace delay_test
}  // namespace rths::analysis
