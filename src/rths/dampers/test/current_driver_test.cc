#include "rths/dampers/current_driver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "rths/core/error.h"
#include "rths/core/testing/limit_malloc.h"

namespace rths::dampers {
namespace current_driver_test {

using Complex = std::complex<double>;

// Step response of the linear (unsaturated) loop from rest, by partial fractions of
//   I(s)   = u/s * (Kp s + Ki) / (L s^2 + (Kp + R) s + Ki)
//   I_f(s) = I(s) / (tau_f s + 1)
// (inverse Laplace transform: sum of residues of F(s) e^{st}; poles assumed distinct).
struct Analytic {
  double i, i_f;
};
Analytic LinearStep(const CurrentDriverParams& p, double u, double t) {
  const double l = p.inductance, r = p.resistance, kp = p.kp, ki = p.ki;
  const double tf = p.field_time_constant;
  const Complex disc = std::sqrt(Complex((kp + r) * (kp + r) - 4.0 * l * ki, 0.0));
  const Complex p1 = (-(kp + r) + disc) / (2.0 * l);
  const Complex p2 = (-(kp + r) - disc) / (2.0 * l);
  const Complex pf(-1.0 / tf, 0.0);
  const auto num = [&](Complex s) { return kp * s + ki; };
  // I(s) = (u/L) num(s) / (s (s - p1) (s - p2)).
  const Complex poles_i[3] = {0.0, p1, p2};
  Complex i_t = 0.0;
  for (int k = 0; k < 3; ++k) {
    Complex den = 1.0;
    for (int j = 0; j < 3; ++j)
      if (j != k) den *= poles_i[k] - poles_i[j];
    i_t += (u / l) * num(poles_i[k]) / den * std::exp(poles_i[k] * t);
  }
  // I_f(s) = (u/(L tau_f)) num(s) / (s (s - p1) (s - p2) (s + 1/tau_f)).
  const Complex poles_f[4] = {0.0, p1, p2, pf};
  Complex if_t = 0.0;
  for (int k = 0; k < 4; ++k) {
    Complex den = 1.0;
    for (int j = 0; j < 4; ++j)
      if (j != k) den *= poles_f[k] - poles_f[j];
    if_t += (u / (l * tf)) * num(poles_f[k]) / den * std::exp(poles_f[k] * t);
  }
  return {i_t.real(), if_t.real()};
}

void ExpectLinearStepMatches(const CurrentDriverParams& p, double u) {
  CurrentDriver d(p);
  const double h = 1.0 / 1024.0;
  double worst = 0.0;
  for (int k = 1; k <= 512; ++k) {
    d.Advance(h, u);
    ASSERT_EQ(d.saturation(), 0) << "the test step must stay in the linear range";
    const Analytic a = LinearStep(p, u, k * h);
    worst = std::max({worst, std::abs(d.current() - a.i), std::abs(d.field_current() - a.i_f)});
  }
  EXPECT_LT(worst, 1e-10 * std::abs(u));
  EXPECT_NEAR(d.current(), u, 1e-6);  // settled after 0.5 s
}

TEST(CurrentDriver, UnsaturatedStepMatchesAnalyticSolution) {
  // Default gains (PI zero cancels the coil pole: first-order closed loop).
  ExpectLinearStepMatches(CurrentDriverParams{}, 0.1);
  ExpectLinearStepMatches(CurrentDriverParams{}, -0.2);
  // Gains with an under-damped, complex-pole loop (no cancellation).
  CurrentDriverParams p;
  p.kp = 60.0;
  p.ki = 3000.0;
  ExpectLinearStepMatches(p, 0.3);
}

TEST(CurrentDriver, SaturatedRiseFollowsCoilAtSupplyVoltage) {
  // A 2.5 A step asks Kp * 2.5 = 200 V > 80 V: the output sits on the rail and the coil sees
  // L i' = V_s - R i:  i = (V_s/R)(1 - e^{-R t / L}),  slope (V_s - R i)/L.
  const CurrentDriverParams p;
  CurrentDriver d(p);
  const double h = 1.0 / 8192.0;
  const double tl = p.inductance / p.resistance, tf = p.field_time_constant;
  const double i_inf = p.supply_voltage / p.resistance;
  // With the tracking integrator (Ki q = R i) it leaves the rail when Kp (2.5 - i) + R i = V_s.
  const double i_exit = (p.kp * 2.5 - p.supply_voltage) / (p.kp - p.resistance);
  const double t_exit = -tl * std::log(1.0 - i_exit / i_inf);
  double prev = 0.0;
  int k = 0;
  for (; (k + 1) * h < t_exit; ++k) {
    d.Advance(h, 2.5);
    const double t = (k + 1) * h;
    ASSERT_EQ(d.saturation(), 1) << "t = " << t;
    EXPECT_EQ(d.voltage(), p.supply_voltage);
    EXPECT_NEAR(d.current(), i_inf * (1.0 - std::exp(-t / tl)), 1e-12);
    const double i_f =
        i_inf * (1.0 - (tl * std::exp(-t / tl) - tf * std::exp(-t / tf)) / (tl - tf));
    EXPECT_NEAR(d.field_current(), i_f, 1e-12);
    // Slope over the step (midpoint) against (V_s - R i)/L.
    const double i_mid = i_inf * (1.0 - std::exp(-(t - 0.5 * h) / tl));
    const double slope = (d.current() - prev) / h;
    EXPECT_NEAR(slope, (p.supply_voltage - p.resistance * i_mid) / p.inductance,
                1e-6 * p.supply_voltage / p.inductance);
    prev = d.current();
  }
  EXPECT_GT(t_exit, 0.005);  // ~8 ms on the rail
  EXPECT_LT(t_exit, 0.015);
  // Off the rail, Ki/Kp = R/L makes the loop first order: the error decays as
  // e^{-(t - t_exit) Kp / L} with no tail at the slow coil pole.
  for (; k < 1638; ++k) {  // to 0.2 s
    d.Advance(h, 2.5);
    const double t = (k + 1) * h;
    if (t > t_exit + h) {
      ASSERT_EQ(d.saturation(), 0) << "t = " << t;
      EXPECT_NEAR(d.current(), 2.5 - (2.5 - i_exit) * std::exp(-(t - t_exit) * p.kp / p.inductance),
                  1e-9);
    }
  }
  EXPECT_NEAR(d.current(), 2.5, 1e-9);
  EXPECT_NEAR(d.voltage(), p.resistance * 2.5, 1e-6);
  EXPECT_NEAR(d.integrator(), p.resistance * 2.5 / p.ki, 1e-9);
  for (int j = 0; j < 8192; ++j) d.Advance(h, 2.5);
  EXPECT_NEAR(d.field_current(), 2.5, 1e-9);
}

// Exact integration: the trajectory does not depend on the step length, including the
// switching into and out of saturation (command steps on a coarse grid).
TEST(CurrentDriver, TrajectoryIsIndependentOfStepLength) {
  const double commands[] = {2.5, 7.5, 0.0, -7.5, 2.5, -1.0, 7.5, 0.3};
  CurrentDriver coarse(CurrentDriverParams{});
  CurrentDriver fine(CurrentDriverParams{});
  const double segment = 0.125;  // s per command
  double worst = 0.0;
  for (double c : commands) {
    for (int k = 0; k < 128; ++k) coarse.Advance(segment / 128, c);
    for (int k = 0; k < 2048; ++k) fine.Advance(segment / 2048, c);
    worst = std::max({worst, std::abs(coarse.current() - fine.current()),
                      std::abs(coarse.field_current() - fine.field_current())});
  }
  EXPECT_LT(worst, 1e-9);
}

// Large integral gain: the linear loop runs into the rail by itself after a step that starts
// inside it, and the clamped integrator slides along the rail (V_pi = V_s) until the linear
// dynamics pull it back. Still exact: independent of the step length, never beyond the rail.
TEST(CurrentDriver, LinearLoopReachingTheRailSlidesAlongIt) {
  CurrentDriverParams p;
  p.kp = 10.0;
  p.ki = 3000.0;
  CurrentDriver coarse(p), fine(p);
  const double u = 7.0;  // Kp u = 70 V < 80 V at the step
  double worst = 0.0, v_max = 0.0;
  int sliding_steps = 0;
  for (int k = 0; k < 1000; ++k) {
    coarse.Advance(1e-3, u);
    for (int j = 0; j < 100; ++j) {
      fine.Advance(1e-5, u);
      v_max = std::max(v_max, std::abs(fine.voltage()));
      sliding_steps += fine.sliding() ? 1 : 0;
    }
    worst = std::max({worst, std::abs(coarse.current() - fine.current()),
                      std::abs(coarse.field_current() - fine.field_current()),
                      std::abs(coarse.integrator() - fine.integrator())});
  }
  EXPECT_GT(sliding_steps, 100);  // it did slide
  EXPECT_LE(v_max, p.supply_voltage);
  EXPECT_LT(worst, 1e-9);
  EXPECT_NEAR(fine.current(), u, 1e-6);
  EXPECT_FALSE(fine.sliding());
}

// Step down (2.5 A held, then 0 A): the output goes to the negative rail, L i' = -V_s - R i, and
// the field lag follows the exponential. Exact solutions from (i0, i_f0) = (2.5, 2.5) A:
//   i(t)   = i_inf + (i0 - i_inf) e^{-t/tau_L},        i_inf = -V_s/R,
//   i_f(t) = i_inf + A e^{-t/tau_L} + (i_f0 - i_inf - A) e^{-t/tau_f},
//            A = (i0 - i_inf) tau_L / (tau_L - tau_f);
// it leaves the rail (tracking integrator Ki q = R i) when Kp (0 - i) + R i = -V_s, i.e. at
// i_exit = V_s / (Kp - R), and then the error decays as e^{-Kp (t - t_exit)/L} (Ki/Kp = R/L).
TEST(CurrentDriver, StepDownFollowsCoilAtNegativeSupplyThenFirstOrderLoop) {
  CurrentDriverParams p;
  p.field_time_constant = 0.0237;  // the committed 200 kN set (data/dampers/mr200kn_tanh.toml)
  CurrentDriver d(p);
  for (int k = 0; k < 8192; ++k) d.Advance(1.0 / 1024, 2.5);  // 8 s hold: settled
  ASSERT_NEAR(d.current(), 2.5, 1e-12);
  ASSERT_NEAR(d.field_current(), 2.5, 1e-9);
  const double h = 1.0 / 8192.0;
  const double tl = p.inductance / p.resistance, tf = p.field_time_constant;
  const double i_inf = -p.supply_voltage / p.resistance, i0 = 2.5, if0 = d.field_current();
  const double a = (i0 - i_inf) * tl / (tl - tf);
  const double i_exit = p.supply_voltage / (p.kp - p.resistance);
  const double t_exit = -tl * std::log((i_exit - i_inf) / (i0 - i_inf));
  EXPECT_GT(t_exit, 0.003);  // on the rail for a few ms
  EXPECT_LT(t_exit, 0.010);
  int k = 0;
  for (; (k + 1) * h < t_exit; ++k) {
    d.Advance(h, 0.0);
    const double t = (k + 1) * h;
    ASSERT_EQ(d.saturation(), -1) << "t = " << t;
    EXPECT_EQ(d.voltage(), -p.supply_voltage);
    EXPECT_NEAR(d.current(), i_inf + (i0 - i_inf) * std::exp(-t / tl), 1e-12);
    EXPECT_NEAR(d.field_current(),
                i_inf + a * std::exp(-t / tl) + (if0 - i_inf - a) * std::exp(-t / tf), 1e-9);
  }
  for (; k < 1638; ++k) {  // to 0.2 s
    d.Advance(h, 0.0);
    const double t = (k + 1) * h;
    if (t > t_exit + h) {
      ASSERT_EQ(d.saturation(), 0) << "t = " << t;
      EXPECT_NEAR(d.current(), i_exit * std::exp(-(t - t_exit) * p.kp / p.inductance), 1e-9);
    }
  }
  EXPECT_NEAR(d.current(), 0.0, 1e-9);
  EXPECT_GT(d.field_current(), 0.0);  // the field still lags: no reversal with a 0 A command
}

TEST(CurrentDriver, CommandIsClampedToMaximumCurrent) {
  CurrentDriver d(CurrentDriverParams{});
  for (int k = 0; k < 4096; ++k) d.Advance(1.0 / 1024, 100.0);
  EXPECT_EQ(d.commanded_current(), 7.5);
  EXPECT_NEAR(d.current(), 7.5, 1e-9);
  for (int k = 0; k < 4096; ++k) d.Advance(1.0 / 1024, -100.0);
  EXPECT_NEAR(d.current(), -7.5, 1e-9);
}

TEST(CurrentDriver, ValidateNamesTheBadField) {
  CurrentDriverParams p;
  p.inductance = -1.0;
  try {
    p.Validate("x.toml");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("x.toml: key 'current_driver.inductance' = -1"),
              std::string::npos)
        << e.what();
  }
  CurrentDriverParams q;
  q.supply_voltage = 20.0;  // < R * i_max = 30 V
  EXPECT_THROW(q.Validate(), ConfigError);
  EXPECT_NO_THROW(CurrentDriverParams{}.Validate());
}

TEST(CurrentDriver, AdvanceAllocatesNothing) {
  CurrentDriver d(CurrentDriverParams{});
  testing::AllocationCounter counter;
  const double commands[] = {2.5, 7.5, 0.0, -7.5, 0.1};
  for (double c : commands)
    for (int k = 0; k < 200; ++k) d.Advance(1.0 / 1024, c);
  d.Advance(0.37e-3, 1.0);  // an uncached step length
  CurrentDriverParams sliding_gains;
  sliding_gains.kp = 10.0;
  sliding_gains.ki = 3000.0;
  CurrentDriver s(sliding_gains);  // constructed before counting below
  const std::size_t before = counter.count();
  for (int k = 0; k < 100; ++k) s.Advance(1e-3, 7.0);  // bisection into the rail, sliding
  EXPECT_EQ(before, 0u);
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace current_driver_test
}  // namespace rths::dampers
