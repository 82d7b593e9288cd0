#include "rths/dampers/bmm_damper.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "rths/core/error.h"
#include "rths/core/testing/limit_malloc.h"

namespace rths::dampers {
namespace bmm_damper_test {

constexpr double kPi = std::numbers::pi;

// ---------------------------------------------------------------------------------------------
// Independent reference for Eq. (9): the slot flow rate of the bi-plastic Bingham law computed
// from its definition, q/w = (2/G²) ∫0^τw τ γ̇(τ) dτ (composite Simpson on the piecewise-linear
// γ̇, split at τ1 and τ3), inverted for τ_w by bisection. Nothing of the cubic is used.
double ShearRate(const BmmFluid& f, double tau) {
  if (tau <= f.tau1) return 0.0;
  if (tau <= f.tau3) return (tau - f.tau1) / f.mu1;
  return (tau - f.tau2) / (f.alpha * f.mu1);
}

double Simpson(const BmmFluid& f, double a, double b) {
  if (b <= a) return 0.0;
  const int n = 200;
  const double h = (b - a) / n;
  double s = a * ShearRate(f, a) + b * ShearRate(f, b);
  for (int k = 1; k < n; ++k) {
    const double t = a + k * h;
    s += (k % 2 ? 4.0 : 2.0) * t * ShearRate(f, t);
  }
  return s * h / 3.0;
}

// Flow rate (m³/s) through the slot of width w and gap h at wall stress tau_w.
double SlotFlow(const BmmFluid& f, double tau_w, double w, double h) {
  const double g = 2.0 * tau_w / h;
  const double lo = std::min(tau_w, f.tau1), mid = std::min(tau_w, f.tau3);
  const double integral = Simpson(f, lo, mid) + Simpson(f, mid, tau_w);
  return 2.0 * w / (g * g) * integral;
}

double WallStressByBisection(const BmmFluid& f, double q, double w, double h) {
  double lo = f.tau1, hi = f.tau1 + 10.0;
  while (SlotFlow(f, hi, w, h) < q) hi *= 2.0;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (SlotFlow(f, mid, w, h) < q ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Steady force at constant piston velocity v (Q = A_a v, Q̇ = 0, v̇ = 0): Eq. (11), (13).
double SteadyForce(const BmmDamper& d, double current, double v) {
  const BmmParams& p = d.params();
  const BmmFluid f = d.FluidAt(current);
  const double aa = p.piston_area - p.rod_area, q = aa * v;
  const double tau = WallStressByBisection(f, std::abs(q), p.gap_area / p.gap, p.gap);
  const double dp = 2.0 * tau * p.effective_length / p.gap * std::tanh(p.tanh_gain * q);
  return aa * dp + p.friction_force * std::tanh(p.friction_gain * v) + p.correction_force;
}

// Drives the damper at constant velocity v for `seconds` (1 ms steps) from x = 0; returns the
// mean force over the last half.
double ConstantVelocityForce(BmmDamper& d, double current, double v, double seconds) {
  const double h = 1e-3;
  const int n = static_cast<int>(std::lround(seconds / h));
  Motion m{};
  double sum = 0.0;
  int count = 0;
  for (int k = 1; k <= n; ++k) {
    const Motion next{v * k * h, v, 0.0};
    d.Advance(h, m, next, current);
    m = next;
    if (k > n / 2) {
      sum += d.force();
      ++count;
    }
  }
  return sum / count;
}

// Sine x = X sin(2π f t) at 1 ms, force sampled every step.
std::vector<double> SineForces(BmmDamper& d, double current, double x_amp, double freq,
                               double seconds, double h = 1e-3) {
  const int n = static_cast<int>(std::lround(seconds / h));
  const double w = 2 * kPi * freq;
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(n));
  Motion m{0.0, x_amp * w, 0.0};
  for (int k = 1; k <= n; ++k) {
    const double t = k * h;
    const Motion next{x_amp * std::sin(w * t), x_amp * w * std::cos(w * t), 0.0};
    d.Advance(h, m, next, current);
    m = next;
    out.push_back(d.force());
  }
  return out;
}

// ---------------------------------------------------------------------------------------------

TEST(BmmDamper, WallStressCubicMatchesFlowIntegralInBothBranches) {
  const BmmParams p = Seed003BmmParams();
  const BmmDamper d(p);
  const double w = p.gap_area / p.gap, h = p.gap;
  int branch2 = 0;
  for (double current : {0.0, 0.1, 0.4, 1.0}) {
    const BmmFluid f = d.FluidAt(current);
    const double n3 = f.tau3 * (1 - 1.5 * f.delta + 0.5 * std::pow(f.delta, 3));
    for (double ratio : {1e-6, 1e-3, 0.1, 0.5, 0.99, 1.01, 3.0, 30.0, 1e3}) {
      const double n = ratio * n3;
      const double q = n * w * h * h / (6.0 * f.mu1);
      double slope = 0.0;
      const double tau = BiplasticWallStress(f, n, &slope);
      const double ref = WallStressByBisection(f, q, w, h);
      EXPECT_NEAR(tau, ref, 1e-6 * ref) << "I " << current << " N/N3 " << ratio;
      if (tau > f.tau3) ++branch2;
      // Analytic slope against a central difference of the cubic root.
      const double dn = 1e-6 * n;
      const double fd = (BiplasticWallStress(f, n + dn) - BiplasticWallStress(f, n - dn)) / (2 * dn);
      EXPECT_NEAR(slope, fd, 1e-4 * std::abs(fd) + 1e-12) << "I " << current << " N/N3 " << ratio;
    }
    // Continuity at the branch boundary, and the yield stress at zero flow.
    EXPECT_NEAR(BiplasticWallStress(f, n3 * (1 - 1e-12)), f.tau3, 1e-6 * f.tau3);
    EXPECT_NEAR(BiplasticWallStress(f, n3 * (1 + 1e-12)), f.tau3, 1e-6 * f.tau3);
    EXPECT_DOUBLE_EQ(BiplasticWallStress(f, 0.0), f.tau1);
  }
  EXPECT_GT(branch2, 8);
}

TEST(BmmDamper, YieldStressCubicMatchesTable3InPascal) {
  const BmmParams p = Seed003BmmParams();
  // Table 3, τ1 (10³ Pa) at 0, 0.1, ..., 1.0 A; the cubic is a fit, within 0.1e3 Pa of each.
  const double table[] = {0, 0.06, 0.17, 0.40, 0.60, 0.91, 1.16, 1.47, 1.70, 1.95, 2.04};
  for (int k = 0; k <= 10; ++k) {
    EXPECT_NEAR(p.YieldStressAt(0.1 * k), table[k] * 1e3, 0.1e3) << "I = " << 0.1 * k;
  }
}

// Constant velocity: the integrated force equals the exact steady force of Eq. (9)–(13) (from
// the independent flow integral above). Reports the seed 003 Fig. 9 check (0.4 A, 0.01 m/s,
// about 500 N) as measured.
TEST(BmmDamper, ConstantVelocityForceMatchesSteadySolution) {
  const BmmParams p = Seed003BmmParams();
  struct Case {
    double current, v;
  };
  for (const Case c : {Case{0.4, 0.01}, Case{0.4, -0.01}, Case{0.0, 0.05}, Case{1.0, 0.1},
                       Case{0.7, -0.2}}) {
    BmmDamper d(p);
    const double f = ConstantVelocityForce(d, c.current, c.v, 0.4);
    const double ref = SteadyForce(d, c.current, c.v);
    EXPECT_NEAR(f, ref, 2e-3 * std::abs(ref)) << "I " << c.current << " v " << c.v;
    EXPECT_EQ(d.newton_failures(), 0);
    if (c.current == 0.4 && c.v == 0.01) {
      std::printf("BMM steady force at 0.4 A, 0.01 m/s: %.1f N (seed 003 Fig. 9: ~500 N, %+.1f %%)\n",
                  f, 100.0 * (f / 500.0 - 1.0));
    }
  }
}

// Seed 003 Fig. 6: 1 Hz, 10 mm sine, 0 to 1 A in 0.1 A steps: the force rises with current.
TEST(BmmDamper, ForceRisesMonotonicallyWithCurrentAt1Hz10mm) {
  const BmmParams p = Seed003BmmParams();
  double last_peak = 0.0, last_mean = 0.0;
  for (int k = 0; k <= 10; ++k) {
    BmmDamper d(p);
    const auto f = SineForces(d, 0.1 * k, 0.010, 1.0, 2.0);
    double peak = 0.0, mean = 0.0;
    for (std::size_t j = f.size() / 2; j < f.size(); ++j) {
      peak = std::max(peak, std::abs(f[j]));
      mean += std::abs(f[j]);
    }
    mean /= static_cast<double>(f.size() - f.size() / 2);
    std::printf("1 Hz 10 mm, %.1f A: peak %.1f N, mean |F| %.1f N\n", 0.1 * k, peak, mean);
    EXPECT_GT(peak, last_peak) << "I = " << 0.1 * k;
    EXPECT_GT(mean, last_mean) << "I = " << 0.1 * k;
    last_peak = peak;
    last_mean = mean;
    EXPECT_EQ(d.newton_failures(), 0);
  }
}

// Time-step convergence at the 1 ms HIL rate: 1 Hz, 10 mm, 0.4 A, forces compared at the 1 ms
// sample points with 1, 2, 4, 8 substeps against 256 substeps. The error must fall with the
// step (observed order reported) and be small at 1 substep.
TEST(BmmDamper, TimeStepConvergenceAtOneMillisecond) {
  BmmParams p = Seed003BmmParams();
  p.substeps = 256;
  BmmDamper ref_d(p);
  const auto ref = SineForces(ref_d, 0.4, 0.010, 1.0, 1.0);
  double peak = 0.0;
  for (double f : ref) peak = std::max(peak, std::abs(f));
  double last = 0.0;
  std::vector<double> errs;
  for (int s : {1, 2, 4, 8}) {
    p.substeps = s;
    BmmDamper d(p);
    const auto f = SineForces(d, 0.4, 0.010, 1.0, 1.0);
    double e = 0.0;
    for (std::size_t j = 0; j < f.size(); ++j) e += (f[j] - ref[j]) * (f[j] - ref[j]);
    e = std::sqrt(e / static_cast<double>(f.size()));
    errs.push_back(e);
    std::printf("substeps %d: RMS force error %.4g N (%.3g %% of peak %.1f N), order %.2f\n", s, e,
                100 * e / peak, peak, last > 0 ? std::log2(last / e) : 0.0);
    last = e;
  }
  for (std::size_t k = 1; k < errs.size(); ++k) EXPECT_LT(errs[k], 0.6 * errs[k - 1]);
  EXPECT_LT(errs[0], 0.02 * peak);
}

}  // namespace bmm_damper_test
}  // namespace rths::dampers

namespace rths::dampers {
namespace bmm_damper_test {

// Issue 4 item 3: colder fluid, more force. At constant velocity the ratio of the forces at 20,
// 31 and 45 °C equals that of the exact steady solutions with μ1(T) and τ1(T) of the model.
TEST(BmmDamper, ColdDamperGivesMoreForce) {
  BmmParams p = Seed003BmmParams();
  double last = 0.0;
  for (double t : {45.0, 31.0, 20.0}) {
    p.temperature_C = t;
    BmmDamper d(p);
    const double f = ConstantVelocityForce(d, 0.4, 0.05, 0.4);
    EXPECT_NEAR(f, SteadyForce(d, 0.4, 0.05), 2e-3 * f);
    std::printf("0.4 A, 0.05 m/s at %.0f °C: %.2f N (μ1 x%.3f, τ1 x%.3f)\n", t, f,
                p.ViscosityFactor(t), p.YieldStressFactor(t));
    EXPECT_GT(f, last) << t << " °C";
    last = f;
  }
  // set_temperature_C acts on a running damper: the viscosity changes, the yield stress does not
  // (issue 12 item 4: τ1 independent of temperature).
  const BmmParams ref = Seed003BmmParams();
  BmmDamper d(ref);
  d.set_temperature_C(20.0);
  EXPECT_DOUBLE_EQ(d.temperature_C(), 20.0);
  EXPECT_DOUBLE_EQ(d.FluidAt(0.4).tau1, ref.YieldStressAt(0.4));
  EXPECT_DOUBLE_EQ(d.FluidAt(0.4).mu1, ref.viscosity * ref.ViscosityFactor(20.0));
}

// Issue 12 item 4: the carrier viscosity law, Walther's equation as in ASTM D341, through the
// SpectraSyn 4 data-sheet points 19.0 mm²/s at 40 °C and 4.1 mm²/s at 100 °C (ASTM D445).
// (1) It reproduces the two published points within their stated precision (half a unit of
// the last digit given: 0.05 mm²/s). (2) It equals the closed form ν = 10^(10^(A − B log10 T))
// − 0.7 with A, B solved the other way round (from the second point: B = [z2 − z1]/[log10 T1 −
// log10 T2], A = z2 + B log10 T2; the ASTM D341 worksheet's eq. 6–7), at 20, 31, 45 °C. (3) The
// dynamic-viscosity factor is that ratio, 1 at T_ref, and the law is Walther's, not the
// Arrhenius one: log10 log10(ν + 0.7) is linear in log10 T at three temperatures.
TEST(BmmTemperature, WaltherLawReproducesTheDataSheetAndItsClosedForm) {
  const BmmParams p = Seed003BmmParams();
  ASSERT_EQ(p.viscosity_law, ViscosityLaw::kAstmD341);
  EXPECT_NEAR(p.CarrierKinematicViscosity(40.0), 19.0, 0.05);
  EXPECT_NEAR(p.CarrierKinematicViscosity(100.0), 4.1, 0.05);
  // Independent closed form.
  const auto z = [](double v) { return std::log10(std::log10(v + 0.7)); };
  const double lt1 = std::log10(40.0 + 273.15), lt2 = std::log10(100.0 + 273.15);
  const double b = (z(4.1) - z(19.0)) / (lt1 - lt2);
  const double a = z(4.1) + b * lt2;
  const auto nu = [&](double t) { return std::pow(10.0, std::pow(10.0, a - b * std::log10(t + 273.15))) - 0.7; };
  for (double t : {20.0, 31.0, 45.0, 40.0, 100.0}) {
    EXPECT_NEAR(p.CarrierKinematicViscosity(t), nu(t), 1e-10 * nu(t)) << t << " °C";
  }
  EXPECT_EQ(p.ViscosityFactor(45.0), 1.0);
  for (double t : {20.0, 31.0}) EXPECT_NEAR(p.ViscosityFactor(t), nu(t) / nu(45.0), 1e-12) << t;
  std::printf("carrier ν: %.2f / %.2f / %.2f mm²/s at 20 / 31 / 45 °C; μ1 ×%.3f (31 °C), ×%.3f (20 °C); B = %.4f\n",
              nu(20.0), nu(31.0), nu(45.0), p.ViscosityFactor(31.0), p.ViscosityFactor(20.0), b);
  // Walther-linear in (log T, log log(ν + 0.7)) at 20, 45 and 80 °C: the three slopes agree.
  const auto slope = [&](double t1, double t2) {
    return (z(p.CarrierKinematicViscosity(t1)) - z(p.CarrierKinematicViscosity(t2))) /
           (std::log10(t1 + 273.15) - std::log10(t2 + 273.15));
  };
  EXPECT_NEAR(slope(20.0, 45.0), -b, 1e-9);
  EXPECT_NEAR(slope(45.0, 80.0), -b, 1e-9);
  // The yield stress does not depend on temperature.
  EXPECT_EQ(p.YieldStressFactor(20.0), 1.0);
  EXPECT_EQ(p.YieldStressFactor(31.0), 1.0);
}

// Issue 12 item 4: the models built at 45 °C stay valid: at T_ref the force history under the
// new law is bit for bit the one under the earlier representative law (Arrhenius E/R = 2585 K,
// k_τ = 0.004 /K), for a 1 Hz 10 mm sine at 0, 0.4 and 1 A.
TEST(BmmTemperature, ForceAtTheReferenceTemperatureDoesNotDependOnTheLaw) {
  BmmParams now = Seed003BmmParams();
  BmmParams before = now;
  before.viscosity_law = ViscosityLaw::kArrhenius;
  before.viscosity_activation_K = 2585.0;
  before.yield_stress_temp_coeff = 0.004;
  now.temperature_C = before.temperature_C = 45.0;
  for (double current : {0.0, 0.4, 1.0}) {
    BmmDamper a(now), b(before);
    const auto fa = SineForces(a, current, 0.010, 1.0, 2.0);
    const auto fb = SineForces(b, current, 0.010, 1.0, 2.0);
    ASSERT_EQ(fa.size(), fb.size());
    for (std::size_t k = 0; k < fa.size(); ++k) ASSERT_EQ(fa[k], fb[k]) << current << " A, sample " << k;
  }
  // Away from T_ref they differ (the test would notice a law that ignored temperature).
  now.temperature_C = before.temperature_C = 20.0;
  BmmDamper a(now), b(before);
  EXPECT_NE(ConstantVelocityForce(a, 0.4, 0.05, 0.4), ConstantVelocityForce(b, 0.4, 0.05, 0.4));
}

// Carrier points that break the law's premises are configuration errors naming the key.
TEST(BmmTemperature, BadCarrierPointsAreRejected) {
  const auto error_of = [](const BmmParams& p) {
    try {
      p.Validate("f.toml", "parameters");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  BmmParams p = Seed003BmmParams();
  p.carrier_kv2_mm2_s = 30.0;  // thicker when hotter
  EXPECT_NE(error_of(p).find("parameters.carrier_kv2_mm2_s"), std::string::npos) << error_of(p);
  p = Seed003BmmParams();
  p.carrier_kv1_mm2_s = 1.5;  // below Walther's 2 mm²/s
  EXPECT_NE(error_of(p).find("parameters.carrier_kv1_mm2_s"), std::string::npos) << error_of(p);
  p = Seed003BmmParams();
  p.carrier_kv2_C = 40.2;  // same temperature
  EXPECT_NE(error_of(p).find("parameters.carrier_kv2_C"), std::string::npos) << error_of(p);
  p.viscosity_law = ViscosityLaw::kArrhenius;  // the carrier points are not used then
  EXPECT_EQ(error_of(p), "");
}

// The loop dissipates: ∮ F dx > 0 over a steady cycle, at every current.
TEST(BmmDamper, SineCycleDissipatesEnergy) {
  for (double current : {0.0, 0.5, 1.0}) {
    BmmDamper d(Seed003BmmParams());
    const double h = 1e-3, w = 2 * kPi * 2.0, x_amp = 0.01;
    Motion m{0.0, x_amp * w, 0.0};
    double work = 0.0, f_prev = d.force();
    for (int k = 1; k <= 1000; ++k) {
      const double t = k * h;
      const Motion next{x_amp * std::sin(w * t), x_amp * w * std::cos(w * t), 0.0};
      d.Advance(h, m, next, current);
      if (k > 500) work += 0.5 * (f_prev + d.force()) * (next.x - m.x);
      f_prev = d.force();
      m = next;
    }
    EXPECT_GT(work, 0.0) << current << " A";
  }
}

// The field lag: with τ_f the force after a current step follows the first-order field.
TEST(BmmDamper, FieldLagDelaysTheForce) {
  BmmParams p = Seed003BmmParams();
  p.field_time_constant = 0.02;
  BmmDamper lag(p), fast(Seed003BmmParams());
  ConstantVelocityForce(lag, 0.0, 0.01, 0.2);
  ConstantVelocityForce(fast, 0.0, 0.01, 0.2);
  Motion m{0.002, 0.01, 0.0};
  for (int k = 1; k <= 20; ++k) {
    const Motion next{m.x + 1e-5, 0.01, 0.0};
    lag.Advance(1e-3, m, next, 1.0);
    fast.Advance(1e-3, m, next, 1.0);
    m = next;
  }
  EXPECT_NEAR(lag.field_current(), 1.0 - std::exp(-1.0), 1e-12);
  EXPECT_LT(lag.force(), fast.force() - 10.0);
  EXPECT_DOUBLE_EQ(lag.current(), 1.0);
}

TEST(BmmDamper, AdvanceAllocatesNothing) {
  BmmDamper d(Seed003BmmParams());
  Motion m{};
  testing::AllocationCounter counter;
  for (int k = 1; k <= 100; ++k) {
    const Motion next{1e-5 * k, 0.01, 0.0};
    d.Advance(1e-3, m, next, 0.4);
    m = next;
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(d.healthy());
}

TEST(BmmDamper, ValidateNamesTheKey) {
  auto expect_key = [](BmmParams p, const char* key) {
    try {
      p.Validate("x.toml", "damper");
      ADD_FAILURE() << "no error for " << key;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  BmmParams p = Seed003BmmParams();
  p.gap = -1;
  expect_key(p, "damper.gap");
  p = Seed003BmmParams();
  p.rod_area = 2e-3;
  expect_key(p, "damper.rod_area");
  p = Seed003BmmParams();
  p.delta = 1.2;
  expect_key(p, "damper.delta");
  p = Seed003BmmParams();
  p.yield_stress_cubic = {-10.0, 0.0, 0.0, 0.0};
  expect_key(p, "damper.yield_stress_cubic");
  p = Seed003BmmParams();
  p.temperature_C = 500;
  expect_key(p, "damper.temperature_C");
  p = Seed003BmmParams();
  p.substeps = 0;
  expect_key(p, "damper.substeps");
  EXPECT_NO_THROW(Seed003BmmParams().Validate());
}

TEST(BmmDamper, ResetStartsAtStaticEquilibrium) {
  BmmDamper d(Seed003BmmParams());
  const Motion rest{};
  for (int k = 0; k < 200; ++k) d.Advance(1e-3, rest, rest, 0.4);
  EXPECT_NEAR(d.force(), Seed003BmmParams().correction_force, 1e-6);
  d.Reset();
  EXPECT_DOUBLE_EQ(d.force(), Seed003BmmParams().correction_force);
  EXPECT_DOUBLE_EQ(d.state()[0], 2e6);
}

}  // namespace bmm_damper_test
}  // namespace rths::dampers
