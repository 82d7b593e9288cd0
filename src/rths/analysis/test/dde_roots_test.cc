// The fast verification of dde_stability.h (dde_roots.h) against independent references: the full
// dense Chebyshev collocation spectrum (SpectralRoots), closed forms, and polynomial root counts.
#include "rths/analysis/dde_roots.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "rths/analysis/dde_stability.h"
#include "rths/analysis/stability.h"

namespace rths::analysis {
namespace dde_roots_test {

using Eigen::MatrixXd;
using Complex = std::complex<double>;

// Roots with Re s > x among the dense collocation roots whose |Im s| the collocation resolves.
int DenseCount(const std::vector<Complex>& roots, double x) {
  int c = 0;
  for (Complex z : roots) c += z.real() > x ? 1 : 0;
  return c;
}

// Deterministic pseudo-random numbers in [-1, 1] (a fixed LCG: the test must not depend on a
// library's generator).
struct Lcg {
  unsigned long long state;
  double operator()() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / static_cast<double>(1ULL << 53) * 2.0 - 1.0;
  }
};

// n DOF: M SPD and non-diagonal, K SPD, Rayleigh-like C plus a skew part, delayed Cd and Kd of
// rank two (a specimen acting through two directions), scaled by `gain`.
DelaySystem RandomSystem(int n, unsigned long long seed, double gain, double f_scale_hz) {
  Lcg r{seed};
  MatrixXd a(n, n), b(n, n), u(n, 2);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      a(i, j) = r();
      b(i, j) = r();
    }
    u(i, 0) = r();
    u(i, 1) = r();
  }
  DelaySystem s;
  s.M = a * a.transpose() + n * MatrixXd::Identity(n, n);
  const double w = 2.0 * std::numbers::pi * f_scale_hz;
  s.K = w * w * (b * b.transpose() + 0.5 * MatrixXd::Identity(n, n));
  s.C = 0.02 / w * s.K + 0.01 * w * s.M + 0.05 * w * (b - b.transpose());
  s.Cd = gain * 0.3 * w * u * u.transpose();
  s.Kd = gain * 0.2 * w * w * u * u.transpose();
  return s;
}

// (i) The fast verification and the full dense collocation agree on the rightmost root, below
// (stable) and above (unstable) the critical delay, and on the number of right-half-plane roots.
void ExpectAgreesWithDenseCollocation(const DelaySystem& s, int dense_nodes) {
  const DdeStabilityResult r = AnalyzeDelayStability(s);
  ASSERT_FALSE(r.stable_for_all_delays);
  ASSERT_TRUE(r.verified) << r.rightmost_real_below << " " << r.rightmost_real_above;
  EXPECT_TRUE(r.rightmost_certified);
  EXPECT_FALSE(r.missed_by_crossing_search);
  const double m = DdeStabilityOptions{}.verify_margin;
  const double taus[2] = {r.critical_delay_s * (1 - m), r.critical_delay_s * (1 + m)};
  const double fast[2] = {r.rightmost_real_below, r.rightmost_real_above};
  const int counts[2] = {r.roots_right_half_plane_below, r.roots_right_half_plane_above};
  for (int k = 0; k < 2; ++k) {
    const auto dense = SpectralRoots(s, taus[k], dense_nodes);
    const double scale = std::abs(dense.front());
    EXPECT_NEAR(fast[k], dense.front().real(), 1e-7 * scale) << "tau " << taus[k];
    EXPECT_EQ(counts[k], DenseCount(dense, 0.0)) << "tau " << taus[k];
  }
  EXPECT_EQ(r.roots_right_half_plane_below, 0);
  EXPECT_LT(r.collocation_deviation, 1e-8);
}

TEST(DdeRoots, FastCheckAgreesWithDenseCollocationRandomThreeDof) {
  ExpectAgreesWithDenseCollocation(RandomSystem(3, 17, 1.0, 2.0), 60);
}

