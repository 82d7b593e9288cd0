#include "rths/analysis/spectrum.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <vector>

#include "rths/analysis/metrics.h"
#include "rths/analysis/test/test_signals.h"
#include "rths/core/error.h"

namespace rths::analysis {
namespace spectrum_test {

using test::Sine;

constexpr double kFs = 1024.0;
constexpr double kDt = 1.0 / kFs;

TEST(Spectrum, OnBinSineReadsItsAmplitudeAndFrequencyExactly) {
  // N = nfft = 4096 at 1024 Hz: df = 0.25 Hz and 10 Hz is bin 40.
  const std::vector<double> x = Sine(4096, kDt, 10.0, 2.5, 0.0, 0.7);  // with a DC offset
  for (Window w : {Window::kRectangular, Window::kHann, Window::kFlatTop}) {
    const Spectrum s = AmplitudeSpectrum(x, kDt, {.window = w});
    ASSERT_EQ(s.nfft, 4096u);
    ASSERT_EQ(s.frequency_hz.size(), 2049u);
    EXPECT_DOUBLE_EQ(s.df_hz, 0.25);
    const BandPeak p = PeakInBand(s, 1.0, 100.0);
    EXPECT_DOUBLE_EQ(p.frequency_hz, 10.0);
    EXPECT_NEAR(p.amplitude, 2.5, 1e-9);
    EXPECT_NEAR(s.amplitude[0], 0.0, 1e-9);  // mean removed
  }
}

TEST(Spectrum, HannScallopingLossAtHalfBinIsTheAnalyticValue) {
  // Half a bin off: the Hann kernel at offset 1/2 is sinc(1/2) / (1 - (1/2)^2) = (2/pi) / 0.75.
  const std::vector<double> x = Sine(4096, kDt, 10.125, 1.0);
  const Spectrum s = AmplitudeSpectrum(x, kDt, {.window = Window::kHann, .nfft = 4096});
  const double expected = (2.0 / std::numbers::pi) / 0.75;  // 0.8488
  EXPECT_NEAR(s.amplitude[40], expected, 2e-3);
  EXPECT_NEAR(s.amplitude[41], expected, 2e-3);
}

TEST(Spectrum, FlatTopReadsAnOffBinSineWithinATenthOfAPercent) {
  // 10000 samples padded to 16384: f and the bins are unrelated.
  const double f = 12.34, a = 0.7;
  const std::vector<double> x = Sine(10000, kDt, f, a);
  const Spectrum s = AmplitudeSpectrum(x, kDt, {.window = Window::kFlatTop});
  EXPECT_EQ(s.nfft, 16384u);
  const BandPeak p = PeakInBand(s, 5.0, 20.0);
  EXPECT_NEAR(p.frequency_hz, f, 0.5 * s.df_hz);
  EXPECT_NEAR(p.amplitude, a, 1e-3 * a);
}

TEST(Spectrum, BandRmsSeparatesTwoSinesByParseval) {
  const std::vector<double> x1 = Sine(20000, kDt, 4.7, 0.3), x2 = Sine(20000, kDt, 31.3, 0.05);
  std::vector<double> x(x1.size());
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = x1[k] + x2[k];
  const Spectrum s = AmplitudeSpectrum(x, kDt);  // Hann
  EXPECT_NEAR(BandRms(s, 2.0, 8.0), 0.3 / std::sqrt(2.0), 0.005 * 0.3);
  EXPECT_NEAR(BandRms(s, 25.0, 40.0), 0.05 / std::sqrt(2.0), 0.005 * 0.05);
}

// Two sines of amplitudes a1 at 4.7 Hz and a2 at 31.3 Hz share the power a1²/2 : a2²/2. With
// a1 = 1, a2 = 0.2 the first holds 1/1.04 = 96.2 % of it: the 90 % bandwidth is at 4.7 Hz (within
// the Hann main lobe, two bins), the 99 % one at 31.3 Hz.
TEST(Spectrum, PowerBandwidthFindsTheFrequencyHoldingTheFraction) {
  const std::vector<double> x1 = Sine(20000, kDt, 4.7, 1.0), x2 = Sine(20000, kDt, 31.3, 0.2);
  std::vector<double> x(x1.size());
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = x1[k] + x2[k];
  const double df = kFs / 32768.0;
  EXPECT_NEAR(PowerBandwidth(x, kDt, 0.90), 4.7, 2 * df);
  EXPECT_NEAR(PowerBandwidth(x, kDt, 0.99), 31.3, 2 * df);
  EXPECT_THROW(PowerBandwidth(std::vector<double>(100, 0.0), kDt, 0.99), ConfigError);
  EXPECT_THROW(PowerBandwidth(x, kDt, 1.5), ConfigError);
}

// PowerBandwidth is its definition over AmplitudeSpectrum's psd (Hann, mean removed): the first
// f_k whose cumulative psd reaches the fraction of the total, to the bit, at several fractions.
TEST(Spectrum, PowerBandwidthIsItsDefinitionOverTheHannPsd) {
  std::vector<double> x = Sine(7001, kDt, 3.1, 1.0);
  const std::vector<double> y = Sine(7001, kDt, 57.0, 0.3, 0.4, 0.02);
  for (std::size_t k = 0; k < x.size(); ++k) x[k] += y[k] + 1e-3 * std::sin(0.37 * static_cast<double>(k * k % 101));
  const Spectrum s = AmplitudeSpectrum(x, kDt);
  double total = 0.0;
  for (double p : s.psd) total += p;
  for (double fraction : {0.5, 0.9, 0.99, 0.999, 1.0}) {
    double cum = 0.0, expected = s.frequency_hz.back();
    for (std::size_t k = 0; k < s.psd.size(); ++k) {
      cum += s.psd[k];
      if (cum >= fraction * total) {
        expected = s.frequency_hz[k];
        break;
      }
    }
    EXPECT_EQ(PowerBandwidth(x, kDt, fraction), expected) << "fraction " << fraction;
  }
}

TEST(Spectrum, RectangularPsdIntegratesToTheVarianceExactly) {
  // Parseval with w = 1: sum psd df = sum (x - mean)^2 / N.
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.2, 1.5);
  std::vector<double> x(3000);
  for (double& v : x) v = g(rng);
  const Spectrum s = AmplitudeSpectrum(x, kDt, {.window = Window::kRectangular, .nfft = 3000});
  const double sd = StdDev(x);
  EXPECT_NEAR(BandRms(s, 0.0, kFs / 2), sd, 1e-12 * sd);
  // Zero padding keeps the total power.
  const Spectrum p = AmplitudeSpectrum(x, kDt, {.window = Window::kRectangular});
  EXPECT_NEAR(BandRms(p, 0.0, kFs / 2), sd, 1e-12 * sd);
}

// Single-bin DFT: A sin(2π f t + φ) over a whole number of periods reads A e^{i(φ − π/2)} to
// rounding; a second sine at another whole-period frequency and an offset leave it unchanged
// (orthogonality); off the integer period, the error is the image's leakage, below 1/(2π cycles).
TEST(Spectrum, DftBinReadsTheSinePhasor) {
  const double dt = 1e-3, f = 31.25, amp = 0.7, phi = 0.4;  // 32 samples a period
  std::vector<double> x(640);
  for (std::size_t n = 0; n < x.size(); ++n) {
    const double t = n * dt;
    x[n] = amp * std::sin(2 * std::numbers::pi * f * t + phi) + 0.3 * std::cos(2 * std::numbers::pi * 62.5 * t) + 0.1;
  }
  const auto X = DftBin(x, dt, f);
  EXPECT_NEAR(std::abs(X), amp, 1e-12);
  EXPECT_NEAR(std::arg(X), phi - std::numbers::pi / 2, 1e-12);
  std::vector<double> y(650);  // 20.3 periods, sine only
  for (std::size_t n = 0; n < y.size(); ++n) y[n] = amp * std::sin(2 * std::numbers::pi * f * n * dt + phi);
  const auto Y = DftBin(y, dt, f);
  EXPECT_NEAR(std::abs(Y - std::polar(amp, phi - std::numbers::pi / 2)), 0.0, amp / (2 * std::numbers::pi * 20));
  EXPECT_GT(std::abs(Y - std::polar(amp, phi - std::numbers::pi / 2)), 1e-6);
  EXPECT_THROW(DftBin(std::vector<double>{}, dt, f), ConfigError);
  EXPECT_THROW(DftBin(x, 0.0, f), ConfigError);
}

TEST(Spectrum, BadInputsThrow) {
  const std::vector<double> x = Sine(100, kDt, 5.0, 1.0);
  EXPECT_THAT([&] { AmplitudeSpectrum(x, kDt, {.nfft = 50}); },
              testing::ThrowsMessage<ConfigError>(testing::HasSubstr("key 'nfft' = 50")));
  const Spectrum s = AmplitudeSpectrum(x, kDt);
  EXPECT_THAT([&] { PeakInBand(s, 20.0, 10.0); },
              testing::ThrowsMessage<ConfigError>(testing::HasSubstr("inverted")));
  EXPECT_THAT([&] { BandRms(s, 1.0, 1.1); },
              testing::ThrowsMessage<ConfigError>(testing::HasSubstr("holds no frequency bin")));
}

}  // namespace spectrum_test
}  // namespace rths::analysis
