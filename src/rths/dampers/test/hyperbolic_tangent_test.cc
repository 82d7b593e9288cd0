#include "rths/dampers/hyperbolic_tangent.h"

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
namespace hyperbolic_tangent_test {

constexpr double kPi = std::numbers::pi;

// Holds the rod at rest with a command until the coil and field have settled.
void Settle(HyperbolicTangentDamper& d, double command, double seconds = 0.5) {
  const Motion rest{};
  const int n = static_cast<int>(seconds * 1024);
  for (int k = 0; k < n; ++k) d.Advance(1.0 / 1024, rest, rest, command);
}

// ---------------------------------------------------------------------------------------------
// Exact steady solution at constant rod velocity (derived in hyperbolic_tangent.h): with
// x = x0 + v t, y = alpha + beta t solves the ODE exactly (y" = 0) when
//   beta  = k1 v / (k1 + k2)
//   alpha = [k1 x0 + c1 (v - beta) - c2 beta - f0 tanh(beta/v0)] / (k1 + k2)
// and then F = k2 y + c2 beta + f0 tanh(beta/v0). Every other solution converges to it.
TEST(HyperbolicTangent, ConstantVelocityForceMatchesExactSteadySolution) {
  const MrTanhParams p = Mr200kNInitialGuess();
  struct Case {
    double current, v, seconds;
  };
  const Case cases[] = {{2.5, 0.001, 10.0}, {2.5, 0.05, 2.0},   {2.5, -0.1, 2.0},
                        {0.0, 0.05, 2.0},   {0.0, 0.002, 10.0}, {7.5, 0.02, 2.0}};
  for (const Case& c : cases) {
    HyperbolicTangentDamper d(p);
    Settle(d, c.current, 1.5);
    const TanhCoefficients k = p.CoefficientsAt(d.field_current());
    const double x0 = -0.5 * c.v * c.seconds;
    const double h = 1.0 / 1024;
    const int n = static_cast<int>(c.seconds * 1024);
    // From rest at x0 (a jump of the rod position at rest is harmless: y starts at 0).
    Motion m{x0, c.v, 0.0};
    for (int j = 0; j < n; ++j) {
      const Motion next{x0 + c.v * (j + 1) * h, c.v, 0.0};
      d.Advance(h, m, next, c.current);
      m = next;
    }
    const double t = n * h;
    const double beta = k.k1 * c.v / (k.k1 + k.k2);
    const double th = std::tanh(beta / k.v0);
    const double alpha =
        (k.k1 * x0 + k.c1 * (c.v - beta) - k.c2 * beta - k.f0 * th) / (k.k1 + k.k2);
    const double y = alpha + beta * t;
    const double f = k.k2 * y + k.c2 * beta + k.f0 * th;
    EXPECT_NEAR(d.internal_velocity(), beta, 1e-7 * std::abs(c.v)) << c.current << " A, " << c.v;
    EXPECT_NEAR(d.internal_displacement(), y, 1e-9) << c.current << " A, " << c.v;
    EXPECT_NEAR(d.force(), f, 1e-6 * std::abs(f)) << c.current << " A, " << c.v;
  }
}

// Seed 002, Fig. 7 text: ~168 kN at 2.5 A and a constant 50 mm/s; "about 225 kN" maximum;
// passive-off peak ~30 kN at the benchmark's damper velocities (0.1-0.2 m/s).
TEST(HyperbolicTangent, InitialGuessMatchesPublishedForceLevels) {
  const MrTanhParams p = Mr200kNInitialGuess();
  const auto steady = [&](double current, double v) {
    const TanhCoefficients k = p.CoefficientsAt(current);
    const double beta = k.k1 * v / (k.k1 + k.k2);  // force at y = 0 (mid-stroke)
    return k.c2 * beta + k.f0 * std::tanh(beta / k.v0);
  };
  EXPECT_NEAR(steady(2.5, 0.05), 168e3, 0.02 * 168e3);
  EXPECT_NEAR(steady(2.5, 0.2), 225e3, 0.05 * 225e3);
  EXPECT_GT(steady(0.0, 0.15), 25e3);
  EXPECT_LT(steady(0.0, 0.15), 35e3);
  EXPECT_NO_THROW(p.Validate());
}

// ---------------------------------------------------------------------------------------------
// Passivity: F x' - dE/dt = c1 (x' - y')^2 + c2 y'^2 + f0 y' tanh(y'/v0), E = k1 d^2/2 + k2 y^2/2
// + m y'^2/2; over harmonic cycles the input work equals the dissipated energy plus the change
// of stored energy, and the work per cycle is positive.
TEST(HyperbolicTangent, HarmonicCycleEnergyBalance) {
  const MrTanhParams p = Mr200kNInitialGuess();
  for (double current : {0.0, 2.5, 7.5}) {
    HyperbolicTangentDamper d(p);
    Settle(d, current);
    const double amp = 0.02, w = 2.0 * kPi * 1.0;
    const double h = 1.0 / 8192;
    const int n = 2 * 8192;  // two cycles
    const auto stored = [&](double x) {
      const TanhCoefficients k = p.CoefficientsAt(d.field_current());
      const double y = d.internal_displacement(), v = d.internal_velocity();
      return 0.5 * k.k1 * (x - y) * (x - y) + 0.5 * k.k2 * y * y + 0.5 * k.m * v * v;
    };
    const auto dissipation = [&](double xd) {
      const TanhCoefficients k = p.CoefficientsAt(d.field_current());
      const double v = d.internal_velocity();
      return k.c1 * (xd - v) * (xd - v) + k.c2 * v * v + k.f0 * v * std::tanh(v / k.v0);
    };
    const double e0 = stored(0.0);
    double work = 0.0, dissipated = 0.0, cycle_work = 0.0;
    double p_prev = 0.0, d_prev = dissipation(0.0);
    Motion m{};
    for (int j = 0; j < n; ++j) {
      const double t = (j + 1) * h;
      const Motion next{amp * (1.0 - std::cos(w * t)), amp * w * std::sin(w * t), 0.0};
      d.Advance(h, m, next, current);
      const double power = d.force() * next.v;
      const double diss = dissipation(next.v);
      work += 0.5 * h * (p_prev + power);
      dissipated += 0.5 * h * (d_prev + diss);
      if (j >= n / 2) cycle_work += 0.5 * h * (p_prev + power);
      p_prev = power;
      d_prev = diss;
      m = next;
    }
    const double de = stored(m.x) - e0;
    EXPECT_GT(cycle_work, 0.0);
    EXPECT_NEAR(work - de, dissipated, 2e-3 * dissipated) << current << " A";
    std::printf("  [tanh] %.1f A, 20 mm at 1 Hz: work/cycle %.1f J, balance residual %.2e\n",
                current, cycle_work, (work - de - dissipated) / dissipated);
  }
}

// ---------------------------------------------------------------------------------------------
// Convergence of the SDIRK(2) substepping on a harmonic test. The imposed motion is the
// piecewise-linear interpolant of exact samples on a 1/1024 s grid, so it is the same input
// for every substep count; the reference uses 256 substeps.
std::vector<double> HarmonicForces(const MrTanhParams& base, int substeps, double current,
                                   double freq, double amp, double seconds) {
  MrTanhParams p = base;
  p.substeps = substeps;
  HyperbolicTangentDamper d(p);
  Settle(d, current);
  const double h = 1.0 / 1024, w = 2.0 * kPi * freq;
  const int n = static_cast<int>(seconds * 1024);
  std::vector<double> f(n);
  // x = amp (1 - cos w t): starts from rest, consistent with the settled state.
  Motion m{};
  for (int j = 0; j < n; ++j) {
    const double t = (j + 1) * h;
    const Motion next{amp * (1.0 - std::cos(w * t)), amp * w * std::sin(w * t), 0.0};
    d.Advance(h, m, next, current);
    f[j] = d.force();
    m = next;
  }
  EXPECT_EQ(d.newton_failures(), 0);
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

TEST(HyperbolicTangent, SdirkSubstepsConvergeWithOrderTwo) {
  const MrTanhParams p = Mr200kNInitialGuess();
  for (double current : {2.5, 0.0}) {
    const auto ref = HarmonicForces(p, 1024, current, 1.0, 0.02, 1.25);
    std::vector<double> err;
    for (int n : {2, 4, 8, 16, 32})
      err.push_back(MaxAbsDiff(HarmonicForces(p, n, current, 1.0, 0.02, 1.25), ref));
    std::printf("  [tanh] %.1f A: max force error vs 1024 substeps (peak %.1f kN):", current,
                MaxAbs(ref) / 1e3);
    for (double e : err) std::printf(" %.3g", e);
    std::printf(" N\n  [tanh] observed orders:");
    for (std::size_t k = 0; k + 1 < err.size(); ++k)
      std::printf(" %.2f", std::log2(err[k] / err[k + 1]));
    std::printf("\n");
    // Asymptotic range: 8 -> 16 -> 32 substeps (h = 122, 61, 31 us).
    EXPECT_NEAR(std::log2(err[2] / err[3]), 2.0, 0.3) << current << " A";
    EXPECT_NEAR(std::log2(err[3] / err[4]), 2.0, 0.3) << current << " A";
  }
}

TEST(HyperbolicTangent, LoopStepWithFewSubstepsIsWithinOnePercent) {
  const MrTanhParams p = Mr200kNInitialGuess();
  // The benchmark's damper sees ~0.1-0.2 m/s; 20 mm at 1 Hz (0.126 m/s) and 10 mm at 3 Hz.
  struct Case {
    double current, freq, amp;
  };
  for (const Case c : {Case{2.5, 1.0, 0.02}, Case{0.0, 1.0, 0.02}, Case{2.5, 3.0, 0.01}}) {
    const auto ref = HarmonicForces(p, 256, c.current, c.freq, c.amp, 1.25);
    for (int n : {1, 2, 4}) {
      const double rel =
          MaxAbsDiff(HarmonicForces(p, n, c.current, c.freq, c.amp, 1.25), ref) / MaxAbs(ref);
      std::printf(
          "  [tanh] h = 1/1024 s, %d substep(s), %.1f A, %.0f Hz: max error %.3f%% of peak\n", n,
          c.current, c.freq, 100.0 * rel);
      EXPECT_LT(rel, 0.01);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Seed 002, Figs. 6-7 (qualitative), at a constant 50 mm/s.
struct StepRecord {
  std::vector<double> t, f;
};
// Settles at constant velocity with `before`, then from t = 0 applies `after` for `switch_at`
// seconds and `later` from then on (switch_at < 0: `after` throughout).
StepRecord Record(double before, double after, double seconds, double switch_at = -1.0,
                  double later = 0.0) {
  HyperbolicTangentDamper d(Mr200kNInitialGuess());
  const double v = 0.05, h = 1.0 / 1024, pre_seconds = 0.6;
  const int n_pre = static_cast<int>(pre_seconds * 1024), n = static_cast<int>(seconds * 1024);
  // Centre the stroke over the record so the k2 y drift stays small.
  const double x_start = -v * (pre_seconds + 0.5 * seconds);
  Motion m{x_start, v, 0.0};
  StepRecord r;
  for (int j = 0; j < n_pre + n; ++j) {
    const Motion next{x_start + v * (j + 1) * h, v, 0.0};
    const double t = (j - n_pre) * h;  // start of this step relative to the switch
    const double command =
        j < n_pre ? before : ((switch_at >= 0.0 && t >= switch_at) ? later : after);
    d.Advance(h, m, next, command);
    m = next;
    if (j >= n_pre) {
      r.t.push_back((j - n_pre + 1) * h);
      r.f.push_back(d.force());
    }
  }
  return r;
}

// First time the force crosses `level` upwards (rising) or downwards; -1 when it never does.
double CrossingTime(const StepRecord& r, double level, bool rising) {
  for (std::size_t k = 0; k < r.f.size(); ++k)
    if (rising ? r.f[k] >= level : r.f[k] <= level) return r.t[k];
  return -1.0;
}

TEST(HyperbolicTangent, OverDrivenCurrentRaisesForceFaster) {
  const StepRecord off = Record(0.0, 0.0, 0.5);
  const StepRecord on = Record(2.5, 2.5, 0.5);
  const double f_off = off.f.back(), f_on = on.f.back();
  const double level = f_off + 0.9 * (f_on - f_off);
  const double t25 = CrossingTime(Record(0.0, 2.5, 0.5), level, true);
  const double t75 = CrossingTime(Record(0.0, 7.5, 0.5), level, true);
  std::printf(
      "  [tanh] 50 mm/s: passive-off %.1f kN, 2.5 A %.1f kN; 90%% rise: 2.5 A step "
      "%.1f ms, 7.5 A step %.1f ms\n",
      f_off / 1e3, f_on / 1e3, 1e3 * t25, 1e3 * t75);
  EXPECT_GT(t25, 0.010);  // a force rise over a few tens of ms
  EXPECT_LT(t25, 0.100);
  EXPECT_GT(t75, 0.0);
  EXPECT_LT(t75, 0.6 * t25);  // clearly faster when over-driven
}

TEST(HyperbolicTangent, BackDrivenCurrentDropsForceFasterThenReversesIt) {
  const double f_off = Record(0.0, 0.0, 0.5).f.back();
  const double f_on = Record(2.5, 2.5, 0.5).f.back();
  const double level = f_off + 0.1 * (f_on - f_off);
  const StepRecord zero = Record(2.5, 0.0, 0.6);
  const StepRecord back = Record(2.5, -7.5, 0.6);
  const double t0 = CrossingTime(zero, level, false);
  const double tb = CrossingTime(back, level, false);
  // Held too long, the field builds up in the opposite direction: the force rises again.
  const auto min_it = std::min_element(back.f.begin(), back.f.end());
  const double f_min = *min_it, t_min = back.t[min_it - back.f.begin()];
  std::printf(
      "  [tanh] 50 mm/s from 2.5 A (%.1f kN): 90%% decay with 0 A %.1f ms, with -7.5 A "
      "%.1f ms; -7.5 A held: min %.1f kN at %.1f ms, %.1f kN at %.0f ms\n",
      f_on / 1e3, 1e3 * t0, 1e3 * tb, f_min / 1e3, 1e3 * t_min, back.f.back() / 1e3,
      1e3 * back.t.back());
  EXPECT_GT(t0, 0.0);
  EXPECT_GT(tb, 0.0);
  EXPECT_LT(tb, 0.5 * t0);                                 // much faster with back-driving
  EXPECT_LT(t_min, 0.15);                                  // the minimum comes early...
  EXPECT_GT(back.f.back(), f_min + 0.5 * (f_on - f_off));  // ...then the force rises again
  // With 0 A the decay is monotone towards the passive level (no reversal).
  EXPECT_NEAR(zero.f.back(), f_off, 0.02 * (f_on - f_off));
}

// Seed 002 Fig. 7 protocol: -7.5 A for a while, then 0 A. A short back-drive cuts the decay
// time; a long one overshoots into a field of the opposite sign and the force comes back.
TEST(HyperbolicTangent, BackDrivingForAShortTimeThenZeroIsFastestDecay) {
  const double f_off = Record(0.0, 0.0, 0.5).f.back();
  const double f_on = Record(2.5, 2.5, 0.5).f.back();
  const double level = f_off + 0.1 * (f_on - f_off);
  const double t0 = CrossingTime(Record(2.5, 0.0, 0.6), level, false);
  std::printf("  [tanh] Fig. 7 protocol, 10%% level %.1f kN: 0 A %.1f ms;", level / 1e3, 1e3 * t0);
  double best = 1.0;
  for (double duration : {0.02, 0.03, 0.2}) {
    const StepRecord r = Record(2.5, -7.5, 0.6, duration, 0.0);
    const double tb = CrossingTime(r, level, false);
    const double f_after =
        *std::max_element(r.f.begin() + static_cast<long>(0.3 * 1024), r.f.end());
    std::printf(" -7.5 A for %.0f ms: %.1f ms (max after 0.3 s %.1f kN);", 1e3 * duration, 1e3 * tb,
                f_after / 1e3);
    EXPECT_GT(tb, 0.0);
    EXPECT_LT(tb, t0) << duration;
    if (duration < 0.1) best = std::min(best, tb);
    if (duration > 0.1) {
      // 200 ms of back-driving built a reverse field: the force had risen again before 0 A.
      const double f_200 = r.f[static_cast<std::size_t>(0.2 * 1024) - 1];
      EXPECT_GT(f_200, f_off + 0.5 * (f_on - f_off));
    }
  }
  std::printf("\n");
  EXPECT_LT(best, 0.5 * t0);
}

// ---------------------------------------------------------------------------------------------
TEST(HyperbolicTangent, ValidationRejectsNonMonotoneOrNonPositivePolynomials) {
  const auto expect_error = [](const MrTanhParams& p, const std::string& needle) {
    try {
      HyperbolicTangentDamper d(p);
      ADD_FAILURE() << "expected ConfigError containing " << needle;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  MrTanhParams p = Mr200kNInitialGuess();
  // f0 = 14 kN + 50 kN/A i - 20 kN/A^2 i^2 peaks at 1.25 A: not non-decreasing on [0, 7.5].
  p.f0.a = {14e3, 50e3, -20e3, 0.0, 0.0};
  expect_error(p, "key 'hyperbolic_tangent.f0'");
  expect_error(p, "non-decreasing");
  // A cubic term hidden in the middle of the interval: p' = 1 - 3 (i - 3)^2 ... dips in (0, 7.5).
  p = Mr200kNInitialGuess();
  p.c2.a = {1e5, 1e4, -3e3, 250.0, 0.0};  // p' = 1e4 - 6e3 i + 750 i^2, min at 4 A: -2000
  expect_error(p, "key 'hyperbolic_tangent.c2'");
  // Declared non-increasing but increasing.
  p = Mr200kNInitialGuess();
  p.m.monotonicity = Monotonicity::kNonIncreasing;
  p.m.a = {100.0, 1.0, 0.0, 0.0, 0.0};
  expect_error(p, "key 'hyperbolic_tangent.m'");
  // Monotone but not positive at 0 A.
  p = Mr200kNInitialGuess();
  p.v0.a = {-1e-3, 1e-3, 0.0, 0.0, 0.0};
  expect_error(p, "not positive");
  p = Mr200kNInitialGuess();
  p.substeps = 0;
  expect_error(p, "key 'hyperbolic_tangent.substeps' = 0");
  p = Mr200kNInitialGuess();
  p.driver.field_time_constant = 0.0;
  expect_error(p, "key 'hyperbolic_tangent.driver.field_time_constant'");
  // A decreasing polynomial declared as such is fine.
  p = Mr200kNInitialGuess();
  p.v0.monotonicity = Monotonicity::kNonIncreasing;
  p.v0.a = {6e-3, -2e-4, 0.0, 0.0, 0.0};
  EXPECT_NO_THROW(HyperbolicTangentDamper{p});
}

TEST(HyperbolicTangent, ResetReturnsToRestAndAdvanceAllocatesNothing) {
  MrTanhParams p = Mr200kNInitialGuess();
  p.substeps = 3;
  HyperbolicTangentDamper d(p);
  EXPECT_EQ(d.force(), 0.0);
  EXPECT_EQ(d.name(), "hyperbolic_tangent");
  const double h = 1.0 / 1024, w = 2.0 * kPi * 2.0;
  Motion m{};
  std::size_t allocations = 0;
  {
    testing::AllocationCounter counter;
    for (int j = 0; j < 2048; ++j) {
      const double t = (j + 1) * h;
      const Motion next{0.02 * std::sin(w * t), 0.02 * w * std::cos(w * t), 0.0};
      const double command =
          (j / 100) % 4 == 0 ? 2.5 : ((j / 100) % 4 == 1 ? -7.5 : 7.5 * std::sin(t));
      d.Advance(h, m, next, command);
      m = next;
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(d.healthy());
  EXPECT_NE(d.force(), 0.0);
  EXPECT_NE(d.current(), 0.0);
  d.Reset();
  EXPECT_EQ(d.force(), 0.0);
  EXPECT_EQ(d.current(), 0.0);
  EXPECT_EQ(d.internal_displacement(), 0.0);
  EXPECT_TRUE(d.healthy());
}

TEST(HyperbolicTangent, NonFiniteInputMakesItUnhealthy) {
  HyperbolicTangentDamper d(Mr200kNInitialGuess());
  const Motion bad{std::nan(""), 0.0, 0.0};
  d.Advance(1.0 / 1024, Motion{}, bad, 2.5);
  EXPECT_FALSE(d.healthy());
  d.Reset();
  EXPECT_TRUE(d.healthy());
}

}  // namespace hyperbolic_tangent_test
}  // namespace rths::dampers