TEST(DdeRoots, FastCheckAgreesWithDenseCollocationRandomFourDof) {
  ExpectAgreesWithDenseCollocation(RandomSystem(4, 123, 0.6, 5.0), 50);
}

// The regime of a stiff blade: 8 modes 12 ... 480 Hz, a delayed damper of rank one, a crossing of
// hundreds of rad/s at a delay of milliseconds.
TEST(DdeRoots, FastCheckAgreesWithDenseCollocationEightModesFastCrossing) {
  const double f[8] = {12.0, 35.0, 61.0, 98.0, 140.0, 190.0, 250.0, 480.0};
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
  s.Cd = 60.0 * bv * bv.transpose();
  const DdeStabilityResult r = AnalyzeDelayStability(s);
  ASSERT_FALSE(r.stable_for_all_delays);
  EXPECT_GT(r.crossing_frequency_rad_s, 100.0);
  EXPECT_LT(r.critical_delay_s, 0.02);
  ExpectAgreesWithDenseCollocation(s, 30);
}

// (ii) A crossing the search "missed": two uncoupled SDOFs in non-modal coordinates, the
// prediction given only the later crossing (subsystem b). At b's delay, subsystem a's roots are
// already in the right half-plane; the count finds them, and the rightmost real part is located
// by bisection, matching the dense collocation. The Newton root of the given crossing alone is
// in the left half-plane, so a check of the predicted root only would pass.
TEST(DdeRoots, CatchesARootTheCrossingSearchMissed) {
  const double w1 = 2.0 * std::numbers::pi * 1.5, w2 = 2.0 * std::numbers::pi * 6.0;
  const DelayedSdof a{.m = 1.0, .c = 2 * 0.02 * w1, .k = 0.6 * w1 * w1, .k_e = 0.4 * w1 * w1};
  const DelayedSdof b{.m = 1.0, .c = 2 * 0.01 * w2, .k = w2 * w2, .c_e = 2 * 0.15 * w2};
  const CriticalDelay ca = ComputeCriticalDelay(a), cb = ComputeCriticalDelay(b);
  ASSERT_LT(ca.tau_s, 0.9 * cb.tau_s);
  MatrixXd t(2, 2);
  t << 1.0, 0.3, -0.7, 2.0;
  const MatrixXd ti = t.inverse();
  auto both = [&](double xa, double xb) {
    return MatrixXd(ti.transpose() * Eigen::Vector2d(xa, xb).asDiagonal() * ti);
  };
  DelaySystem s;
  s.M = both(a.m, b.m);
  s.C = both(a.c, b.c);
  s.K = both(a.k, b.k);
  s.Cd = both(a.c_e, b.c_e);
  s.Kd = both(a.k_e, b.k_e);

  DdeStabilityResult wrong;  // the incomplete prediction: b's crossing only
  wrong.critical_delay_s = cb.tau_s;
  wrong.crossing_frequency_rad_s = cb.omega_rad_s;
  wrong.crossings = {{cb.omega_rad_s, cb.tau_s}};
  VerifyDelayPrediction(s, wrong);
  EXPECT_FALSE(wrong.verified);
  EXPECT_TRUE(wrong.missed_by_crossing_search);
  EXPECT_TRUE(wrong.rightmost_by_bisection);  // no guess led to a's roots
  const double tau_b = cb.tau_s * (1 - DdeStabilityOptions{}.verify_margin);
  const auto dense = SpectralRoots(s, tau_b, 60);
  ASSERT_GT(dense.front().real(), 0.0);  // the reference: unstable below the "predicted" delay
  EXPECT_EQ(wrong.roots_right_half_plane_below, DenseCount(dense, 0.0));
  EXPECT_GE(wrong.roots_right_half_plane_below, 2);
  EXPECT_NEAR(wrong.rightmost_real_below, dense.front().real(), 1e-5 * std::abs(dense.front()));
  EXPECT_LT(RefineRoot(s, tau_b, Complex(0.0, cb.omega_rad_s)).s.real(), 0.0);

  // The complete prediction passes, and gives a's delay.
  const DdeStabilityResult right = AnalyzeDelayStability(s);
  EXPECT_TRUE(right.verified);
  EXPECT_FALSE(right.missed_by_crossing_search);
  EXPECT_NEAR(right.critical_delay_s, ca.tau_s, 1e-6 * ca.tau_s);
}

