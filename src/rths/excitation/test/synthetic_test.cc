#include "rths/excitation/synthetic.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "rths/core/units.h"
#include "rths/excitation/test/test_util.h"

namespace rths::excitation {
namespace synthetic_test {

using test::ExpectConfigError;
constexpr double kG = units::kStandardGravity;
constexpr double kPi = std::numbers::pi;

// Reference outputs of splitmix64 and xoshiro256** (seeded by splitmix64), computed with an
// independent Python transcription of Vigna's reference C code; splitmix64(0) -> e220a8397b1dcdaf
// is also the value published with the reference implementation.
TEST(Random, SplitMix64MatchesReference) {
  SplitMix64 sm(0);
  EXPECT_EQ(sm.Next(), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(sm.Next(), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(sm.Next(), 0x06c45d188009454fULL);
}

TEST(Random, Xoshiro256StarStarMatchesReference) {
  Xoshiro256StarStar a(0);
  EXPECT_EQ(a.Next(), 0x99ec5f36cb75f2b4ULL);
  EXPECT_EQ(a.Next(), 0xbf6e1f784956452aULL);
  EXPECT_EQ(a.Next(), 0x1a5f849d4933e6e0ULL);
  EXPECT_EQ(a.Next(), 0x6aa594f1262d2d2cULL);
  Xoshiro256StarStar b(42);
  EXPECT_EQ(b.Next(), 0x15780b2e0c2ec716ULL);
  EXPECT_EQ(b.Next(), 0x6104d9866d113a7eULL);
}

TEST(Random, BoxMullerMoments) {
  NormalSource z(123);
  constexpr int kN = 400000;
  double m1 = 0, m2 = 0, m4 = 0;
  for (int i = 0; i < kN; ++i) {
    const double v = z.Next();
    m1 += v;
    m2 += v * v;
    m4 += v * v * v * v;
  }
  m1 /= kN;
  m2 /= kN;
  m4 /= kN;
  // Standard errors: 1/sqrt(N) = 0.0016, sqrt(2/N) = 0.0022, sqrt(96/N) = 0.015.
  EXPECT_NEAR(m1, 0.0, 0.007);
  EXPECT_NEAR(m2, 1.0, 0.01);
  EXPECT_NEAR(m4, 3.0, 0.06);
}

TEST(Synthetic, DefaultsAreElCentroLikeAndHitThePga) {
  const SyntheticSpec spec;
  EXPECT_EQ(spec.omega_g, 15.6);
  EXPECT_EQ(spec.zeta_g, 0.6);
  const GroundMotion m = GenerateSynthetic(spec);
  ASSERT_EQ(m.size(), 8001u);  // 40 s at 0.005 s, both ends
  EXPECT_DOUBLE_EQ(m.dt, 0.005);
  EXPECT_DOUBLE_EQ(m.duration(), 40.0);
  EXPECT_EQ(m.pga, 0.35 * kG);
  double peak = 0.0;
  for (double a : m.accel) peak = std::max(peak, std::abs(a));
  EXPECT_DOUBLE_EQ(peak, 0.35 * kG);
  EXPECT_EQ(m.accel[0], 0.0);  // the envelope starts at zero
  // The peak falls in or near the strong phase of the envelope (t1 = 2 s, t2 = 12 s).
  EXPECT_GT(m.pga_time, 0.5);
  EXPECT_LT(m.pga_time, 20.0);
  EXPECT_NE(m.source.find("Kanai-Tajimi"), std::string::npos) << m.source;
}

TEST(Synthetic, SameSeedSameSamplesDifferentSeedsDiffer) {
  SyntheticSpec spec;
  spec.seed = 2026;
  const GroundMotion a = GenerateSynthetic(spec);
  const GroundMotion b = GenerateSynthetic(spec);
  EXPECT_EQ(a.accel, b.accel);  // bit for bit
  spec.seed = 2027;
  const GroundMotion c = GenerateSynthetic(spec);
  ASSERT_EQ(c.size(), a.size());
  double ab = 0, aa = 0, cc = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    ab += a.accel[k] * c.accel[k];
    aa += a.accel[k] * a.accel[k];
    cc += c.accel[k] * c.accel[k];
  }
  EXPECT_NE(a.accel, c.accel);
  EXPECT_LT(std::abs(ab) / std::sqrt(aa * cc), 0.2);  // independent realisations
}

// The Kanai-Tajimi (and Clough-Penzien) PSD, written out here independently of the library.
double TheoryPsd(double s0, double wg, double zg, bool cp, double wf, double zf, double w) {
  const double num = std::pow(wg, 4) + 4 * zg * zg * wg * wg * w * w;
  const double den = std::pow(wg * wg - w * w, 2) + 4 * zg * zg * wg * wg * w * w;
  double s = s0 * num / den;
  if (cp) {
    s *= std::pow(w, 4) / (std::pow(wf * wf - w * w, 2) + 4 * zf * zf * wf * wf * w * w);
  }
  return s;
}

struct Band {
  double omega;     // rad/s, band centre
  double measured;  // averaged periodogram, two-sided
  double theory;
};

// Welch estimate (Hann window, 4096-sample segments) of the two-sided PSD of the stationary
// part, averaged over seeds, in 5-bin bands around each target frequency. With 64 seeds x 16
// segments the band averages scatter by about 2 % (measured: 0.98..1.02 for Kanai-Tajimi), so
// a 10 % tolerance is a 4-5 sigma bound that still catches a wrong level or shape.
std::vector<Band> MeasurePsd(SyntheticSpec spec, const std::vector<double>& targets) {
  constexpr int kN = 4096;
  constexpr int kSegments = 16;
  constexpr int kSeeds = 64;
  constexpr double kSettle = 10.0;  // s, discarded filter start-up
  spec.envelope.shape = EnvelopeShape::kConstant;
  spec.pga = 0.0;
  spec.s0 = 2.0e-3;
  spec.duration = kSettle + kSegments * kN * spec.dt;
  const double dw = 2 * kPi / (kN * spec.dt);
  std::vector<double> window(kN);
  double u = 0.0;
  for (int k = 0; k < kN; ++k) {
    window[k] = 0.5 * (1.0 - std::cos(2 * kPi * k / kN));
    u += window[k] * window[k];
  }
  std::vector<Band> bands;
  std::vector<std::vector<int>> bins;
  for (double w : targets) {
    const int j0 = static_cast<int>(std::lround(w / dw));
    bands.push_back({w, 0.0, 0.0});
    bins.push_back({j0 - 2, j0 - 1, j0, j0 + 1, j0 + 2});
  }
  // Twiddles per bin.
  std::vector<std::vector<std::vector<std::complex<double>>>> tw(targets.size());
  for (std::size_t b = 0; b < targets.size(); ++b) {
    for (int j : bins[b]) {
      std::vector<std::complex<double>> e(kN);
      for (int k = 0; k < kN; ++k) e[k] = std::polar(window[k], -2 * kPi * j * k / kN);
      tw[b].push_back(std::move(e));
    }
  }
  const std::size_t start = static_cast<std::size_t>(std::lround(kSettle / spec.dt));
  for (int seed = 1; seed <= kSeeds; ++seed) {
    spec.seed = static_cast<std::uint64_t>(seed);
    const GroundMotion m = GenerateSynthetic(spec);
    for (int s = 0; s < kSegments; ++s) {
      const double* a = m.accel.data() + start + static_cast<std::size_t>(s) * kN;
      for (std::size_t b = 0; b < targets.size(); ++b) {
        for (const auto& e : tw[b]) {
          std::complex<double> x = 0.0;
          for (int k = 0; k < kN; ++k) x += a[k] * e[k];
          bands[b].measured += spec.dt / (2 * kPi * u) * std::norm(x);
        }
      }
    }
  }
  for (std::size_t b = 0; b < targets.size(); ++b) {
    bands[b].measured /= kSeeds * kSegments * 5.0;
    for (int j : bins[b]) {
      const double w = j * dw;
      // Zero-order-hold noise: the sampled spectrum carries sinc^2(w dt / 2).
      const double x = w * spec.dt / 2;
      const double hold = x == 0.0 ? 1.0 : std::pow(std::sin(x) / x, 2);
      bands[b].theory += hold *
                         TheoryPsd(spec.s0, spec.omega_g, spec.zeta_g, spec.high_pass, spec.omega_f,
                                   spec.zeta_f, w) /
                         5.0;
    }
  }
  return bands;
}

TEST(Synthetic, StationaryPsdMatchesKanaiTajimi) {
  SyntheticSpec spec;
  const auto bands = MeasurePsd(spec, {1.0, 8.0, 15.6, 30.0, 60.0});
  for (const Band& b : bands) {
    RecordProperty(fmt::format("kt_w{}", b.omega), fmt::format("{:.4f}", b.measured / b.theory));
    EXPECT_NEAR(b.measured / b.theory, 1.0, 0.1) << "omega " << b.omega;
  }
  // The shape in one number: S(omega_g) / S(~0) = (1 + 4 zeta^2) / (4 zeta^2) = 1.694.
  const double ratio = bands[2].measured / bands[0].measured;
  const double expected =
      TheoryPsd(1, 15.6, 0.6, false, 0, 0, 15.6) / TheoryPsd(1, 15.6, 0.6, false, 0, 0, 1.0);
  EXPECT_NEAR(expected, (1 + 4 * 0.36) / (4 * 0.36), 0.02);
  EXPECT_NEAR(ratio / expected, 1.0, 0.1);
  // The library's own formula agrees with the one above.
  EXPECT_NEAR(StationaryPsd(spec, 15.6) / StationaryPsd(spec, 0.0), (1 + 4 * 0.36) / (4 * 0.36),
              1e-12);
}

TEST(Synthetic, CloughPenzienHighPassRemovesLowFrequencies) {
  SyntheticSpec spec;
  spec.high_pass = true;
  const auto bands = MeasurePsd(spec, {0.8, 1.5, 4.0, 15.6, 40.0});
  for (const Band& b : bands) {
    RecordProperty(fmt::format("cp_w{}", b.omega), fmt::format("{:.4f}", b.measured / b.theory));
    EXPECT_NEAR(b.measured / b.theory, 1.0, 0.1) << "omega " << b.omega;
  }
  EXPECT_LT(bands[0].measured, 0.2 * bands[3].measured);
}

TEST(Synthetic, EnvelopeShapes) {
  EnvelopeSpec tr;  // t1 = 2, t2 = 12, c = 0.2
  EXPECT_EQ(EnvelopeAt(tr, 40, -1.0), 0.0);
  EXPECT_DOUBLE_EQ(EnvelopeAt(tr, 40, 1.0), 0.25);
  EXPECT_DOUBLE_EQ(EnvelopeAt(tr, 40, 2.0), 1.0);
  EXPECT_DOUBLE_EQ(EnvelopeAt(tr, 40, 12.0), 1.0);
  EXPECT_DOUBLE_EQ(EnvelopeAt(tr, 40, 17.0), std::exp(-1.0));
  EnvelopeSpec sh;
  sh.shape = EnvelopeShape::kSaragoniHart;
  const double duration = 30.0;
  double peak = 0.0, t_peak = 0.0;
  for (int k = 0; k <= 30000; ++k) {
    const double t = k * 1e-3;
    const double e = EnvelopeAt(sh, duration, t);
    if (e > peak) {
      peak = e;
      t_peak = t;
    }
  }
  EXPECT_NEAR(peak, 1.0, 1e-9);
  EXPECT_NEAR(t_peak, sh.epsilon * duration, 1e-3);
  EXPECT_NEAR(EnvelopeAt(sh, duration, duration), sh.eta, 1e-12);
  EXPECT_EQ(EnvelopeAt(sh, duration, 0.0), 0.0);

  // The envelope shapes the realised intensity: mean square over seeds in the plateau vs the
  // tail follows e(t)^2: dividing the tail by e^2 gives back the plateau's level.
  SyntheticSpec spec;
  spec.pga = 0.0;
  spec.s0 = 1.0;
  double plateau = 0, tail = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    spec.seed = seed;
    const GroundMotion m = GenerateSynthetic(spec);
    for (std::size_t k = 0; k < m.size(); ++k) {
      const double t = m.times[k];
      if (t >= 3.0 && t < 12.0) plateau += m.accel[k] * m.accel[k];
      if (t >= 14.0 && t < 23.0) {
        const double e = EnvelopeAt(spec.envelope, spec.duration, t);
        tail += m.accel[k] * m.accel[k] / (e * e);
      }
    }
  }
  EXPECT_NEAR(tail / plateau, 1.0, 0.1);
}

TEST(Synthetic, SaragoniHartMotion) {
  SyntheticSpec spec;
  spec.envelope.shape = EnvelopeShape::kSaragoniHart;
  spec.duration = 30.0;
  const GroundMotion m = GenerateSynthetic(spec);
  EXPECT_EQ(m.pga, spec.pga);
  EXPECT_NE(m.source.find("Saragoni-Hart"), std::string::npos);
}

TEST(SyntheticErrors, OutOfRangeParametersNameTheirKey) {
  auto bad = [](auto edit, std::string key) {
    SyntheticSpec s;
    edit(s);
    ExpectConfigError([&] { GenerateSynthetic(s); }, {"'" + key + "'", "allowed"});
  };
  bad([](SyntheticSpec& s) { s.duration = 0.0; }, "duration");
  bad([](SyntheticSpec& s) { s.dt = -0.01; }, "dt");
  bad([](SyntheticSpec& s) { s.dt = 50.0; }, "dt");
  bad([](SyntheticSpec& s) { s.omega_g = 0.0; }, "omega_g");
  bad([](SyntheticSpec& s) { s.zeta_g = NAN; }, "zeta_g");
  bad(
      [](SyntheticSpec& s) {
        s.high_pass = true;
        s.omega_f = -1.0;
      },
      "omega_f");
  bad(
      [](SyntheticSpec& s) {
        s.high_pass = true;
        s.zeta_f = 0.0;
      },
      "zeta_f");
  bad([](SyntheticSpec& s) { s.pga = -1.0; }, "pga");
  bad([](SyntheticSpec& s) { s.pga = 0.0; }, "s0");
  bad([](SyntheticSpec& s) { s.envelope.rise_time = 0.0; }, "envelope.rise_time");
  bad([](SyntheticSpec& s) { s.envelope.plateau_end = 1.0; }, "envelope.plateau_end");
  bad([](SyntheticSpec& s) { s.envelope.decay_rate = -0.1; }, "envelope.decay_rate");
  bad(
      [](SyntheticSpec& s) {
        s.envelope.shape = EnvelopeShape::kSaragoniHart;
        s.envelope.epsilon = 1.0;
      },
      "envelope.epsilon");
  bad(
      [](SyntheticSpec& s) {
        s.envelope.shape = EnvelopeShape::kSaragoniHart;
        s.envelope.eta = 0.0;
      },
      "envelope.eta");
}

}  // namespace synthetic_test
}  // namespace rths::excitation
