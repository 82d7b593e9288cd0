#include "rths/dampers/spencer_bouc_wen.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "rths/core/error.h"
#include "rths/core/testing/limit_malloc.h"

namespace rths::dampers {
namespace spencer_bouc_wen_test {

constexpr double kPi = std::numbers::pi;

TEST(SpencerBoucWen, PublishedParametersInSi) {
  const SpencerBoucWenParams p = Spencer1997Params();
  EXPECT_DOUBLE_EQ(p.c0a, 2100.0);
  EXPECT_DOUBLE_EQ(p.c1a, 28300.0);
  EXPECT_DOUBLE_EQ(p.alpha_b, 69500.0);
  EXPECT_DOUBLE_EQ(p.gamma, 3.63e6);
  EXPECT_DOUBLE_EQ(p.x0, 0.143);
  // z_max = sqrt(301 / 726 cm^-2) = 0.6439 cm.
  EXPECT_NEAR(p.z_bound(), 0.6439e-2, 1e-6);
  EXPECT_NO_THROW(p.Validate());
}

// Drives the damper with x(t) sampled every h; returns nothing, calls `observe` after each step.
void Drive(SpencerBoucWenDamper& d, double h, int steps, const std::function<Motion(double)>& x,
           const std::function<double(double)>& command,
           const std::function<void(double, const Motion&)>& observe) {
  Motion m = x(0.0);
  for (int j = 0; j < steps; ++j) {
    const double t = (j + 1) * h;
    const Motion next = x(t);
    d.Advance(h, m, next, command(t));
    observe(t, next);
    m = next;
  }
}

std::function<Motion(double)> Harmonic(double amp, double freq) {
  const double w = 2.0 * kPi * freq;
  return [=](double t) { return Motion{amp * std::sin(w * t), amp * w * std::cos(w * t), 0.0}; };
}

TEST(SpencerBoucWen, EvolutionaryVariableStaysWithinBound) {
  const SpencerBoucWenParams p = Spencer1997Params();
  const double bound = p.z_bound();
  for (double volts : {0.0, 1.0, 2.25}) {
    for (auto [amp, freq] : {std::pair{0.015, 2.5}, std::pair{0.03, 5.0}, std::pair{0.002, 1.0}}) {
      SpencerBoucWenDamper d(p);
      double z_max = 0.0;
      Drive(
          d, 1.0 / 1024, 2048, Harmonic(amp, freq), [=](double) { return volts; },
          [&](double, const Motion&) { z_max = std::max(z_max, std::abs(d.z())); });
      EXPECT_LE(z_max, bound * (1.0 + 1e-9)) << volts << " V, " << amp << " m, " << freq << " Hz";
      if (amp >= 0.015) {
        EXPECT_GT(z_max, 0.99 * bound);  // and reaches it at large strokes
      }
    }
  }
}

// Errors of the force at the 1/1024 s grid points against 1024 substeps.
std::vector<double> Forces(int substeps, const std::function<Motion(double)>& x, double volts,
                           double seconds, bool expect_fixed = false) {
  SpencerBoucWenParams p = Spencer1997Params();
  p.substeps = substeps;
  SpencerBoucWenDamper d(p);
  std::vector<double> f;
  int max_used = 0;
  Drive(
      d, 1.0 / 1024, static_cast<int>(seconds * 1024), x, [=](double) { return volts; },
      [&](double, const Motion&) {
        f.push_back(d.force());
        max_used = std::max(max_used, d.last_substeps());
      });
  if (expect_fixed) {
    EXPECT_EQ(max_used, substeps) << "the stability bound raised the count";
  }
  return f;
}
double MaxAbsDiff(const std::vector<double>& a, const std::vector<double>& b) {
  double e = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) e = std::max(e, std::abs(a[k] - b[k]));
  return e;
}
double MaxAbs(const std::vector<double>& a) {
  double e = 0.0;
  for (double v : a) e = std::max(e, std::abs(v));
  return e;
}

// RK4 order on a smooth stroke with no reversal of x' - y' (a reversal is a kink of |x' - y'|
// in the z equation, which limits any fixed-step scheme to lower order locally).
TEST(SpencerBoucWen, Rk4SubstepsConvergeWithOrderFour) {
  const double amp = 0.015, T = 0.2;
  const auto stroke = [=](double t) {
    return Motion{0.5 * amp * (1.0 - std::cos(kPi * t / T)),
                  0.5 * amp * kPi / T * std::sin(kPi * t / T), 0.0};
  };
  for (double volts : {0.0, 2.25}) {
    const auto ref = Forces(1024, stroke, volts, 0.75 * T, true);
    std::vector<double> err;
    const int counts[] = {8, 16, 32, 64};
    for (int n : counts) err.push_back(MaxAbsDiff(Forces(n, stroke, volts, 0.75 * T, true), ref));
    std::printf("  [spencer] %.2f V smooth stroke: errors", volts);
    for (double e : err) std::printf(" %.3g", e);
    std::printf(" N; orders");
    for (std::size_t k = 0; k + 1 < err.size(); ++k)
      std::printf(" %.2f", std::log2(err[k] / err[k + 1]));
    std::printf("\n");
    EXPECT_NEAR(std::log2(err[1] / err[2]), 4.0, 0.3) << volts << " V";
    EXPECT_NEAR(std::log2(err[2] / err[3]), 4.0, 0.3) << volts << " V";
  }
}

// The default substep count is accurate at the Spencer et al. test condition.
TEST(SpencerBoucWen, DefaultSubstepsAreAccurateOnHarmonicCycles) {
  const int n_default = Spencer1997Params().substeps;
  for (double volts : {0.0, 2.25}) {
    const auto ref = Forces(1024, Harmonic(0.015, 2.5), volts, 1.2);
    std::vector<double> err;
    const int counts[] = {8, 16, 32, 64};
    for (int n : counts)
      err.push_back(MaxAbsDiff(Forces(n, Harmonic(0.015, 2.5), volts, 1.2), ref));
    std::printf("  [spencer] %.2f V, 1.5 cm at 2.5 Hz: max error / peak for 8..64 substeps:",
                volts);
    for (double e : err) std::printf(" %.2e", e / MaxAbs(ref));
    std::printf("\n");
    const double e_default = MaxAbsDiff(Forces(n_default, Harmonic(0.015, 2.5), volts, 1.2), ref);
    EXPECT_LT(e_default / MaxAbs(ref), 2e-3) << volts << " V";
    EXPECT_LT(err[3], err[0]);  // converging
  }
}

// Spencer et al. (1997) Fig. 4 (2.5 Hz, 1.5 cm): we recall peak forces of roughly 0.5 kN at 0 V
// and roughly 1.5 kN at 2.25 V, but are not certain of the exact plotted numbers; the test
// asserts the ordering and the sign of the dissipated energy, and prints the values.
TEST(SpencerBoucWen, PeakForcesAtSpencerTestCondition) {
  const SpencerBoucWenParams p = Spencer1997Params();
  double peak[2] = {0, 0}, work[2] = {0, 0};
  const double volts[2] = {0.0, 2.25};
  for (int k = 0; k < 2; ++k) {
    SpencerBoucWenDamper d(p);
    const double h = 1.0 / 4096;
    double f_prev = 0.0, v_prev = 0.0;
    Drive(
        d, h, 4096, Harmonic(0.015, 2.5), [&](double) { return volts[k]; },
        [&](double t, const Motion& m) {
          if (t > 0.6) {  // the last cycle (0.6-1.0 s)
            peak[k] = std::max(peak[k], std::abs(d.force()));
            work[k] += 0.5 * h * (f_prev * v_prev + d.force() * m.v);
          }
          f_prev = d.force();
          v_prev = m.v;
        });
  }
  std::printf(
      "  [spencer] 2.5 Hz, 1.5 cm: peak |F| %.0f N at 0 V, %.0f N at 2.25 V; work/cycle "
      "%.1f J, %.1f J\n",
      peak[0], peak[1], work[0], work[1]);
  EXPECT_GT(peak[1], 2.0 * peak[0]);
  EXPECT_GT(work[0], 0.0);
  EXPECT_GT(work[1], work[0]);
  EXPECT_LT(peak[1], 3000.0);  // a 3 kN damper
}

// Power balance: F x' - dE/dt = c1 y'^2 + c0 (x' - y')^2 + alpha z (x' - y'),
// E = k0 (x - y)^2/2 + k1 (x - x0)^2/2; the Bouc-Wen loop area int z d(x - y) is positive.
TEST(SpencerBoucWen, HarmonicCycleEnergyBalance) {
  const SpencerBoucWenParams p = Spencer1997Params();
  for (double volts : {0.0, 1.0, 2.25}) {
    SpencerBoucWenDamper d(p);
    const double h = 1.0 / 8192;
    // Let the voltage filter settle at rest first.
    for (int j = 0; j < 100; ++j) d.Advance(h, Motion{}, Motion{}, volts);
    const auto parts = [&](const Motion& m, double* yd) {
      const double u = d.u();
      const double alpha = p.alpha_a + p.alpha_b * u, c0 = p.c0a + p.c0b * u,
                   c1 = p.c1a + p.c1b * u;
      *yd = (alpha * d.z() + c0 * m.v + p.k0 * (m.x - d.y())) / (c0 + c1);
      const double r = m.v - *yd;
      return std::pair{c1 * *yd * *yd + c0 * r * r, alpha * d.z() * r};
    };
    const auto stored = [&](const Motion& m) {
      return 0.5 * p.k0 * (m.x - d.y()) * (m.x - d.y()) + 0.5 * p.k1 * (m.x - p.x0) * (m.x - p.x0);
    };
    const auto x = Harmonic(0.015, 2.5);
    Motion m = x(0.0);
    // The balance starts after the first step (force() before it is the Reset value 0).
    double e_start = 0.0, yd = 0.0;
    double power_prev = 0.0, visc_prev = 0.0, hyst_prev = 0.0;
    double work = 0.0, viscous = 0.0, hysteretic = 0.0;
    const int n = 2 * 3277;  // two cycles at 2.5 Hz (0.8 s)
    for (int j = 0; j < n; ++j) {
      const double t = (j + 1) * h;
      const Motion next = x(t);
      d.Advance(h, m, next, volts);
      const auto [visc, hyst] = parts(next, &yd);
      const double power = d.force() * next.v;
      if (j == 0) {
        e_start = stored(next);
      } else {
        work += 0.5 * h * (power_prev + power);
        viscous += 0.5 * h * (visc_prev + visc);
        hysteretic += 0.5 * h * (hyst_prev + hyst);
      }
      power_prev = power;
      visc_prev = visc;
      hyst_prev = hyst;
      m = next;
    }
    const double de = stored(m) - e_start;
    EXPECT_GT(work, 0.0);
    EXPECT_GT(hysteretic, 0.0);
    EXPECT_NEAR(work - de, viscous + hysteretic, 1e-3 * work) << volts << " V";
    std::printf("  [spencer] %.2f V: work %.2f J = viscous %.2f J + Bouc-Wen %.2f J (+dE %.2e J)\n",
                volts, work, viscous, hysteretic, de);
  }
}

TEST(SpencerBoucWen, ValidationNamesTheBadField) {
  SpencerBoucWenParams p = Spencer1997Params();
  p.gamma = 2.0 * p.beta;
  try {
    SpencerBoucWenDamper d(p);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'spencer_bouc_wen.gamma'"), std::string::npos)
        << e.what();
  }
  p = Spencer1997Params();
  p.substeps = 0;
  EXPECT_THROW(SpencerBoucWenDamper{p}, ConfigError);
  p = Spencer1997Params();
  p.eta = -1.0;
  EXPECT_THROW(SpencerBoucWenDamper{p}, ConfigError);
  EXPECT_THROW(SpencerBoucWenDamper{SpencerBoucWenParams{}}, ConfigError);  // all zero
}

TEST(SpencerBoucWen, CommandIsClampedAndAdvanceAllocatesNothing) {
  SpencerBoucWenDamper d(Spencer1997Params());
  EXPECT_EQ(d.force(), 0.0);
  std::size_t allocations = 0;
  {
    testing::AllocationCounter counter;
    const auto x = Harmonic(0.01, 2.0);
    for (int j = 0; j < 1024; ++j) d.Advance(1.0 / 1024, x(j / 1024.0), x((j + 1) / 1024.0), 10.0);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_NEAR(d.u(), 2.25, 1e-9);
  d.Advance(1.0 / 1024, Motion{}, Motion{}, -3.0);
  EXPECT_LT(d.u(), 2.25);
  EXPECT_TRUE(d.healthy());
  d.Reset();
  EXPECT_EQ(d.force(), 0.0);
  EXPECT_EQ(d.u(), 0.0);
}

}  // namespace spencer_bouc_wen_test
}  // namespace rths::dampers
