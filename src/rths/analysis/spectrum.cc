#include "rths/analysis/spectrum.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <unsupported/Eigen/FFT>

#include "rths/analysis/validate.h"
#include "rths/core/error.h"

namespace rths::analysis {
namespace {

std::size_t NextPowerOfTwo(std::size_t n) {
  std::size_t p = 1;
  while (p < n) p <<= 1;
  return p;
}

// Indices k of the bins with f_lo <= f_k <= f_hi (a half-bin tolerance is not applied: the band
// edges are taken literally).
std::pair<std::size_t, std::size_t> BinRange(std::string_view fn, const Spectrum& s, double f_lo,
                                             double f_hi) {
  if (!(std::isfinite(f_lo) && std::isfinite(f_hi) && f_lo <= f_hi && f_lo >= 0.0)) {
    throw ConfigError::At(fn, "band", fmt::format("[{}, {}] Hz", f_lo, f_hi),
                          "empty, inverted or negative band", "0 <= f_lo <= f_hi");
  }
  if (s.frequency_hz.empty()) {
    throw ConfigError::At(fn, "spectrum", "empty", "no bins", "a spectrum from AmplitudeSpectrum");
  }
  const auto k_lo = static_cast<std::size_t>(std::ceil(f_lo / s.df_hz - 1e-9));
  const auto k_hi_raw = std::floor(f_hi / s.df_hz + 1e-9);
  const std::size_t k_max = s.frequency_hz.size() - 1;
  const std::size_t k_hi = std::min(k_max, static_cast<std::size_t>(k_hi_raw));
  if (k_lo > k_hi) {
    throw ConfigError::At(fn, "band", fmt::format("[{}, {}] Hz", f_lo, f_hi),
                          "holds no frequency bin",
                          fmt::format("a band containing a multiple of df = {} Hz, up to {} Hz",
                                      s.df_hz, s.frequency_hz.back()));
  }
  return {k_lo, k_hi};
}

// w[i] of the window over n samples, two_pi_over_n = 2 pi / n (the periodic forms above).
inline double WindowValue(Window window, std::size_t i, double two_pi_over_n) {
  switch (window) {
    case Window::kRectangular:
      return 1.0;
    case Window::kHann:
      return 0.5 - 0.5 * std::cos(two_pi_over_n * static_cast<double>(i));
    case Window::kFlatTop: {
      constexpr double a0 = 0.21557895, a1 = 0.41663158, a2 = 0.277263158, a3 = 0.083578947,
                       a4 = 0.006947368;
      const double q = two_pi_over_n * static_cast<double>(i);
      return a0 - a1 * std::cos(q) + a2 * std::cos(2 * q) - a3 * std::cos(3 * q) + a4 * std::cos(4 * q);
    }
  }
  return 1.0;
}

// X_k, k = 0..nfft/2, of the windowed, mean-removed, zero-padded x, with the window's sums.
struct WindowedTransform {
  std::vector<std::complex<double>> bins;
  double sum_w = 0.0, sum_w2 = 0.0;
  std::size_t nfft = 0;
  double fs = 0.0;
  // c_k of the header: 1 at k = 0 and k = nfft/2 (nfft even), else 2.
  double OneSided(std::size_t k) const { return (k == 0) || (nfft % 2 == 0 && k == nfft / 2) ? 1.0 : 2.0; }
  // c_k |X_k|^2 / (fs sum w^2): psd_k of the header.
  double Psd(std::size_t k) const {
    const double mag = std::abs(bins[k]);
    return OneSided(k) * mag * mag / (fs * sum_w2);
  }
};

WindowedTransform Transform(std::span<const double> x, double dt, const SpectrumOptions& options) {
  constexpr std::string_view kFn = "rths::analysis::AmplitudeSpectrum";
  internal::RequireSamples(kFn, "x", x, 2);
  internal::RequirePositive(kFn, "dt", dt);
  const std::size_t n = x.size();
  WindowedTransform t;
  t.nfft = options.nfft == 0 ? NextPowerOfTwo(n) : options.nfft;
  t.fs = 1.0 / dt;
  if (t.nfft < n) {
    throw ConfigError::At(kFn, "nfft", fmt::format("{}", t.nfft), "shorter than the signal",
                          fmt::format("0 (next power of two) or >= {}", n));
  }
  double mean = 0.0;
  if (options.remove_mean) {
    for (double v : x) mean += v;
    mean /= static_cast<double>(n);
  }
  const double two_pi_over_n = 2.0 * std::numbers::pi / static_cast<double>(n);
  std::vector<double> in(t.nfft, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double w = WindowValue(options.window, i, two_pi_over_n);
    in[i] = w * (x[i] - mean);
    t.sum_w += w;
    t.sum_w2 += w * w;
  }
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  fft.fwd(t.bins, in);
  return t;
}

}  // namespace

std::vector<double> WindowValues(Window window, std::size_t n) {
  std::vector<double> w(n);
  const double two_pi_over_n = 2.0 * std::numbers::pi / static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) w[i] = WindowValue(window, i, two_pi_over_n);
  return w;
}

