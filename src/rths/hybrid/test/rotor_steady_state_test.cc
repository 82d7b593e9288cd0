// Coupled rotor–damper steady state (hybrid/rotor_steady_state.h): harmonic extraction, the
// work-equivalent force, periodicity, the linear analytic frequency response, coupling-scheme
// convergence, five-blade cancellation of the non-5/rev hub harmonics, no allocation.
#include "rths/hybrid/rotor_steady_state.h"

#include <gtest/gtest.h>

#include <complex>
#include <cstdio>
#include <numbers>

#include "rths/core/error.h"
#include "rths/core/testing/limit_malloc.h"
#include "rths/dampers/hydraulic_damper.h"
#include "rths/dampers/linear_viscous.h"

namespace rths::hybrid {
namespace {

constexpr double kPi = std::numbers::pi;
using structures::kBladeModes;

std::unique_ptr<dampers::Damper> SemiActive() {
  return std::make_unique<dampers::HydraulicDamper>(
      dampers::MakeSemiActiveHydraulic(dampers::RepresentativeLagDamper()), "hydraulic_semi_active");
}

RotorSteadyStateParams Params(int nr, int nd, double p1 = 0, double p2 = 0) {
  RotorSteadyStateParams p;
  p.rotor_steps_per_rev = nr;
  p.damper_substeps = nd;
  p.p1 = p1;
  p.p2 = p2;
  return p;
}

TEST(HarmonicOf, ExactOnATrigonometricPolynomial) {
  const int n = 360;
  std::vector<double> x(n);
  for (int k = 0; k < n; ++k) {
    const double psi = 2 * kPi * k / n;
    x[k] = 3.0 + 2.0 * std::cos(5 * psi) - 0.7 * std::sin(5 * psi) + 0.4 * std::cos(10 * psi) +
           1.1 * std::sin(3 * psi) - 0.25 * std::cos(179 * psi);
  }
  const Harmonic h5 = HarmonicOf(x.data(), n, 5), h10 = HarmonicOf(x.data(), n, 10),
                 h3 = HarmonicOf(x.data(), n, 3), h4 = HarmonicOf(x.data(), n, 4),
                 h179 = HarmonicOf(x.data(), n, 179);
  EXPECT_NEAR(h5.cos, 2.0, 1e-13);
  EXPECT_NEAR(h5.sin, -0.7, 1e-13);
  EXPECT_NEAR(h5.amplitude(), std::hypot(2.0, 0.7), 1e-13);
  EXPECT_NEAR(h10.cos, 0.4, 1e-13);
  EXPECT_NEAR(h10.sin, 0.0, 1e-13);
  EXPECT_NEAR(h3.cos, 0.0, 1e-13);
  EXPECT_NEAR(h3.sin, 1.1, 1e-13);
  EXPECT_NEAR(h4.amplitude(), 0.0, 1e-13);
  EXPECT_NEAR(h179.cos, -0.25, 1e-13);  // up to N/2 − 1
}

TEST(AdvanceInterval, WorkEquivalentForceOfALinearDamperAtConstantVelocity) {
  // F = c v + k y with y = y0 + v τ: ∫F dy/∫dy = c v + k (y0 + v Δt/2) exactly, and equal to the
  // time mean for a constant velocity.
  dampers::LinearViscous d({2.0e4, 5.0e5});
  const double y0 = 0.01, v = 0.2, dt = 1e-3;
  int calls = 0;
  const IntervalForce r = AdvanceInterval(d, dt, 10, Motion{y0, v, 0}, Motion{y0 + v * dt, v, 0},
                                          [&](int) { return ++calls, 0.0; });
  const double expected = 2.0e4 * v + 5.0e5 * (y0 + v * dt / 2);
  EXPECT_TRUE(r.monotone);
  EXPECT_EQ(calls, 10);
  // The first trapezoid uses the force before the interval (0 after Reset): start from a primed
  // damper for the exact comparison.
  dampers::LinearViscous e({2.0e4, 5.0e5});
  e.Advance(dt, Motion{y0, v, 0}, Motion{y0, v, 0}, 0.0);
  const IntervalForce s = AdvanceInterval(e, dt, 10, Motion{y0, v, 0}, Motion{y0 + v * dt, v, 0},
                                          [](int) { return 0.0; });
  EXPECT_NEAR(s.force, expected, 1e-9 * expected);
  EXPECT_NEAR(s.time_mean, expected, 1e-9 * expected);
  EXPECT_NEAR(s.peak, 2.0e4 * v + 5.0e5 * (y0 + v * dt), 1e-9);
  // Reversal inside the step (no net motion): ∫dy = 0, the time mean is used: F = c v(τ) + k y0
  // with v from +0.1 to −0.1 has the mean k y0.
  dampers::LinearViscous f({2.0e4, 5.0e5});
  f.Advance(dt, Motion{y0, 0.1, 0}, Motion{y0, 0.1, 0}, 0.0);
  const IntervalForce t = AdvanceInterval(f, dt, 8, Motion{y0, 0.1, 0}, Motion{y0, -0.1, 0},
                                          [](int) { return 0.0; });
  EXPECT_FALSE(t.monotone);
  EXPECT_NEAR(t.force, 5.0e5 * y0, 1e-9);
}

TEST(RotorSteadyState, RejectsBadCouplingParameters) {
  auto p = Params(362, 10);  // not a multiple of 5 blades
  EXPECT_THROW(RotorSteadyState m(structures::RepresentativeBlade5b3p5Hz(), SemiActive(), p), ConfigError);
  p = Params(360, 0);
  EXPECT_THROW(RotorSteadyState m(structures::RepresentativeBlade5b3p5Hz(), SemiActive(), p), ConfigError);
  p = Params(360, 10);
  p.epsilon_v = 1.5;
  EXPECT_THROW(RotorSteadyState m(structures::RepresentativeBlade5b3p5Hz(), SemiActive(), p), ConfigError);
}

TEST(RotorSteadyState, ReachesPeriodicityAndTheSameStateAsPlainRepetition) {
  // Eq. (14) with Δ_q = 1e-4 at 360:10; the accelerated (RRE) result must be the periodic solution
  // that plain repetition reaches with a far tighter threshold, and one more revolution from the
  // final state must repeat the last one.
  RotorSteadyState fast(structures::RepresentativeBlade5b3p5Hz(), SemiActive(), Params(360, 10, 0.4, 0.3));
  const auto r = fast.Run();
  ASSERT_TRUE(r.healthy);
  ASSERT_TRUE(r.converged) << r.revolutions << " revolutions, residual " << r.residual;
  EXPECT_LE(r.residual, 1e-4);
  auto p = Params(360, 10, 0.4, 0.3);
  p.extrapolation_revolutions = 0;
  p.periodicity_threshold = 1e-7;
  p.max_revolutions = 400;
  RotorSteadyState plain(structures::RepresentativeBlade5b3p5Hz(), SemiActive(), p);
  const auto q = plain.Run();
  ASSERT_TRUE(q.converged);
  std::printf("periodicity: RRE %d revolutions (%d extrapolations, residual %.2e), plain %d revolutions "
              "(residual %.2e); J_XY %.3f vs %.3f N, peak force %.2f vs %.2f N\n",
              r.revolutions, r.extrapolations, r.residual, q.revolutions, q.residual, fast.JXY(), plain.JXY(),
              r.peak_force, q.peak_force);
  EXPECT_LT(r.revolutions, q.revolutions);
  EXPECT_NEAR(fast.JXY(), plain.JXY(), 2e-4 * plain.JXY());
  EXPECT_NEAR(r.peak_force, q.peak_force, 2e-4 * q.peak_force);
  // One more plain revolution from the final state.
  const RotorSteadyState::ModalHistory last = fast.history().q;
  auto p1 = Params(360, 10, 0.4, 0.3);
  p1.extrapolation_revolutions = 0;
  p1.max_revolutions = 2;
  RotorSteadyState again(structures::RepresentativeBlade5b3p5Hz(), SemiActive(), p1);
  again.Run(&fast.final_state());
  const double dq = (again.history().q - last).cwiseAbs().maxCoeff(), qm = last.cwiseAbs().maxCoeff();
  std::printf("one more revolution: max |dq| / max |q| = %.2e\n", dq / qm);
  EXPECT_LT(dq / qm, 1e-3);
}

TEST(RotorSteadyState, WarmStartGivesTheSameSteadyState) {
  RotorSteadyState ref(structures::RepresentativeBlade5b3p5Hz(), SemiActive(), Params(360, 10));
  ASSERT_TRUE(ref.Run().converged);
  const structures::ModalState z0 = ref.final_state();
  RotorSteadyState cold(structures::RepresentativeBlade5b3p5Hz(), SemiActive(), Params(360, 10, -0.5, 0.4));
  RotorSteadyState warm(structures::RepresentativeBlade5b3p5Hz(), SemiActive(), Params(360, 10, -0.5, 0.4));
  const auto a = cold.Run();
  const auto b = warm.Run(&z0);
  ASSERT_TRUE(a.converged && b.converged);
  std::printf("cold start %d revolutions, warm start %d; J_XY %.3f vs %.3f N\n", a.revolutions, b.revolutions,
              cold.JXY(), warm.JXY());
  EXPECT_NEAR(cold.JXY(), warm.JXY(), 1e-3 * cold.JXY());
  EXPECT_NEAR(a.peak_force, b.peak_force, 1e-3 * a.peak_force);
}

// Blade without cyclic pitch (a1 = b1 = 0: the linearization about q = 0 is time-invariant), RF
// scaled down so that the kinematics is linear, linear viscous damper F = c ẏ_P: the steady state
// must be the exact harmonic response of M q̈ + (C_s + c g gᵀ) q̇ + K q = Ω² RF(Ωt), g = J_Dᵀ e.
struct LinearCheck {
  double max_rel_error = 0;
  int worst_mode = 0;
};

LinearCheck LinearResponseError(int nr, double rf_scale, double c) {
  structures::RotorBladeParams bp = structures::RepresentativeBlade5b3p5Hz();
  bp.a1 = bp.b1 = 0;
  bp.rf_cos *= rf_scale;
  bp.rf_sin *= rf_scale;
  auto p = Params(nr, 1);
  p.periodicity_threshold = 1e-10;
  p.max_revolutions = 2000;
  RotorSteadyState m(bp, std::make_unique<dampers::LinearViscous>(dampers::LinearViscousParams{c, 0}), p);
  const auto r = m.Run();
  EXPECT_TRUE(r.converged) << r.revolutions << " " << r.residual;
  // Linear model.
  const structures::RotorBlade& blade = m.blade();
  structures::DamperKinematics kin;
  blade.Kinematics(0, structures::ModalVector::Zero(), structures::ModalVector::Zero(), kin);
  const structures::ModalVector g = kin.jacobian.transpose() * kin.axis;
  const double om = blade.rotor_speed();
  Eigen::Matrix<double, 8, 8> M = Eigen::Matrix<double, 8, 8>::Zero(), C = c * g * g.transpose(), K = M;
  for (int i = 0; i < kBladeModes; ++i) {
    const auto& md = bp.modes[i];
    const double w = md.frequency_per_rev * om;
    M(i, i) = md.inertia;
    C(i, i) += md.inertia * 2 * md.damping_ratio * w;
    K(i, i) = md.inertia * w * w;
  }
  const int nk = static_cast<int>(bp.rf_cos.cols());
  std::vector<Eigen::Matrix<std::complex<double>, 8, 1>> amp(nk);
  for (int k = 0; k < nk; ++k) {
    const double wk = k * om;
    Eigen::Matrix<std::complex<double>, 8, 8> A = K.cast<std::complex<double>>() - wk * wk * M.cast<std::complex<double>>() +
                                                  std::complex<double>(0, wk) * C.cast<std::complex<double>>();
    Eigen::Matrix<std::complex<double>, 8, 1> f;
    for (int i = 0; i < kBladeModes; ++i) f(i) = om * om * std::complex<double>(bp.rf_cos(i, k), -bp.rf_sin(i, k));
    amp[k] = A.partialPivLu().solve(f);
  }
  LinearCheck out;
  const auto& h = m.history();
  for (int i = 0; i < kBladeModes; ++i) {
    double err = 0, mag = 0;
    for (int j = 0; j < nr; ++j) {
      double lin = 0;
      for (int k = 0; k < nk; ++k) lin += (amp[k](i) * std::exp(std::complex<double>(0, k * h.psi[j]))).real();
      err = std::max(err, std::abs(h.q(j, i) - lin));
      mag = std::max(mag, std::abs(lin));
    }
    if (err / mag > out.max_rel_error) {
      out.max_rel_error = err / mag;
      out.worst_mode = i;
    }
  }
  return out;
}

TEST(RotorSteadyState, LinearDamperMatchesTheExactHarmonicResponse) {
  // c = 1e5 N s/m; RF at 1e-3 of the data set (lag1 about 1e-4 rad) so that the geometric
  // nonlinearity is below 1e-4. The staggered coupling holds the damper force over a rotor step
  // (first order in Δψ): the error must be small at 3600:1 and shrink about tenfold from 360:1.
  const LinearCheck coarse = LinearResponseError(360, 1e-3, 1e5);
  const LinearCheck fine = LinearResponseError(3600, 1e-3, 1e5);
  std::printf("linear check: max relative modal error %.2e (mode %d) at 360:1, %.2e (mode %d) at 3600:1, ratio %.1f\n",
              coarse.max_rel_error, coarse.worst_mode + 1, fine.max_rel_error, fine.worst_mode + 1,
              coarse.max_rel_error / fine.max_rel_error);
  EXPECT_LT(fine.max_rel_error, 5e-3);
  EXPECT_GT(coarse.max_rel_error / fine.max_rel_error, 5.0);
}

TEST(RotorSteadyState, CouplingSchemeConvergence) {
  // Seed 001 Sec. IV: 3600:1 against 360:10 (same 0.1° damper substep), both against a 7200:1
  // reference; the error must decrease with N_rotor.
  struct Case {
    int nr, nd;
    double jxy = 0, peak = 0;
  } cases[] = {{360, 10}, {720, 5}, {1800, 2}, {3600, 1}, {7200, 1}};
  for (auto& c : cases) {
    RotorSteadyState m(structures::RepresentativeBlade5b3p5Hz(), SemiActive(), Params(c.nr, c.nd, 0.4, 0.3));
    ASSERT_TRUE(m.Run().converged);
    c.jxy = m.JXY();
    c.peak = m.result().peak_force;
  }
  const auto& ref = cases[4];
  double prev = INFINITY;
  for (int i = 0; i < 4; ++i) {
    const double e = std::abs(cases[i].jxy / ref.jxy - 1), ep = std::abs(cases[i].peak / ref.peak - 1);
    std::printf("coupling %d:%d  J_XY %.2f N (%.2e vs 7200:1)  peak F_D %.1f N (%.2e)\n", cases[i].nr, cases[i].nd,
                cases[i].jxy, e, cases[i].peak, ep);
    EXPECT_LT(e, prev);
    prev = e;
  }
  EXPECT_LT(std::abs(cases[3].jxy / ref.jxy - 1), 0.01);
}

TEST(RotorSteadyState, FiveIdenticalBladesLeaveOnlyMultiplesOf5PerRev) {
  for (HubDamperLoad mode : {HubDamperLoad::kInternal, HubDamperLoad::kReaction}) {
    auto p = Params(360, 10, 0.5, -0.2);
    p.hub_damper_load = mode;
    RotorSteadyState m(structures::RepresentativeBlade5b3p5Hz(), SemiActive(), p);
    ASSERT_TRUE(m.Run().converged);
    const auto& h = m.history();
    double scale = h.root_loads.cwiseAbs().maxCoeff();
    double worst = 0;
    for (int l = 0; l < 6; ++l)
      for (int n = 1; n < 60; ++n)
        if (n % 5 != 0) worst = std::max(worst, m.HubHarmonic(l, n).amplitude());
    std::printf("hub loads: largest non-5/rev harmonic %.2e of the largest root load %.3e\n", worst / scale, scale);
    EXPECT_LT(worst, 1e-12 * scale);
    // Vertical force and torque are not rotated: their 5/rev is 5 × the blade's 5/rev.
    for (int l : {2, 5}) {
      const Harmonic hub = m.HubHarmonic(l, 5);
      const Harmonic blade = HarmonicOf(h.root_loads.data() + l, 360, 5, 6);
      EXPECT_NEAR(hub.cos, 5 * blade.cos, 1e-9 * scale);
      EXPECT_NEAR(hub.sin, 5 * blade.sin, 1e-9 * scale);
    }
  }
}

TEST(RotorSteadyState, OpeningAndFeasibility) {
  // x_V,norm min = 1 − √(p1² + p2²) against the minimum over the damper substeps (their middle
  // azimuths are at most half a substep from the true minimum), and x_V,min = 0.12.
  RotorSteadyState m(structures::RepresentativeBlade5b3p5Hz(), SemiActive(), Params(360, 10, 0.6, -0.5));
  const auto r = m.Run();
  EXPECT_NEAR(r.min_opening_analytic, 1 - std::hypot(0.6, 0.5), 1e-15);
  EXPECT_TRUE(r.feasible);  // 0.219 >= 0.12
  EXPECT_LE(r.min_opening_analytic, r.min_opening);
  EXPECT_NEAR(r.min_opening, r.min_opening_analytic, std::hypot(0.6, 0.5) * (1 - std::cos(3 * kPi / 3600)) + 1e-15);
  auto p = Params(360, 10, 0.7, 0.7);
  p.max_revolutions = 2;
  RotorSteadyState n(structures::RepresentativeBlade5b3p5Hz(), SemiActive(), p);
  EXPECT_FALSE(n.Run().feasible);  // 1 − 0.99 < 0.12
}

TEST(RotorSteadyState, RunAllocatesNothing) {
  RotorSteadyState m(structures::RepresentativeBlade5b3p5Hz(), SemiActive(), Params(360, 10, 0.3, 0.1));
  testing::AllocationCounter counter;
  m.Run();
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace rths::hybrid