// The rightmost root below tau_c need not be the crossing one: a lightly damped mode without a
// delayed term (roots -c/2 +- i sqrt(k - c^2/4) exactly) sits closer to the axis than the
// crossing root at 0.99 tau_c (Re s = -1.9e-3 1/s). It is found (from its modal guess) and reported exactly.
TEST(DdeRoots, RightmostRootBelowIsALightlyDampedModeThatDoesNotCross) {
  const double w1 = 2.0 * std::numbers::pi * 1.5, w2 = 2.0 * std::numbers::pi * 40.0;
  const double c2 = 2.0 * 1e-6 * w2;  // zeta = 1e-6: Re s = -c2/2 = -2.5e-4 1/s
  DelaySystem s;
  s.M = MatrixXd::Identity(2, 2);
  s.C = (Eigen::Vector2d(2 * 0.02 * w1, c2)).asDiagonal();
  s.K = (Eigen::Vector2d(0.6 * w1 * w1, w2 * w2)).asDiagonal();
  s.Kd = (Eigen::Vector2d(0.4 * w1 * w1, 0.0)).asDiagonal();
  const DdeStabilityResult r = AnalyzeDelayStability(s);
  ASSERT_FALSE(r.stable_for_all_delays);
  EXPECT_TRUE(r.verified);
  EXPECT_FALSE(r.missed_by_crossing_search);
  EXPECT_FALSE(r.rightmost_by_bisection);
  EXPECT_NEAR(r.rightmost_real_below, -0.5 * c2, 1e-9 * w2);
  EXPECT_NEAR(std::abs(r.rightmost_root_below.imag()), std::sqrt(w2 * w2 - 0.25 * c2 * c2), 1e-9 * w2);
  EXPECT_EQ(r.roots_right_half_plane_below, 0);
  EXPECT_EQ(r.roots_right_half_plane_above, 2);
}

// (iii) The scalar DDE x' = a x + b x(t - tau), b < -|a|: tau* = acos(-a/b) / sqrt(b^2 - a^2) at
// w = sqrt(b^2 - a^2) (Hayes 1950). Written as the second-order system of dde_stability.h by
// multiplying its characteristic function by (s + p), p > 0 (an extra root at -p that never
// crosses): s^2 + (p - a) s - p a - b (s + p) e^{-s tau}, i.e. M = 1, C = p - a, K = -p a,
// Cd = -b, Kd = -b p. The result must not depend on p.
TEST(DdeRoots, ScalarFirstOrderDdeClosedFormCriticalDelay) {
  for (auto [av, bv] : {std::pair{-1.0, -2.0}, std::pair{0.5, -3.0}, std::pair{-20.0, -150.0}}) {
    const double w = std::sqrt(bv * bv - av * av);
    const double tau = std::acos(-av / bv) / w;
    for (double p : {3.0, 40.0}) {
      DelaySystem s;
      s.M = MatrixXd::Constant(1, 1, 1.0);
      s.C = MatrixXd::Constant(1, 1, p - av);
      s.K = MatrixXd::Constant(1, 1, -p * av);
      s.Cd = MatrixXd::Constant(1, 1, -bv);
      s.Kd = MatrixXd::Constant(1, 1, -bv * p);
      const DdeStabilityResult r = AnalyzeDelayStability(s);
      ASSERT_FALSE(r.stable_for_all_delays) << av << " " << bv << " " << p;
      EXPECT_NEAR(r.critical_delay_s, tau, 1e-9 * tau) << av << " " << bv << " " << p;
      EXPECT_NEAR(r.crossing_frequency_rad_s, w, 1e-9 * w);
      EXPECT_TRUE(r.verified);
      EXPECT_EQ(r.roots_right_half_plane_below, 0);
      EXPECT_EQ(r.roots_right_half_plane_above, 2);
    }
  }
}

