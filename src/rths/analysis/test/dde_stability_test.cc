#include "rths/analysis/dde_stability.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "rths/analysis/phase_delay.h"
#include "rths/analysis/stability.h"
#include "rths/core/error.h"

namespace rths::analysis {
namespace dde_stability_test {

using Eigen::MatrixXd;

DelaySystem Sdof(const DelayedSdof& s) {
  DelaySystem d;
  d.M = MatrixXd::Constant(1, 1, s.m);
  d.C = MatrixXd::Constant(1, 1, s.c);
  d.K = MatrixXd::Constant(1, 1, s.k);
  d.Cd = MatrixXd::Constant(1, 1, s.c_e);
  d.Kd = MatrixXd::Constant(1, 1, s.k_e);
  return d;
}

void ExpectMatchesClosedForm(const DelayedSdof& s) {
  const CriticalDelay ref = ComputeCriticalDelay(s);  // seed 000 Eq. (19), closed form
  ASSERT_FALSE(ref.delay_independent);
  const DdeStabilityResult r = AnalyzeDelayStability(Sdof(s));
  ASSERT_FALSE(r.stable_for_all_delays);
  EXPECT_NEAR(r.critical_delay_s, ref.tau_s, 1e-6 * ref.tau_s);
  EXPECT_NEAR(r.crossing_frequency_rad_s, ref.omega_rad_s, 1e-6 * ref.omega_rad_s);
  EXPECT_TRUE(r.verified) << r.rightmost_real_below << " " << r.rightmost_real_above;
  ASSERT_EQ(r.modes.size(), 1u);
  EXPECT_EQ(r.limiting_mode, 0);
  EXPECT_NEAR(r.modes[0].result.tau_s, ref.tau_s, 1e-9 * ref.tau_s);
}

TEST(DdeStability, SdofDelayedStiffnessMatchesClosedForm) {
  const double wn = 2.0 * std::numbers::pi * 2.0;
  ExpectMatchesClosedForm({.m = 3.0, .c = 3.0 * 2.0 * 0.05 * wn, .k = 3.0 * 0.3 * wn * wn,
                           .k_e = 3.0 * 0.7 * wn * wn});
}

TEST(DdeStability, SdofDelayedDampingMatchesClosedForm) {
  const double wn = 2.0 * std::numbers::pi * 5.0;
  ExpectMatchesClosedForm({.m = 1.0, .c = 2.0 * 0.01 * wn, .k = wn * wn, .c_e = 2.0 * 0.2 * wn});
}

TEST(DdeStability, SdofDelayedDampingAndStiffnessMatchesClosedForm) {
  const double wn = 2.0 * std::numbers::pi * 17.0;
  ExpectMatchesClosedForm(
      {.m = 0.4, .c = 0.4 * 2.0 * 0.02 * wn, .k = 0.4 * wn * wn, .c_e = 0.4 * 2.0 * 0.3 * wn,
       .k_e = 0.4 * 0.5 * wn * wn});
}

TEST(DdeStability, PureDelayedDampingAnalytic) {
  // m x'' + k x + c_e x'(t - tau) = 0: |k - m w^2| = c_e w and exp(-i w tau) = i (k - m w^2)/(c_e w);
  // the root with k - m w^2 = +c_e w (w below w_n) gives exp(-i w tau) = i, tau = 3 pi / (2 w);
  // the one above w_n gives exp(-i w tau) = -i, tau = pi / (2 w), the smaller.
  const double m = 2.0, k = 800.0, ce = 6.0;
  const double w_hi = (ce + std::sqrt(ce * ce + 4.0 * m * k)) / (2.0 * m);
  const DdeStabilityResult r = AnalyzeDelayStability(Sdof({.m = m, .k = k, .c_e = ce}));
  EXPECT_NEAR(r.crossing_frequency_rad_s, w_hi, 1e-9 * w_hi);
  EXPECT_NEAR(r.critical_delay_s, 0.5 * std::numbers::pi / w_hi, 1e-9 / w_hi);
  EXPECT_TRUE(r.verified);
}

// Two uncoupled SDOFs written in a non-modal, non-orthogonal coordinate system x = T q: the
// roots are unchanged, so the coupled critical delay is the smaller closed-form one.
TEST(DdeStability, TransformedUncoupledSystemGivesSmallerClosedForm) {
  const double w1 = 2.0 * std::numbers::pi * 1.5, w2 = 2.0 * std::numbers::pi * 6.0;
  const DelayedSdof a{.m = 1.0, .c = 2 * 0.02 * w1, .k = 0.6 * w1 * w1, .k_e = 0.4 * w1 * w1};
  const DelayedSdof b{.m = 1.0, .c = 2 * 0.01 * w2, .k = w2 * w2, .c_e = 2 * 0.15 * w2};
  const CriticalDelay ca = ComputeCriticalDelay(a), cb = ComputeCriticalDelay(b);
  DelaySystem q;
  q.M = MatrixXd::Identity(2, 2);
  q.C = (Eigen::Vector2d(a.c, b.c)).asDiagonal();
  q.K = (Eigen::Vector2d(a.k, b.k)).asDiagonal();
  q.Cd = (Eigen::Vector2d(a.c_e, b.c_e)).asDiagonal();
  q.Kd = (Eigen::Vector2d(a.k_e, b.k_e)).asDiagonal();
  MatrixXd t(2, 2);
  t << 1.0, 0.3, -0.7, 2.0;
  const MatrixXd ti = t.inverse();
  DelaySystem x;  // T^-T (.) T^-1 keeps M symmetric
  x.M = ti.transpose() * q.M * ti;
  x.C = ti.transpose() * q.C * ti;
  x.K = ti.transpose() * q.K * ti;
  x.Cd = ti.transpose() * q.Cd * ti;
  x.Kd = ti.transpose() * q.Kd * ti;
  const DdeStabilityResult r = AnalyzeDelayStability(x);
  const double ref = std::min(ca.tau_s, cb.tau_s);
  const double wref = ca.tau_s < cb.tau_s ? ca.omega_rad_s : cb.omega_rad_s;
  EXPECT_NEAR(r.critical_delay_s, ref, 1e-6 * ref);
  EXPECT_NEAR(r.crossing_frequency_rad_s, wref, 1e-6 * wref);
  EXPECT_TRUE(r.verified);
  // Crossings of both subsystems found.
  EXPECT_GE(r.crossings.size(), 2u);
  EXPECT_EQ(r.crossing_mode, ca.tau_s < cb.tau_s ? 0 : 1);  // modes sorted by frequency
  EXPECT_GT(r.crossing_mode_share, 1.0 - 1e-9);
  // The modal decomposition of (K, M) recovers the two subsystems exactly here (K, M diagonal
  // in q, the modes are q-coordinates up to scale), so the per-mode limits equal the closed forms.
  ASSERT_EQ(r.modes.size(), 2u);
  EXPECT_LT(r.max_modal_coupling, 1e-6);
  const int lim = r.limiting_mode;
  ASSERT_GE(lim, 0);
  EXPECT_NEAR(r.modes[lim].result.tau_s, ref, 1e-9 * ref);
}

// Three-storey shear frame, delayed viscous + elastic specimen between ground and floor 1:
// genuinely coupled (modal coupling ~ 1). Verified by the spectral rightmost root and by the
// characteristic determinant at the crossing.
DelaySystem ShearFrame() {
  DelaySystem s;
  const double m = 1000.0, k = 1.2e6, c = 800.0;
  s.M = m * MatrixXd::Identity(3, 3);
  s.K.resize(3, 3);
  s.K << 2 * k, -k, 0, -k, 2 * k, -k, 0, -k, k;
  s.C = (c / k) * s.K;
  s.Cd = MatrixXd::Zero(3, 3);
  s.Kd = MatrixXd::Zero(3, 3);
  s.Cd(0, 0) = 2.5e4;
  s.Kd(0, 0) = 6.0e5;
  return s;
}

TEST(DdeStability, CoupledShearFrameVerifiedBySpectralRoots) {
  const DelaySystem s = ShearFrame();
  const DdeStabilityResult r = AnalyzeDelayStability(s);
  ASSERT_FALSE(r.stable_for_all_delays);
  EXPECT_TRUE(r.verified) << r.rightmost_real_below << " " << r.rightmost_real_above;
  EXPECT_LT(r.rightmost_real_below, 0.0);
  EXPECT_GT(r.rightmost_real_above, 0.0);
  EXPECT_GT(r.max_modal_coupling, 0.5);
  const std::complex<double> iw(0.0, r.crossing_frequency_rad_s);
  const double scale = std::abs(CharacteristicDeterminant(s, std::complex<double>(0.0, 1e-3), 0.0));
  EXPECT_LT(std::abs(CharacteristicDeterminant(s, iw, r.critical_delay_s)), 1e-8 * scale);
  // At tau_c the rightmost spectral root sits on the imaginary axis at the crossing frequency.
  const auto roots = SpectralRoots(s, r.critical_delay_s, 30);
  EXPECT_NEAR(roots.front().real(), 0.0, 1e-6 * r.crossing_frequency_rad_s);
  EXPECT_NEAR(std::abs(roots.front().imag()), r.crossing_frequency_rad_s,
              1e-6 * r.crossing_frequency_rad_s);
  std::printf("shear frame: coupled tau_c = %.6g ms at %.6g rad/s; modes:", 1e3 * r.critical_delay_s,
              r.crossing_frequency_rad_s);
  for (const auto& m : r.modes) std::printf(" [%d] %.6g ms", m.index, 1e3 * m.result.tau_s);
  std::printf(" (limiting mode %d, coupling %.3g; crossing mode %d share %.3f)\n", r.limiting_mode,
              r.max_modal_coupling, r.crossing_mode, r.crossing_mode_share);
  // Near the third natural frequency (62.4 rad/s): the crossing is the third mode's.
  EXPECT_EQ(r.crossing_mode, 2);
}

// Eight modes (blade-like: 1.2 ... 33 Hz, 1 % damping) with a delayed damper of rank one
// acting through a fixed participation vector b: strongly coupled, the coupled limit differs
// from the decoupled one and is confirmed by the spectral roots.
TEST(DdeStability, EightModeRankOneDamperVerified) {
  const double f[8] = {1.2, 3.5, 6.1, 9.8, 14.0, 19.0, 25.0, 33.0};
  const double b[8] = {0.9, -0.6, 0.7, -0.8, 0.3, 0.1, -0.5, 0.2};
  DelaySystem s;
  s.M = MatrixXd::Identity(8, 8);
  s.K = MatrixXd::Zero(8, 8);
  s.C = MatrixXd::Zero(8, 8);
  for (int i = 0; i < 8; ++i) {
    const double w = 2.0 * std::numbers::pi * f[i];
    s.K(i, i) = w * w;
    s.C(i, i) = 2.0 * 0.01 * w;
  }
  const Eigen::Map<const Eigen::VectorXd> bv(b, 8);
  s.Cd = 1.5 * bv * bv.transpose();
  s.Kd = 400.0 * bv * bv.transpose();
  const DdeStabilityResult r = AnalyzeDelayStability(s);
  ASSERT_FALSE(r.stable_for_all_delays);
  EXPECT_TRUE(r.verified) << r.rightmost_real_below << " " << r.rightmost_real_above;
  const std::complex<double> iw(0.0, r.crossing_frequency_rad_s);
  const double scale = std::abs(CharacteristicDeterminant(s, std::complex<double>(0.0, 1e-3), 0.0));
  EXPECT_LT(std::abs(CharacteristicDeterminant(s, iw, r.critical_delay_s)), 1e-8 * scale);
  ASSERT_GE(r.limiting_mode, 0);
  std::printf("eight modes: coupled tau_c = %.6g ms at %.6g rad/s (mode %d), decoupled %.6g ms (mode %d)\n",
              1e3 * r.critical_delay_s, r.crossing_frequency_rad_s, r.crossing_mode + 1,
              1e3 * r.modes[r.limiting_mode].result.tau_s, r.limiting_mode + 1);
}

TEST(DdeStability, ChebyshevRootsConvergeSpectrally) {
  // Characteristic root at the closed-form critical delay is exactly i w_c.
  const double wn = 2.0 * std::numbers::pi * 2.0;
  const DelayedSdof sd{.m = 1.0, .c = 2 * 0.05 * wn, .k = 0.3 * wn * wn, .k_e = 0.7 * wn * wn};
  const CriticalDelay cd = ComputeCriticalDelay(sd);
  const DelaySystem s = Sdof(sd);
  double prev = 1e300;
  for (int nn : {2, 3, 4, 6}) {
    const auto roots = SpectralRoots(s, cd.tau_s, nn);
    const double err = std::abs(std::complex<double>(roots.front().real(),
                                                     std::abs(roots.front().imag())) -
                                std::complex<double>(0.0, cd.omega_rad_s));
    EXPECT_LT(err, prev);
    prev = err;
  }
  EXPECT_LT(prev, 1e-4 * cd.omega_rad_s);
  const auto roots = SpectralRoots(s, cd.tau_s, 16);
  EXPECT_LT(std::abs(std::complex<double>(roots.front().real(), std::abs(roots.front().imag())) -
                     std::complex<double>(0.0, cd.omega_rad_s)),
            1e-9 * cd.omega_rad_s);
}

TEST(DdeStability, DelayIndependentCase) {
  const DdeStabilityResult r = AnalyzeDelayStability(Sdof({.m = 2.0, .c = 3.0, .k = 400.0, .c_e = 2.5}));
  EXPECT_TRUE(r.stable_for_all_delays);
  EXPECT_TRUE(std::isinf(r.critical_delay_s));
  EXPECT_TRUE(r.modes[0].result.delay_independent);
  EXPECT_EQ(r.crossing_mode, -1);
  EXPECT_TRUE(r.crossings.empty());
  const DelaySystem s = Sdof({.m = 2.0, .c = 3.0, .k = 400.0, .c_e = 2.5});
  for (double tau : {0.01, 0.1, 1.0}) EXPECT_LT(RightmostRealPart(s, tau, 60), 0.0) << tau;
}

TEST(DdeStability, BadInputsNameTheMatrix) {
  DelaySystem s = ShearFrame();
  s.Kd = MatrixXd::Zero(2, 2);
  EXPECT_THAT([&] { AnalyzeDelayStability(s); },
              testing::ThrowsMessage<ConfigError>(testing::HasSubstr("key 'Kd' = 2x2")));
  s = ShearFrame();
  s.M(0, 1) = 5.0;
  EXPECT_THAT([&] { AnalyzeDelayStability(s); },
              testing::ThrowsMessage<ConfigError>(testing::HasSubstr("symmetric")));
  s = ShearFrame();
  s.Kd(0, 0) = -5e6;
  EXPECT_THAT([&] { AnalyzeDelayStability(s); },
              testing::ThrowsMessage<ConfigError>(testing::HasSubstr("not stable without delay")));
}

// Seed 000 Sec. 4: lead of the inverse nominal model and of the reduced-accuracy one at 3.5 Hz.
TEST(PhaseDelay, Seed000CompensatorsAt3p5Hz) {
  const double w = 2.0 * std::numbers::pi * 3.5;
  const double nominal = PhaseDelay({.num = {1.0, 169.3}, .den = {166.5}}, w);
  const double reduced = PhaseDelay({.num = {1.0, 245.0}, .den = {241.0}}, w);
  EXPECT_NEAR(nominal, -5.87e-3, 0.05e-3);  // lead: negative delay
  EXPECT_NEAR(reduced, -4.07e-3, 0.05e-3);
  EXPECT_NEAR(reduced - nominal, 1.8e-3, 0.05e-3);
  std::printf("phase lead at 3.5 Hz: %.4f ms, %.4f ms, difference %.4f ms\n", -1e3 * nominal,
              -1e3 * reduced, 1e3 * (reduced - nominal));
}

TEST(PhaseDelay, UnwrappedBeyondPiAndPureGain) {
  // 1/(s + 1)^4 at w = 10: phase -4 atan(10) < -pi (unwrapped, not folded).
  const TransferFunction g{.num = {1.0}, .den = {1.0, 4.0, 6.0, 4.0, 1.0}};
  EXPECT_NEAR(PhaseDelay(g, 10.0), 4.0 * std::atan(10.0) / 10.0, 1e-12);
  EXPECT_NEAR(std::arg(Evaluate(g, {0.0, 10.0})), std::remainder(-4.0 * std::atan(10.0), 2 * std::numbers::pi), 1e-12);
  // A first-order lag 1/(T s + 1) delays low frequencies by T.
  EXPECT_NEAR(PhaseDelay({.num = {1.0}, .den = {0.01, 1.0}}, 1e-3), 0.01, 1e-9);
  EXPECT_THAT([] { PhaseDelay({.num = {0.0}, .den = {1.0}}, 1.0); },
              testing::ThrowsMessage<ConfigError>(testing::HasSubstr("key 'num'")));
}

}  // namespace dde_stability_test
}  // namespace rths::analysis
