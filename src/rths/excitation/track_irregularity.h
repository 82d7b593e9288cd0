// rths excitation: seeded track lateral (alignment) irregularity from the US FRA PSD, sampled in
// time at a vehicle speed (seed 003 Sec. 4: "US Class 5 track spectrum, filtered at 15 Hz cutoff
// frequency, with a vehicle speed of 150 km/h").
//
// PSD (one-sided in the spatial frequency Ω, rad/m; FRA alignment form, class 5: k = 0.25,
// A_a = 0.0762 cm²·rad/m, Ω_c = 0.8245 rad/m):
//   S(Ω) = k A_a Ω_c² / (Ω² (Ω² + Ω_c²))        [cm²/(rad/m) with A_a in cm²·rad/m; SI: m²/(rad/m)]
// over the FRA wavelength band λ ∈ [1.524, 304.8] m, i.e. Ω ∈ [2π/304.8, 2π/1.524] rad/m.
// Band variance, closed form (partial fractions 1/(Ω²(Ω²+Ω_c²)) = (1/Ω² − 1/(Ω²+Ω_c²))/Ω_c²):
//   σ² = ∫ S dΩ = k A_a [ −1/Ω − atan(Ω/Ω_c)/Ω_c ] between Ω_min and Ω_max.
// In time at speed v: f = v Ω / (2π), and the one-sided PSD in Hz is S_f(f) = S(Ω) · 2π / v.
//
// Synthesis (spectral representation, Shinozuka & Deodatis 1991, Appl. Mech. Rev. 44(4)): on the
// FFT grid f_j = j / (N_fft dt), Ω_j = 2π f_j / v, ΔΩ = 2π / (v N_fft dt),
//   y_r(t_n) = Σ_j a_j |H(f_j)| cos(2π j n / N_fft + φ_j),   a_j² / 2 = ∫_{cell j ∩ band} S dΩ,
// with cell j = [Ω_j − ΔΩ/2, Ω_j + ΔΩ/2] (the closed-form antiderivative above, so the cell
// weights sum to the band variance exactly), φ_j independent uniform on [0, 2π) from the seeded
// portable generator (core/random.h: the same record for a seed on every platform), evaluated by
// one inverse FFT (Eigen's unsupported FFT). N_fft is a power of two ≥ the record length and
// large enough that ΔΩ ≤ Ω_min / 64 (so the lowest octave of the band has ≥ 64 lines); the
// record is the first round(duration/dt) + 1 samples of the N_fft-periodic signal.
// The ensemble variance is Σ_j (a_j²/2) |H(f_j)|²; without the low-pass that is σ² exactly. A
// finite record's sample variance scatters around it (the band's longest wavelength, 304.8 m, is
// 7.3 s at 150 km/h).
//
// Low-pass (the seed's 15 Hz): the magnitude of an order-n Butterworth, |H(f)|² = 1 / (1 +
// (f/f_c)^(2n)), applied as a zero-phase gain on each line (the track record is generated ahead
// of the test, so no causality is needed). order 0 or lowpass_hz 0: no filter. The seed does not
// say which filter; order 4 is our default.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

namespace rths::excitation {

struct TrackIrregularitySpec {
  std::uint64_t seed = 1;
  double duration = 60.0;             // s
  double dt = 0.001;                  // s (the seed's 1 ms step)
  double speed = 150.0 / 3.6;         // v (m/s)
  double k = 0.25;                    // FRA constant
  double a_cm2_rad_per_m = 0.0762;    // A_a (cm²·rad/m); FRA class 5 alignment
  double omega_c = 0.8245;            // Ω_c (rad/m)
  double wavelength_min = 1.524;      // m (5 ft)
  double wavelength_max = 304.8;      // m (1000 ft)
  double lowpass_hz = 15.0;           // f_c; 0: no filter
  int lowpass_order = 4;              // n of |H|² = 1/(1 + (f/f_c)^(2n)); 0: no filter

  // Throws rths::ConfigError naming `prefix.<field>`, the value and the allowed range.
  void Validate(std::string_view file = {}, std::string_view prefix = "track") const;
};

// S(Ω) in m²/(rad/m) (SI), 0 outside the wavelength band.
double AlignmentPsd(const TrackIrregularitySpec& spec, double omega) noexcept;
// ∫ S dΩ over [omega_lo, omega_hi] ∩ band, closed form (m²).
double AlignmentPsdIntegral(const TrackIrregularitySpec& spec, double omega_lo,
                            double omega_hi) noexcept;
// The band variance σ² (m²), closed form (no filter).
double AlignmentBandVariance(const TrackIrregularitySpec& spec) noexcept;
// |H(f)|² of the low-pass (1 without one).
double LowpassPowerGain(const TrackIrregularitySpec& spec, double f_hz) noexcept;

struct TrackIrregularity {
  double dt = 0.0;
  std::vector<double> y_r;          // m, y_r[n] at t_n = n dt
  double ensemble_variance = 0.0;   // Σ_j (a_j²/2)|H(f_j)|², m² (with the filter)
  std::size_t nfft = 0;             // FFT length (period of the generated signal, samples)
};

// Deterministic for a spec (seed included). Validates the spec (ConfigError).
TrackIrregularity SynthesizeAlignment(const TrackIrregularitySpec& spec);

}  // namespace rths::excitation