// The count at tau = 0 is the number of right-half-plane roots of the quadratic eigenvalue
// problem; at a shifted line it matches the dense collocation spectrum.
TEST(DdeRoots, CountMatchesPolynomialAndShiftedDenseSpectrum) {
  DelaySystem s;
  s.M = MatrixXd::Identity(2, 2);
  s.K = (Eigen::Vector2d(1.0, 4.0)).asDiagonal();
  s.C = (Eigen::Vector2d(-1.0, 0.5)).asDiagonal();  // x1: s^2 - s + 1, two roots at Re 1/2
  EXPECT_EQ(CountRootsRightOf(s, 0.0, 0.0).count, 2);
  EXPECT_EQ(CountRootsRightOf(s, 0.0, 0.4).count, 2);
  EXPECT_EQ(CountRootsRightOf(s, 0.0, 0.6).count, 0);
  EXPECT_EQ(CountRootsRightOf(s, 0.0, -0.3).count, 4);  // and s^2 + 0.5 s + 4 at Re -1/4

  const DelaySystem q = RandomSystem(3, 99, 1.0, 1.0);
  const double tau = 0.3;
  const auto dense = SpectralRoots(q, tau, 80);
  for (double x : {-5.0, -1.0, -0.3, 0.0}) {
    EXPECT_EQ(CountRootsRightOf(q, tau, x).count, DenseCount(dense, x)) << x;
  }
}

// Newton converges to the closed-form crossing root i w_c at tau_c, and the collocation near it
// reproduces it.
TEST(DdeRoots, NewtonAndCollocationNearTheCrossing) {
  const double wn = 2.0 * std::numbers::pi * 17.0;
  const DelayedSdof sd{.m = 0.4, .c = 0.4 * 2.0 * 0.02 * wn, .k = 0.4 * wn * wn,
                       .c_e = 0.4 * 2.0 * 0.3 * wn, .k_e = 0.4 * 0.5 * wn * wn};
  const CriticalDelay cd = ComputeCriticalDelay(sd);
  DelaySystem s;
  s.M = MatrixXd::Constant(1, 1, sd.m);
  s.C = MatrixXd::Constant(1, 1, sd.c);
  s.K = MatrixXd::Constant(1, 1, sd.k);
  s.Cd = MatrixXd::Constant(1, 1, sd.c_e);
  s.Kd = MatrixXd::Constant(1, 1, sd.k_e);
  const RefinedRoot rr = RefineRoot(s, cd.tau_s, Complex(0.3, 1.1 * cd.omega_rad_s));
  ASSERT_TRUE(rr.converged);
  EXPECT_NEAR(rr.s.real(), 0.0, 1e-9 * cd.omega_rad_s);
  EXPECT_NEAR(rr.s.imag(), cd.omega_rad_s, 1e-9 * cd.omega_rad_s);
  const auto near = CollocationRootsNear(s, cd.tau_s, 24, Complex(0.0, 0.9 * cd.omega_rad_s), 3);
  ASSERT_FALSE(near.empty());
  EXPECT_LT(std::abs(near.front() - Complex(0.0, cd.omega_rad_s)), 1e-8 * cd.omega_rad_s);
  // The dense spectrum's rightmost root is the same one.
  const auto dense = SpectralRoots(s, cd.tau_s, 24);
  EXPECT_LT(std::abs(Complex(dense.front().real(), std::abs(dense.front().imag())) - near.front()),
            1e-8 * cd.omega_rad_s);
}

}  // namespace dde_roots_test
}  // namespace rths::analysis
