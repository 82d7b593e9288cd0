#include "rths/analysis/metrics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rths/analysis/test/test_signals.h"
#include "rths/core/error.h"

namespace rths::analysis {
namespace metrics_test {

using test::Sine;

constexpr double kDt = 1.0 / 1024.0;

TEST(Metrics, PeakFindsLargestMagnitudeAndItsTime) {
  std::vector<double> x = Sine(2048, kDt, 1.5, 0.3);
  x[777] = -0.9;
  const PeakValue p = Peak(x, kDt);
  EXPECT_DOUBLE_EQ(p.value, 0.9);
  EXPECT_DOUBLE_EQ(p.signed_value, -0.9);
  EXPECT_EQ(p.index, 777u);
  EXPECT_DOUBLE_EQ(p.time_s, 777.0 / 1024.0);
  EXPECT_DOUBLE_EQ(PeakAbs(x), 0.9);
}

// PeakAbs keeps eight running maxima: at every length (a tail shorter than the lanes, the
// peak in any lane or in the tail) and with NaNs (skipped) and negative zeros it must return
// exactly max |x_i| taken one sample at a time.
TEST(Metrics, PeakAbsIsTheLargestMagnitudeAtEveryLengthAndPosition) {
  for (std::size_t n = 1; n <= 41; ++n) {
    for (std::size_t at = 0; at < n; ++at) {
      std::vector<double> x(n);
      for (std::size_t i = 0; i < n; ++i) x[i] = std::sin(0.7 * static_cast<double>(i + 3 * n)) * 0.5;
      x[at] = (at % 2 ? -1.0 : 1.0) * (1.0 + 1e-16 * static_cast<double>(at));
      if (n > 2) x[(at + 1) % n] = std::nan("");
      if (n > 3) x[(at + 2) % n] = -0.0;
      double expected = 0.0;
      for (double v : x)
        if (std::abs(v) > expected) expected = std::abs(v);
      EXPECT_EQ(PeakAbs(x), expected) << "n = " << n << ", peak at " << at;
    }
  }
  EXPECT_EQ(PeakAbs(std::vector<double>{std::nan(""), std::nan("")}), 0.0);
}

TEST(Metrics, RmsAndStdOfWholePeriodsOfASineAreAOverRoot2) {
  // 4 s at 1024 Hz of a 2.5 Hz sine: exactly 10 periods, so the discrete sums are exact.
  const double a = 0.037, c = 0.011;
  const std::vector<double> x = Sine(4096, kDt, 2.5, a);
  const std::vector<double> y = Sine(4096, kDt, 2.5, a, 0.0, c);
  EXPECT_NEAR(Rms(x), a / std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(StdDev(y), a / std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(Mean(y), c, 1e-15);
  // rms^2 = std^2 + mean^2.
  EXPECT_NEAR(Rms(y) * Rms(y), a * a / 2 + c * c, 1e-15);
}

TEST(Metrics, NormalizedErrorsOfAScaledCopyAreTheScaleError) {
  const std::vector<double> r = Sine(3000, kDt, 1.3, 2.0, 0.0, 0.4);
  std::vector<double> x(r.size());
  for (std::size_t k = 0; k < r.size(); ++k) x[k] = 0.93 * r[k];
  EXPECT_NEAR(NormalizedRmsError(x, r), 7.0, 1e-10);
  EXPECT_NEAR(NormalizedPeakError(x, r), 7.0, 1e-10);
  EXPECT_NEAR(NormalizedStdError(x, r), 7.0, 1e-10);
}

TEST(Metrics, RSquaredOfAQuadratureErrorIsAnalytic) {
  // r = sin, x = r + 0.1 cos over whole periods: SSE / SST = 0.01 exactly.
  const std::vector<double> r = Sine(4096, kDt, 2.5, 1.0);
  const std::vector<double> q = Sine(4096, kDt, 2.5, 0.1, -0.25 / 2.5);  // 0.1 cos
  std::vector<double> x(r.size());
  for (std::size_t k = 0; k < r.size(); ++k) x[k] = r[k] + q[k];
  EXPECT_NEAR(RSquared(x, r), 0.99, 1e-12);
  EXPECT_DOUBLE_EQ(RSquared(r, r), 1.0);
}

TEST(Metrics, BadInputsThrowNamingTheArgument) {
  const std::vector<double> a(10, 1.0), b(9, 1.0), zero(10, 0.0), empty;
  EXPECT_THAT([&] { NormalizedRmsError(b, a); },
              testing::ThrowsMessage<ConfigError>(testing::HasSubstr("key 'x' = 9 samples")));
  EXPECT_THAT([&] { NormalizedPeakError(a, zero); },
              testing::ThrowsMessage<ConfigError>(testing::HasSubstr("identically zero")));
  EXPECT_THROW(Rms(empty), ConfigError);
  EXPECT_THAT([&] { Peak(a, 0.0); },
              testing::ThrowsMessage<ConfigError>(testing::HasSubstr("key 'dt' = 0")));
}

}  // namespace metrics_test
}  // namespace rths::analysis