Spectrum AmplitudeSpectrum(std::span<const double> x, double dt, const SpectrumOptions& options) {
  const WindowedTransform t = Transform(x, dt, options);
  const std::size_t n_bins = t.nfft / 2 + 1;
  Spectrum s;
  s.nfft = t.nfft;
  s.df_hz = t.fs / static_cast<double>(t.nfft);
  s.frequency_hz.resize(n_bins);
  s.amplitude.resize(n_bins);
  s.psd.resize(n_bins);
  for (std::size_t k = 0; k < n_bins; ++k) {
    s.frequency_hz[k] = static_cast<double>(k) * s.df_hz;
    s.amplitude[k] = t.OneSided(k) * std::abs(t.bins[k]) / t.sum_w;
    s.psd[k] = t.Psd(k);
  }
  return s;
}

BandPeak PeakInBand(const Spectrum& spectrum, double f_lo_hz, double f_hi_hz) {
  const auto [k_lo, k_hi] = BinRange("rths::analysis::PeakInBand", spectrum, f_lo_hz, f_hi_hz);
  BandPeak p{spectrum.frequency_hz[k_lo], spectrum.amplitude[k_lo]};
  for (std::size_t k = k_lo + 1; k <= k_hi; ++k) {
    if (spectrum.amplitude[k] > p.amplitude) p = {spectrum.frequency_hz[k], spectrum.amplitude[k]};
  }
  return p;
}

double PowerBandwidth(std::span<const double> x, double dt, double fraction) {
  if (!(fraction > 0.0 && fraction <= 1.0))
    throw ConfigError::At("", "fraction", std::to_string(fraction), "rths::analysis::PowerBandwidth: out of range", "(0, 1]");
  // AmplitudeSpectrum's psd_k and f_k, computed as there, without its other arrays (the
  // excitation's bandwidth is computed once per test build: 55 031 samples for seed 002).
  WindowedTransform t = Transform(x, dt, SpectrumOptions{});
  const std::size_t n_bins = t.nfft / 2 + 1;
  const double df = t.fs / static_cast<double>(t.nfft);
  std::vector<double> psd(n_bins);
  double total = 0.0;
  for (std::size_t k = 0; k < n_bins; ++k) total += psd[k] = t.Psd(k);
  if (!(total > 0.0) || !std::isfinite(total))
    throw ConfigError::At("", "signal", "", "rths::analysis::PowerBandwidth: the signal has no power");
  double cum = 0.0;
  for (std::size_t k = 0; k < n_bins; ++k) {
    cum += psd[k];
    if (cum >= fraction * total) return static_cast<double>(k) * df;
  }
  return static_cast<double>(n_bins - 1) * df;
}

double BandRms(const Spectrum& spectrum, double f_lo_hz, double f_hi_hz) {
  const auto [k_lo, k_hi] = BinRange("rths::analysis::BandRms", spectrum, f_lo_hz, f_hi_hz);
  double power = 0.0;
  for (std::size_t k = k_lo; k <= k_hi; ++k) power += spectrum.psd[k] * spectrum.df_hz;
  return std::sqrt(power);
}

std::complex<double> DftBin(std::span<const double> x, double dt, double f_hz) {
  if (x.empty()) throw ConfigError::At("", "x", "empty", "a single-bin DFT needs samples");
  if (!(dt > 0.0) || !std::isfinite(dt)) throw ConfigError::At("", "dt", fmt::format("{}", dt), "must be > 0");
  if (!std::isfinite(f_hz)) throw ConfigError::At("", "frequency_hz", fmt::format("{}", f_hz), "must be finite");
  const double w = 2.0 * std::numbers::pi * f_hz * dt;
  std::complex<double> sum = 0.0;
  for (std::size_t n = 0; n < x.size(); ++n) sum += x[n] * std::polar(1.0, -w * static_cast<double>(n));
  return 2.0 * sum / static_cast<double>(x.size());
}

}  // namespace rths::analysis
