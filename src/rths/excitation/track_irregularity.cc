#include "rths/excitation/track_irregularity.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <unsupported/Eigen/FFT>

#include "rths/core/error.h"
#include "rths/core/random.h"

namespace rths::excitation {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;
constexpr double kCm2 = 1e-4;  // cm² -> m²

double OmegaMin(const TrackIrregularitySpec& s) { return kTwoPi / s.wavelength_max; }
double OmegaMax(const TrackIrregularitySpec& s) { return kTwoPi / s.wavelength_min; }

// Antiderivative of S/(k A): −1/Ω − atan(Ω/Ω_c)/Ω_c.
double Antiderivative(double omega, double omega_c) {
  return -1.0 / omega - std::atan(omega / omega_c) / omega_c;
}

std::size_t NextPowerOfTwo(std::size_t n) {
  std::size_t p = 1;
  while (p < n) p <<= 1;
  return p;
}

}  // namespace

void TrackIrregularitySpec::Validate(std::string_view file, std::string_view prefix) const {
  auto finite_pos = [](double x) { return std::isfinite(x) && x > 0.0; };
  RequireInRange(finite_pos(duration) && duration <= 3600.0, file, prefix, "duration", duration,
                 "finite, > 0 and <= 3600 s");
  RequireInRange(finite_pos(dt) && dt <= 0.1, file, prefix, "dt", dt, "finite, > 0 and <= 0.1 s");
  RequireInRange(finite_pos(speed), file, prefix, "speed", speed, "finite and > 0 (m/s)");
  RequireInRange(finite_pos(k), file, prefix, "k", k, "finite and > 0");
  RequireInRange(finite_pos(a_cm2_rad_per_m), file, prefix, "a_cm2_rad_per_m", a_cm2_rad_per_m,
                 "finite and > 0 (cm²·rad/m)");
  RequireInRange(finite_pos(omega_c), file, prefix, "omega_c", omega_c, "finite and > 0 (rad/m)");
  RequireInRange(finite_pos(wavelength_min), file, prefix, "wavelength_min", wavelength_min,
                 "finite and > 0 (m)");
  RequireInRange(std::isfinite(wavelength_max) && wavelength_max > wavelength_min, file, prefix,
                 "wavelength_max", wavelength_max, "finite and > wavelength_min (m)");
  // The shortest wavelength must be resolved by the time step (f_max below Nyquist).
  const double f_max = speed / wavelength_min;
  RequireInRange(f_max < 0.5 / dt, file, prefix, "dt", dt,
                 fmt::format("< {} s so that speed / wavelength_min = {} Hz is below Nyquist",
                             0.5 / f_max, f_max));
  RequireInRange(std::isfinite(lowpass_hz) && lowpass_hz >= 0.0, file, prefix, "lowpass_hz",
                 lowpass_hz, "finite and >= 0 (0: no filter)");
  RequireInRange(lowpass_order >= 0 && lowpass_order <= 16, file, prefix, "lowpass_order",
                 lowpass_order, "0..16 (0: no filter)");
  const double n_samples = std::round(duration / dt) + 1.0;
  RequireInRange(n_samples <= 1u << 24, file, prefix, "duration", duration,
                 fmt::format("at most {} samples at dt = {} s", 1u << 24, dt));
}

double AlignmentPsd(const TrackIrregularitySpec& s, double omega) noexcept {
  if (!(omega >= OmegaMin(s) && omega <= OmegaMax(s))) return 0.0;
  const double wc2 = s.omega_c * s.omega_c;
  return s.k * s.a_cm2_rad_per_m * kCm2 * wc2 / (omega * omega * (omega * omega + wc2));
}

double AlignmentPsdIntegral(const TrackIrregularitySpec& s, double lo, double hi) noexcept {
  lo = std::max(lo, OmegaMin(s));
  hi = std::min(hi, OmegaMax(s));
  if (!(hi > lo)) return 0.0;
  return s.k * s.a_cm2_rad_per_m * kCm2 *
         (Antiderivative(hi, s.omega_c) - Antiderivative(lo, s.omega_c));
}

double AlignmentBandVariance(const TrackIrregularitySpec& s) noexcept {
  return AlignmentPsdIntegral(s, OmegaMin(s), OmegaMax(s));
}

double LowpassPowerGain(const TrackIrregularitySpec& s, double f_hz) noexcept {
  if (s.lowpass_hz <= 0.0 || s.lowpass_order <= 0) return 1.0;
  return 1.0 / (1.0 + std::pow(std::abs(f_hz) / s.lowpass_hz, 2.0 * s.lowpass_order));
}

TrackIrregularity SynthesizeAlignment(const TrackIrregularitySpec& s) {
  s.Validate();
  const auto n = static_cast<std::size_t>(std::round(s.duration / s.dt)) + 1;
  // ΔΩ = 2π / (v N dt) <= Ω_min / 64  <=>  N >= 64 · 2π / (v dt Ω_min).
  const double n_lines = 64.0 * kTwoPi / (s.speed * s.dt * OmegaMin(s));
  const std::size_t nfft =
      NextPowerOfTwo(std::max(n, static_cast<std::size_t>(std::ceil(n_lines))));
  const double d_omega = kTwoPi / (s.speed * static_cast<double>(nfft) * s.dt);
  const double df = 1.0 / (static_cast<double>(nfft) * s.dt);

  std::vector<std::complex<double>> spectrum(nfft, {0.0, 0.0});
  Xoshiro256StarStar rng(s.seed);
  double ensemble = 0.0;
  const auto j_lo = static_cast<std::size_t>(std::floor(OmegaMin(s) / d_omega + 0.5));
  const auto j_hi = static_cast<std::size_t>(std::ceil(OmegaMax(s) / d_omega + 0.5));
  for (std::size_t j = std::max<std::size_t>(j_lo, 1); j <= j_hi && j < nfft / 2; ++j) {
    const double omega = static_cast<double>(j) * d_omega;
    const double cell = AlignmentPsdIntegral(s, omega - 0.5 * d_omega, omega + 0.5 * d_omega);
    const double phase = kTwoPi * rng.NextUniformOpenClosed();  // draw for every line: stable
    if (cell <= 0.0) continue;
    const double gain2 = LowpassPowerGain(s, static_cast<double>(j) * df);
    const double amplitude = std::sqrt(2.0 * cell * gain2);
    ensemble += cell * gain2;
    spectrum[j] = std::polar(amplitude * static_cast<double>(nfft), phase);
  }
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> signal;
  fft.inv(signal, spectrum);

  TrackIrregularity out;
  out.dt = s.dt;
  out.nfft = nfft;
  out.ensemble_variance = ensemble;
  out.y_r.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.y_r[i] = signal[i].real();
  return out;
}

}  // namespace rths::excitation
