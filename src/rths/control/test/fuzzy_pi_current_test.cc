#include "rths/control/fuzzy_pi_current.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "rths/core/error.h"
#include "rths/core/testing/limit_malloc.h"
#include "rths/dampers/coil.h"

namespace rths::control {
namespace fuzzy_pi_current_test {

// Centroid of N(0, σ²) truncated to [0, b], closed form.
double TruncatedGaussianCentroid(double sigma, double b) {
  return sigma * std::sqrt(2.0 / M_PI) * (1.0 - std::exp(-b * b / (2 * sigma * sigma))) /
         std::erf(b / (sigma * std::sqrt(2.0)));
}

TEST(FuzzyPiCurrent, SchedulerMatchesClosedFormsAndSymmetries) {
  FuzzyPiCurrentController c(FuzzyPiCurrentParams{});
  const double sigma = 5.0 / (2.0 * std::sqrt(2.0 * std::log(2.0)));
  const double c0 = TruncatedGaussianCentroid(sigma, 10.0);
  // x = 0: only Z fires (degree 1): ΔP = centroid of Z, ΔI = centroid of B = 10 − c0.
  auto [dp0, di0] = c.Schedule(0.0);
  EXPECT_NEAR(dp0, c0, 2e-3);
  EXPECT_NEAR(di0, 10.0 - c0, 2e-3);
  auto [dp5, di5] = c.Schedule(0.5);
  EXPECT_NEAR(dp5, 5.0, 1e-9);
  EXPECT_NEAR(di5, 5.0, 1e-9);
  auto [dp1, di1] = c.Schedule(1.0);
  EXPECT_NEAR(dp1, 10.0 - c0, 2e-3);
  EXPECT_NEAR(di1, c0, 2e-3);
  double last = -1.0;
  for (int k = 0; k <= 100; ++k) {
    const double x = k / 100.0;
    const auto [dp, di] = c.Schedule(x);
    const auto [dpm, dim] = c.Schedule(1.0 - x);
    EXPECT_NEAR(di, 10.0 - dp, 1e-9) << x;
    EXPECT_NEAR(dpm, 10.0 - dp, 1e-9) << x;
    EXPECT_GE(dp, last - 1e-12) << "ΔP must grow with the error, x = " << x;
    EXPECT_GE(dp, 0.0);
    EXPECT_LE(dp, 10.0);
    last = dp;
  }
  // Clipping: errors beyond the range count as 1.
  EXPECT_DOUBLE_EQ(c.Schedule(3.0).first, dp1);
}

// A 0.4 A step: while the error exceeds e_range/K_P the duty is +1 and the coil current is the
// closed-form rise i = (V_s/R)(1 − e^{−tR/L}); afterwards it settles on 0.4 A.
TEST(FuzzyPiCurrent, CurrentStepFollowsSaturatedCoilThenSettles) {
  FuzzyPiCurrentParams p;
  dampers::CoilParams coil;
  CurrentLoop loop(p, coil, 1e-3);
  EXPECT_EQ(loop.substeps(), 10);
  const double tau = coil.inductance / coil.resistance, i_inf = p.supply_voltage / coil.resistance;
  double t = 0.0, t95 = -1.0, peak = 0.0;
  FuzzyPiCurrentParams p1 = p;
  CurrentLoop fine(p1, coil, 1e-4);
  for (int k = 1; k <= 5000; ++k) {
    t = k * 1e-4;
    const double i = fine.Advance(0.4);
    peak = std::max(peak, i);
    if (t95 < 0 && i >= 0.95 * 0.4) t95 = t;
    if (fine.controller().duty() >= 1.0) {
      EXPECT_NEAR(i, i_inf * (1 - std::exp(-t / tau)), 1e-12) << t;
    }
  }
  // Saturated until 0.4 − e_range/(P + ΔP) is reached; 95 % (0.38 A) is reached unsaturated.
  const double t_sat_38 = -tau * std::log(1 - 0.38 / i_inf);
  std::printf("0.4 A step: 95 %% at %.2f ms (saturated-rise bound %.2f ms), peak %.4f A\n",
              t95 * 1e3, t_sat_38 * 1e3, peak);
  EXPECT_GT(t95, t_sat_38 - 1e-4);  // cannot beat the full-voltage rise
  EXPECT_LT(t95, 0.010);
  // Afterwards the loop is quasi-static on the coil's scale: i = V_s (K_P e_n + z) / R, and the
  // integrator removes the proportional droop e_0 = R i_c / (R + K_P V_s / e_r) at the rate
  // λ = K_I V_s / (e_r R + K_P V_s), with K_P, K_I scheduled at that small error. (No overshoot
  // with this reading of the seed's gains; see the header.)
  FuzzyPiCurrentController sched(p);
  const double R = coil.resistance, V = p.supply_voltage, er = p.error_range;
  double e0 = 0.01, lambda = 0.0;
  for (int it = 0; it < 20; ++it) {
    const auto [dp, di] = sched.Schedule(e0 / er);
    const double kp = p.p + dp, ki = p.i + di;
    e0 = R * 0.4 / (R + kp * V / er);
    lambda = ki * V / (er * R + kp * V);
  }
  const double e_half = e0 * std::exp(-lambda * 0.5);
  std::printf("droop e0 = %.2f mA, tail rate %.3f 1/s; at 0.5 s: %.3f mA (quasi-static %.3f mA)\n",
              e0 * 1e3, lambda, (0.4 - fine.current()) * 1e3, e_half * 1e3);
  EXPECT_NEAR(0.4 - fine.current(), e_half, 0.05 * e_half);  // at 0.5 s
  for (int k = 0; k < 40000; ++k) fine.Advance(0.4);  // 4 s more
  EXPECT_NEAR(fine.current(), 0.4, 0.4 * 0.001);
  // Down again: the bridge drives the current to ~0 at once; the integrator (z = R i/V_s at the
  // 0.4 A hold) leaves i = V_s z/(R + K_P V_s/e_r) decaying at the same rate λ.
  for (int k = 0; k < 2000; ++k) fine.Advance(0.0);
  // With z_0 = R i_c / V_s this is i(0.2 s) = e_0 e^{−0.2 λ}.
  EXPECT_NEAR(fine.current(), e0 * std::exp(-lambda * 0.2), 0.05 * e0 * std::exp(-lambda * 0.2));
  // Allocation-free loop step.
  testing::AllocationCounter counter;
  loop.Advance(0.3);
  EXPECT_EQ(counter.count(), 0u);
}

// Seed 003 Fig. 9: "reaching about 95 % of the target force in about 48 ms" after a 0.4 A current
// step under a 0.01 m/s triangular motion. The damper force here lags the measured current by
// the seed's own H(s) (Eq. 16, dampers::FieldLag), and at constant velocity the MR force rises
// with the effective current: F = c v + F_y(i_eff). With F_y linear in the current (about 500 N
// at 0.4 A), the time to 95 % of the force change is the time i_eff takes to reach 95 % of 0.4 A.
TEST(FuzzyPiCurrent, Figure9ForceRiseTime) {
  const double h = 1e-3;
  CurrentLoop loop(FuzzyPiCurrentParams{}, dampers::CoilParams{}, h);
  dampers::FieldLag lag(dampers::FieldLagParams{}, h);
  EXPECT_EQ(lag.delay_steps(), 5u);
  const double v = 0.01, c = 2000.0, fy_per_a = 1200.0;  // N s/m, N/A (representative)
  auto force = [&](double i_eff) { return c * v + fy_per_a * i_eff; };
  const double f0 = force(0.0), f1 = force(0.4);
  double t95 = -1.0;
  for (int k = 1; k <= 200; ++k) {
    const double i = loop.Advance(0.4);
    const double f = force(lag.Advance(i));
    if (t95 < 0 && f - f0 >= 0.95 * (f1 - f0)) t95 = k * h;
  }
  // H(s) alone needs T_d + τ ln 20 = 33.6 ms; the current loop adds its rise.
  const double h_only = 0.005 + 0.00956 * std::log(20.0);
  std::printf("Fig. 9: 95 %% of the force %.0f ms after the current step (seed: about 48 ms; "
              "H(s) alone %.1f ms)\n", t95 * 1e3, h_only * 1e3);
  EXPECT_GT(t95, h_only);
  // "about 48 ms": within ±30 % (34–62 ms), a tolerance fixed before measuring.
  EXPECT_NEAR(t95, 0.048, 0.3 * 0.048);
}

// I read per millisecond (header, "Seed 003 Fig. 9"). (1) Small step, unsaturated, gains fixed
// at the near-zero-error schedule: the loop is T(s) = (a K_P s + a k_i)/(L s² + (R + a K_P) s + a k_i),
// a = V_s/e_r, k_i = K_I/u, whose exact step response is
//   i/i_c = 1 − e^{−αt} [cos ω_d t + (R/L − α)/ω_d sin ω_d t],  α = (R + a K_P)/(2L),
//   ω_d = √(a k_i/L − α²).
// (2) The seed's 0.4 A step with the default 0.1 ms controller: the current overshoots (it cannot
// with I per second), and the force (seed Eq. 16 lag, as in Figure9ForceRiseTime) rises.
TEST(FuzzyPiCurrent, PerMillisecondIntegralOvershoots) {
  FuzzyPiCurrentParams p;
  p.integral_time_unit = 1e-3;
  p.sample_time = 1e-6;  // near-continuous controller for the comparison with the analytic loop
  const dampers::CoilParams coil;
  const FuzzyPiCurrentController sched(p);
  const auto [dp, di] = sched.Schedule(0.0);
  const double kp = p.p + dp, ki = (p.i + di) / p.integral_time_unit;
  const double a = p.supply_voltage / p.error_range, L = coil.inductance, R = coil.resistance;
  const double alpha = (R + a * kp) / (2 * L), wd = std::sqrt(a * ki / L - alpha * alpha);
  const double zeta = alpha / std::sqrt(a * ki / L);
  ASSERT_GT(wd, 0.0);
  const double u = 1e-3;  // 1 mA: x <= 1e-3, the schedule stays at its x = 0 values
  CurrentLoop loop(p, coil, 1e-5);
  double worst = 0.0, peak = 0.0, peak_exact = 0.0;
  for (int k = 1; k <= 2000; ++k) {  // 20 ms
    const double t = k * 1e-5;
    const double i = loop.Advance(u);
    const double exact =
        u * (1.0 - std::exp(-alpha * t) * (std::cos(wd * t) + (R / L - alpha) / wd * std::sin(wd * t)));
    worst = std::max(worst, std::abs(i - exact));
    peak = std::max(peak, i);
    peak_exact = std::max(peak_exact, exact);
  }
  std::printf("per-ms I: K_P %.2f, K_I %.0f 1/s, zeta %.3f; 1 mA step overshoot %.2f %% (exact %.2f %%), "
              "max deviation %.2g of the step\n",
              kp, ki, zeta, 100 * (peak / u - 1), 100 * (peak_exact / u - 1), worst / u);
  EXPECT_LT(worst, 0.01 * u);
  EXPECT_GT(peak_exact, 1.01 * u);  // the analytic loop overshoots...
  EXPECT_NEAR(peak, peak_exact, 0.005 * u);  // ...and so does the controller

  // (2) The 0.4 A step of Fig. 9, controller at its default 0.1 ms, loop step 1 ms.
  for (double unit : {1.0, 1e-3}) {
    FuzzyPiCurrentParams q;
    q.integral_time_unit = unit;
    CurrentLoop fig9(q, coil, 1e-3);
    dampers::FieldLag lag(dampers::FieldLagParams{}, 1e-3);
    const double v = 0.01, c = 2000.0, fy_per_a = 1200.0;  // as in Figure9ForceRiseTime
    auto force = [&](double i_eff) { return c * v + fy_per_a * i_eff; };
    double ipk = 0.0, t_pk = 0.0, t95 = -1.0;
    for (int k = 1; k <= 300; ++k) {
      const double i = fig9.Advance(0.4);
      if (i > ipk) { ipk = i; t_pk = k * 1e-3; }
      const double f = force(lag.Advance(i));
      if (t95 < 0 && f - force(0.0) >= 0.95 * (force(0.4) - force(0.0))) t95 = k * 1e-3;
    }
    std::printf("Fig. 9, I per %s: current peak %.4f A (%+.1f %%) at %.0f ms; force 95 %% at %.0f ms "
                "(seed: overshoot, about 48 ms)\n",
                unit == 1.0 ? "second" : "millisecond", ipk, 100 * (ipk / 0.4 - 1), 1e3 * t_pk, 1e3 * t95);
    if (unit == 1.0) {
      EXPECT_LE(ipk, 0.4 * (1 + 1e-9));  // no overshoot with I per second
    } else {
      EXPECT_GT(ipk, 0.4 * 1.01);  // a visible overshoot
      EXPECT_LT(ipk, 0.4 * 1.25);  // "slight"
      EXPECT_NEAR(t95, 0.048, 0.3 * 0.048);  // the tolerance of Figure9ForceRiseTime
    }
  }
}

TEST(FuzzyPiCurrent, BadParametersNameTheKey) {
  FuzzyPiCurrentParams p;
  p.min_duty = 0.5;
  try {
    p.Validate("rail.toml", "current_controller");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("current_controller.min_duty"), std::string::npos);
  }
  p = {};
  EXPECT_THROW(CurrentLoop(p, dampers::CoilParams{}, 1.5e-4), ConfigError);
  dampers::CoilParams coil;
  coil.inductance = 0.0;
  EXPECT_THROW(dampers::Coil{coil}, ConfigError);
}

}  // namespace fuzzy_pi_current_test
}  // namespace rths::control
