#include "rths/excitation/track_irregularity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "rths/analysis/spectrum.h"
#include "rths/core/error.h"

namespace rths::excitation {
namespace track_irregularity_test {

// Composite Simpson on a logarithmic grid (Ω = e^u, dΩ = Ω du) of g over [lo, hi].
template <class G>
double LogSimpson(G g, double lo, double hi, int n = 20000) {
  const double a = std::log(lo), b = std::log(hi), h = (b - a) / n;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double om = std::exp(a + i * h);
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += w * g(om) * om;
  }
  return sum * h / 3.0;
}

double Variance(const std::vector<double>& x) {
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / x.size();
  double s = 0.0;
  for (double v : x) s += (v - mean) * (v - mean);
  return s / x.size();
}

const double kOmMin = 2 * M_PI / 304.8, kOmMax = 2 * M_PI / 1.524;

// The closed-form band integral against quadrature of the PSD formula of the issue (in cm²).
TEST(TrackIrregularity, ClosedFormBandVarianceMatchesQuadrature) {
  TrackIrregularitySpec s;
  auto psd_cm2 = [](double om) {
    const double wc = 0.8245;
    return 0.25 * 0.0762 * wc * wc / (om * om * (om * om + wc * wc));
  };
  const double q = LogSimpson(psd_cm2, kOmMin, kOmMax) * 1e-4;
  EXPECT_NEAR(AlignmentBandVariance(s), q, 1e-9 * q);
  // By hand: k A_a [1/Ω_min − 1/Ω_max − (atan(Ω_max/Ω_c) − atan(Ω_min/Ω_c))/Ω_c] = 0.01905 cm² × 46.63 = 0.888 cm², 9.43 mm RMS (unfiltered).
  EXPECT_NEAR(std::sqrt(AlignmentBandVariance(s)) * 1e3, 9.425, 0.001);
  EXPECT_EQ(AlignmentPsd(s, 0.5 * kOmMin), 0.0);
  EXPECT_EQ(AlignmentPsd(s, 1.01 * kOmMax), 0.0);
}

// Sample variance of a 300 s record (41 periods of the longest wavelength) against the closed
// form, for several seeds; without the filter.
TEST(TrackIrregularity, SampleVarianceMatchesBandIntegral) {
  TrackIrregularitySpec s;
  s.duration = 300.0;
  s.lowpass_order = 0;
  const double ref = AlignmentBandVariance(s);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    s.seed = seed;
    const TrackIrregularity r = SynthesizeAlignment(s);
    EXPECT_EQ(r.y_r.size(), 300001u);
    EXPECT_NEAR(r.ensemble_variance, ref, 1e-9 * ref);  // cell weights sum to the band integral
    const double var = Variance(r.y_r);
    EXPECT_NEAR(var / ref, 1.0, 0.05) << "seed " << seed;
    std::printf("seed %llu: sample variance / band integral = %.4f (rms %.3f mm)\n",
                static_cast<unsigned long long>(seed), var / ref, std::sqrt(var) * 1e3);
  }
}

// With the 15 Hz low-pass: the ensemble and sample variance against ∫ S |H(vΩ/2π)|² dΩ.
TEST(TrackIrregularity, FilteredVarianceMatchesFilteredIntegral) {
  TrackIrregularitySpec s;
  s.duration = 300.0;
  const double v = s.speed;
  auto integrand = [&](double om) {
    const double f = v * om / (2 * M_PI);
    return AlignmentPsd(s, om) / (1.0 + std::pow(f / 15.0, 8));
  };
  const double ref = LogSimpson(integrand, kOmMin, kOmMax);
  const TrackIrregularity r = SynthesizeAlignment(s);
  EXPECT_NEAR(r.ensemble_variance / ref, 1.0, 1e-3);
  std::printf("filtered: ensemble / integral = %.5f, sample / integral = %.4f\n",
              r.ensemble_variance / ref, Variance(r.y_r) / ref);
  EXPECT_NEAR(Variance(r.y_r) / ref, 1.0, 0.05);
  // The filter removes only the short-wavelength tail: < 0.5 % of the variance.
  EXPECT_GT(ref / AlignmentBandVariance(s), 0.995);
}

// Periodogram (Hann) of the synthesized record, averaged over octave bands, against the band
// averages of the target S_f(f) |H(f)|² = S(2πf/v) (2π/v) |H|².
TEST(TrackIrregularity, SpectrumFollowsThePsd) {
  TrackIrregularitySpec s;
  s.duration = 300.0;
  const TrackIrregularity r = SynthesizeAlignment(s);
  const analysis::Spectrum sp = analysis::AmplitudeSpectrum(r.y_r, r.dt);
  const double v = s.speed;
  auto target = [&](double f) {
    return AlignmentPsd(s, 2 * M_PI * f / v) * 2 * M_PI / v * LowpassPowerGain(s, f);
  };
  int bands = 0;
  for (double lo = 0.2; lo < 24.0; lo *= 2.0) {
    const double hi = std::min(2.0 * lo, 25.0);
    double meas = 0.0, want = 0.0;
    int n = 0;
    for (std::size_t k = 0; k < sp.frequency_hz.size(); ++k) {
      const double f = sp.frequency_hz[k];
      if (f < lo || f >= hi) continue;
      meas += sp.psd[k];
      want += target(f);
      ++n;
    }
    ASSERT_GT(n, 50);
    std::printf("band %.2f-%.2f Hz: measured/target PSD = %.3f\n", lo, hi, meas / want);
    EXPECT_NEAR(meas / want, 1.0, 0.15) << lo << "-" << hi << " Hz";
    ++bands;
  }
  EXPECT_EQ(bands, 7);
  // Beyond the band edge (27.3 Hz at 150 km/h) the record holds only leakage.
  double above = 0.0;
  for (std::size_t k = 0; k < sp.frequency_hz.size(); ++k)
    if (sp.frequency_hz[k] > 30.0 && sp.frequency_hz[k] < 60.0) above += sp.psd[k] * sp.df_hz;
  EXPECT_LT(above, 1e-6 * AlignmentBandVariance(s));
}

TEST(TrackIrregularity, SeededAndDeterministic) {
  TrackIrregularitySpec s;
  s.duration = 5.0;
  const auto a = SynthesizeAlignment(s), b = SynthesizeAlignment(s);
  EXPECT_EQ(a.y_r, b.y_r);
  s.seed = 7;
  const auto c = SynthesizeAlignment(s);
  EXPECT_NE(a.y_r, c.y_r);
  EXPECT_EQ(a.nfft, 524288u);  // ΔΩ <= Ω_min / 64 sets the FFT length for short records
}

TEST(TrackIrregularity, BadSpecNamesTheKey) {
  TrackIrregularitySpec s;
  s.dt = 0.05;  // 27 Hz content above the 10 Hz Nyquist
  try {
    s.Validate("rail.toml", "track");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("track.dt"), std::string::npos) << e.what();
  }
  s = {};
  s.wavelength_max = 1.0;
  EXPECT_THROW(SynthesizeAlignment(s), ConfigError);
  s = {};
  s.lowpass_order = -1;
  EXPECT_THROW(s.Validate(), ConfigError);
}

}  // namespace track_irregularity_test
}  // namespace rths::excitation
