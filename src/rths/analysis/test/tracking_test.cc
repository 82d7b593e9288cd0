#include "rths/analysis/tracking.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "rths/analysis/test/test_signals.h"
#include "rths/core/error.h"

// Every expected value below is worked out by hand from the definitions of F4_evaluation.m
// (tracking.h), not from the implementation.

namespace rths::analysis {
namespace tracking_test {

using test::MultiSine;
using test::Sine;

constexpr double kDt = 1.0 / 1024.0;

std::vector<double> Scaled(const std::vector<double>& x, double s) {
  std::vector<double> y(x);
  for (double& v : y) v *= s;
  return y;
}

// x repeated `times` times.
std::vector<double> Repeat(const std::vector<double>& x, int times) {
  std::vector<double> y;
  for (int i = 0; i < times; ++i) y.insert(y.end(), x.begin(), x.end());
  return y;
}

TEST(MatlabStatistics, SampleStdAndPearsonByHand) {
  // [1 2 3 4]: mean 2.5, squared deviations 2.25 + 0.25 + 0.25 + 2.25 = 5, std = sqrt(5/3).
  const std::vector<double> x = {1, 2, 3, 4};
  EXPECT_NEAR(SampleStd(x), std::sqrt(5.0 / 3.0), 1e-15);
  // [1 2 3] and [1 3 2]: deviations [-1 0 1], [-1 1 0]: 1 / sqrt(2 * 2) = 0.5.
  const std::vector<double> a = {1, 2, 3}, b = {1, 3, 2};
  EXPECT_NEAR(PearsonCorrelation(a, b), 0.5, 1e-15);
  // Pearson removes the mean and the scale: corr(x, 3 - 2x) = -1.
  const std::vector<double> y = {1, -1, -3, -5};
  EXPECT_NEAR(PearsonCorrelation(x, y), -1.0, 1e-15);
  const std::vector<double> flat = {2, 2, 2, 2};
  EXPECT_THAT([&] { PearsonCorrelation(x, flat); },
              testing::ThrowsMessage<ConfigError>(testing::HasSubstr("key 'y'")));
}

TEST(InterfaceTracking, J1IsTheSampleLagOfTheBestPearsonCorrelation) {
  // xm[n] = xt[n - 29] (Lehigh's alpha = 29 samples): at lag 29 the overlaps coincide, corr = 1.
  const std::vector<double> xt = MultiSine(4096, kDt);
  const std::vector<double> xm = MultiSine(4096, kDt, 29 * kDt);
  const InterfaceTracking t = ComputeInterfaceTracking(xt, xm, kDt);
  EXPECT_DOUBLE_EQ(t.j1_ms, 1000.0 * 29.0 / 1024.0);  // 28.3203125 ms
  EXPECT_FALSE(t.j1_at_bound);
  EXPECT_NEAR(t.j1_correlation, 1.0, 1e-12);
  EXPECT_NEAR(t.j1_refined_ms, 28.3203125, 1e-3);  // delay.h agrees to a fraction of a sample
}

TEST(InterfaceTracking, J1SearchesFiftySampleLagsNotFiftyMilliseconds) {
  // At the benchmark's 4096 Hz the script's 50 lags span 0..49 samples = 0..11.96 ms: a 60-sample
  // (14.6 ms) delay lies beyond them and J1 stops on the last lag.
  const double dt = 1.0 / 4096.0;
  const std::vector<double> xt = MultiSine(16384, dt);
  const std::vector<double> xm = MultiSine(16384, dt, 60 * dt);
  const InterfaceTracking t = ComputeInterfaceTracking(xt, xm, dt);
  EXPECT_DOUBLE_EQ(t.j1_ms, 1000.0 * 49.0 / 4096.0);
  EXPECT_TRUE(t.j1_at_bound);
  EXPECT_NEAR(t.j1_refined_ms, 1000.0 * 60.0 / 4096.0, 2e-3);  // within [0, 50 ms]
}

TEST(InterfaceTracking, J1IsZeroWhenMeasuredLeadsAndOnTiesTakesTheFirstLag) {
  const std::vector<double> xt = MultiSine(4096, kDt, 5 * kDt);
  const std::vector<double> xm = MultiSine(4096, kDt);  // leads by 5 samples
  const InterfaceTracking lead = ComputeInterfaceTracking(xt, xm, kDt);
  EXPECT_DOUBLE_EQ(lead.j1_ms, 0.0);
  EXPECT_TRUE(lead.j1_at_bound);
  // Period-2 signals: corr = 1 at every even lag; MATLAB's max returns the first, lag 0.
  const std::vector<double> alt = Repeat({1.0, -1.0}, 100);
  const InterfaceTracking tie = ComputeInterfaceTracking(alt, alt, kDt);
  EXPECT_DOUBLE_EQ(tie.j1_ms, 0.0);
  EXPECT_NEAR(tie.j1_correlation, 1.0, 1e-15);
}

TEST(InterfaceTracking, DelayedSineGivesAnalyticJ2J3) {
  // xm(t) = xt(t - tau): xm - xt = -2 A sin(w tau / 2) cos(w (t - tau/2)), so over whole periods
  // J2 = J3 = 200 sin(w tau / 2) %.
  const double f = 2.0, tau = 0.0123;
  const std::vector<double> xt = Sine(8 * 1024, kDt, f, 0.02);
  const std::vector<double> xm = Sine(8 * 1024, kDt, f, 0.02, tau);
  const InterfaceTracking t = ComputeInterfaceTracking(xt, xm, kDt);
  const double expected = 200.0 * std::sin(std::numbers::pi * f * tau);
  EXPECT_DOUBLE_EQ(t.j1_ms, 1000.0 * 13.0 / 1024.0);  // 12.3 ms: nearest sample 12.6 (13 samples)
  EXPECT_NEAR(t.j1_refined_ms, 12.3, 0.2);
  EXPECT_NEAR(t.j2_pct, expected, 1e-9 * expected);
  EXPECT_NEAR(t.j3_pct, expected, 1e-4 * expected);  // sampled max of a cosine at 1024 Hz
}

TEST(InterfaceTracking, J2RemovesTheMeanJ3DoesNot) {
  // xm = 1.07 xt + 0.001: the offset drops out of std (J2 = 7 %) but not out of the peak error.
  const std::vector<double> xt = Sine(4 * 1024, kDt, 1.0, 0.01);  // whole periods: max|xt| = 0.01
  std::vector<double> xm = Scaled(xt, 1.07);
  for (double& v : xm) v += 0.001;
  const InterfaceTracking t = ComputeInterfaceTracking(xt, xm, kDt);
  EXPECT_NEAR(t.j2_pct, 7.0, 1e-9);
  EXPECT_NEAR(t.j3_pct, 100.0 * (0.07 * 0.01 + 0.001) / 0.01, 1e-9);  // 17 %
}

// One period of the floor signals of the hand example (repeated 16 times: 64 samples).
struct HandFloors {
  std::vector<double> ref1 = Repeat({1.0, -1.0, 1.0, -1.0}, 16);
  std::vector<double> ref2 = Repeat({2.0, 0.0, -2.0, 0.0}, 16);
  std::vector<double> ref3 = Repeat({0.0, 3.0, 0.0, -3.0}, 16);
  // floor 1 (measured): ref1 + 0.03 + [0.1 0 -0.1 0]. std removes the 0.03: e - mean(e) =
  // [0.1 0 -0.1 0], sum of squares 16 * 0.02 over 64 * 1 for ref1, J4 = 100 sqrt(0.005) %;
  // J5 = 100 * 0.13 / 1 = 13 %.
  std::vector<double> x1m = Repeat({1.13, -0.97, 0.93, -0.97}, 16);
  std::vector<double> x2 = Scaled(ref2, 1.10);  // J6 = J8 = 10 %
  std::vector<double> x3 = Scaled(ref3, 0.95);  // J7 = J9 = 5 %
};

void ExpectHandFloorErrors(const FloorErrors& e) {
  EXPECT_NEAR(e.j4_pct, 100.0 * std::sqrt(0.005), 1e-9);  // 7.0711 %
  EXPECT_NEAR(e.j5_pct, 13.0, 1e-9);
  EXPECT_NEAR(e.j6_pct, 10.0, 1e-9);
  EXPECT_NEAR(e.j7_pct, 5.0, 1e-9);
  EXPECT_NEAR(e.j8_pct, 10.0, 1e-9);
  EXPECT_NEAR(e.j9_pct, 5.0, 1e-9);
}

TEST(FloorErrors, ScriptOrderFloorOneMeasuredThenRmsThenPeaks) {
  const HandFloors h;
  ExpectHandFloorErrors(ComputeFloorErrors(h.x1m, {h.x2, h.x3}, {h.ref1, h.ref2, h.ref3}));
}

TEST(BenchmarkCriteria, FloorOneIsTheMeasuredInterfaceOverTheDisplacementScale) {
  // Specimen scale 1:5: xm = 0.2 x1m. The interface target follows the numerical floor 1 (a
  // delayed multi-sine, irrelevant to J4..J9). J4, J5 must be those of x1m = xm / 0.2.
  const HandFloors h;
  const std::size_t n = h.ref1.size();
  std::vector<double> xm = Scaled(h.x1m, 0.2);
  std::vector<double> xt = Scaled(MultiSine(n, kDt), 0.2);
  // Extend the interface signals past the floors' 64 samples (an RTHS run longer than its
  // reference): J4..J9 take the first 64.
  for (int k = 0; k < 10; ++k) {
    xm.push_back(0.0);
    xt.push_back(0.01 * k);
  }
  const BenchmarkCriteria c = ComputeBenchmark(xt, xm, kDt, 0.2, FloorResponses{{h.x2, h.x3}, {h.ref1, h.ref2, h.ref3}});
  ASSERT_TRUE(c.floors.has_value());
  ExpectHandFloorErrors(*c.floors);

  const auto v = c.NamedValues();
  ASSERT_EQ(v.size(), 9u);
  const char* keys[] = {"J1_ms", "J2_pct", "J3_pct", "J4_pct", "J5_pct",
                        "J6_pct", "J7_pct", "J8_pct", "J9_pct"};
  const double expected[] = {c.interface.j1_ms, c.interface.j2_pct, c.interface.j3_pct,
                             100.0 * std::sqrt(0.005), 13.0, 10.0, 5.0, 10.0, 5.0};
  for (int i = 0; i < 9; ++i) {
    EXPECT_EQ(v[i].first, keys[i]);
    EXPECT_NEAR(v[i].second, expected[i], 1e-9) << keys[i];
  }
  EXPECT_EQ(ComputeBenchmark(xt, xm, kDt, 0.2).NamedValues().size(), 3u);
}

TEST(BenchmarkCriteria, BadInputNamesTheArgument) {
  const HandFloors h;
  const std::vector<double> xt = MultiSine(64, kDt), xm = MultiSine(64, kDt);
  EXPECT_THAT([&] { ComputeInterfaceTracking(std::vector<double>(50, 1.0), std::vector<double>(50, 1.0), kDt); },
              testing::ThrowsMessage<ConfigError>(testing::HasSubstr("key 'target' = 50 samples")));
  EXPECT_THAT([&] { ComputeInterfaceTracking(std::vector<double>(64, 0.0), xm, kDt); },
              testing::ThrowsMessage<ConfigError>(testing::HasSubstr("never moves")));
  EXPECT_THAT([&] { ComputeBenchmark(xt, xm, kDt, 0.0, FloorResponses{{h.x2, h.x3}, {h.ref1, h.ref2, h.ref3}}); },
              testing::ThrowsMessage<ConfigError>(testing::HasSubstr("displacement_scale")));
  const std::vector<double> short_x(10, 0.0);
  EXPECT_THAT([&] { ComputeFloorErrors(h.x1m, {short_x, h.x3}, {h.ref1, h.ref2, h.ref3}); },
              testing::ThrowsMessage<ConfigError>(testing::HasSubstr("key 'rths x2' = 10 samples")));
  const std::vector<double> longer(100, 1.0);
  EXPECT_THAT([&] { ComputeBenchmark(xt, xm, kDt, 0.2, FloorResponses{{longer, longer}, {longer, longer, longer}}); },
              testing::ThrowsMessage<ConfigError>(testing::HasSubstr("longer than the measured")));
}

}  // namespace tracking_test
}  // namespace rths::analysis
