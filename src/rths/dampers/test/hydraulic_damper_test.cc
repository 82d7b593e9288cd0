#include "rths/dampers/hydraulic_damper.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "rths/core/error.h"
#include "rths/core/testing/limit_malloc.h"

namespace rths::dampers {
namespace hydraulic_damper_test {

constexpr double kPi = 3.14159265358979323846;

// Independent steady characteristic of the baseline (Eq. (9)-(10) with x_V' = x_V" = 0): orifice
// laws (with the documented transition, in its closed forward form), valve lift from the static
// force balance, both by bisection.
double Orifice(double cda, double dp, double rho, double pt) {
  if (cda <= 0 || dp <= 0) return 0;
  const double a = rho / (2 * cda * cda), qt2 = pt / a, r = dp / a;
  return std::sqrt((-qt2 + std::sqrt(qt2 * qt2 + 4 * r * r)) / 2);
}
struct SteadyBaseline {
  LagDamperSpec s = RepresentativeLagDamper();
  double secondary_cda = 0;  // > 0: refined, C_D,V,O A_V,O in series (Eq. (12))
  double ValveLift(double dpv) const {
    const auto& v = s.valve;
    const double av = kPi * v.seat_diameter * v.seat_diameter / 4;
    if (dpv <= v.cracking_pressure) return 0;
    auto g = [&](double x) {
      const double gx = v.gamma * x;
      return dpv * av *
                 (1 -
                  4 * v.cd0 * gx / (1 + gx) * (x / v.seat_diameter) * std::sin(2 * v.half_angle)) -
             v.stiffness * (x + v.cracking_pressure * av / v.stiffness);
    };
    double a = 0, b = 0.05;
    for (int i = 0; i < 200; ++i) {
      const double m = 0.5 * (a + b);
      (g(m) > 0 ? a : b) = m;
    }
    return 0.5 * (a + b);
  }
  double ValveCda(double x) const {
    const auto& v = s.valve;
    const double gx = v.gamma * x;
    return v.cd0 * gx / (1 + gx) * kPi * v.seat_diameter * std::sin(v.half_angle) * x;
  }
  // Flow through the valve branch at total Δp (refined: split Δp = Δp_V + Δp_V,O by bisection).
  double ValveFlow(double dp) const {
    const double rho = s.fluid_density;
    const double pt = s.transition_pressure;
    if (secondary_cda <= 0) return Orifice(ValveCda(ValveLift(dp)), dp, rho, pt);
    double a = 0, b = dp;  // Δp_V
    for (int i = 0; i < 200; ++i) {
      const double m = 0.5 * (a + b);
      const double qv = Orifice(ValveCda(ValveLift(m)), m, rho, pt);
      const double qo = Orifice(secondary_cda, dp - m, rho, pt);
      (qv < qo ? a : b) = m;
    }
    const double m = 0.5 * (a + b);
    return Orifice(ValveCda(ValveLift(m)), m, rho, pt);
  }
  double Force(double v) const {
    const double q = s.piston_area * v;
    auto flow = [&](double dp) {
      return Orifice(s.orifice_cd * s.orifice_area, dp, s.fluid_density, s.transition_pressure) +
             ValveFlow(dp);
    };
    double a = 0, b = 1e9;
    for (int i = 0; i < 200; ++i) {
      const double m = 0.5 * (a + b);
      (flow(m) < q ? a : b) = m;
    }
    return s.piston_area * 0.5 * (a + b);
  }
};

// Drives a damper through x(t) with velocity v(t) at step h for n steps; calls back after each.
void Drive(Damper& d, double h, int n, const std::function<Motion(double)>& m,
           const std::function<void(int, const Motion&)>& after = nullptr) {
  Motion m0 = m(0);
  for (int k = 0; k < n; ++k) {
    const Motion m1 = m((k + 1) * h);
    d.Advance(h, m0, m1, 0.0);
    if (after) after(k + 1, m1);
    m0 = m1;
  }
}

// Quasi-static force at the given speeds from a slow velocity ramp (0.1 m/s^2).
// The rod stays at x = 0 (volumes at mid stroke); the speed alone matters.
std::vector<double> RampForces(HydraulicDamper& d, const std::vector<double>& speeds, double u = 0,
                               double acc = 0.1) {
  const double h = 1e-3;
  std::vector<double> out;
  Motion m0{};
  std::size_t next = 0;
  for (int k = 1; next < speeds.size(); ++k) {
    const double t = k * h;
    Motion m1{0.0, acc * t, acc};
    d.Advance(h, m0, m1, u);
    if (m1.v >= speeds[next] - 1e-12) {
      out.push_back(d.force());
      ++next;
    }
    m0 = m1;
  }
  return out;
}

TEST(HydraulicDamper, LowFrequencyCurveMatchesSteadyOrificeValveCharacteristic) {
  HydraulicDamper d(MakeBaselineHydraulic(RepresentativeLagDamper()), "baseline");
  SteadyBaseline ref;
  const LagDamperSpec s = RepresentativeLagDamper();
  const double v_crack = s.orifice_cd * s.orifice_area *
                         std::sqrt(2 * s.valve.cracking_pressure / s.fluid_density) / s.piston_area;
  std::printf("  baseline: valves crack at %.2f mm/s (F_c = %.2f kN)\n", 1e3 * v_crack,
              1e-3 * s.piston_area * s.valve.cracking_pressure);
  // Below cracking the fluid lag is τ·dF/dt with τ = 2 C Δp / Q (~8 ms at 24 mm/s): a slow
  // 0.005 m/s^2 ramp keeps it under 0.5 %; above cracking 0.1 m/s^2 is quasi-static.
  const std::vector<double> v = {0.005, 0.015, 0.024, 0.035, 0.06, 0.1, 0.2, 0.35, 0.45};
  auto f = RampForces(d, {0.005, 0.015, 0.024}, 0.0, 0.005);
  d.Reset();
  const auto f_high = RampForces(d, {0.035, 0.06, 0.1, 0.2, 0.35, 0.45});
  f.insert(f.end(), f_high.begin(), f_high.end());
  ASSERT_EQ(f.size(), v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double fr = ref.Force(v[i]);
    std::printf("  v = %5.0f mm/s  F = %8.1f N  steady = %8.1f N  (%.3f %%)\n", 1e3 * v[i], f[i],
                fr, 100 * (f[i] - fr) / fr);
    EXPECT_NEAR(f[i], fr, 0.01 * fr) << "v = " << v[i];
  }
  // The documented representative point: about 15 kN at 350 mm/s, cracking near 25-30 mm/s.
  EXPECT_NEAR(ref.Force(0.35), 15e3, 1.5e3);
  EXPECT_GT(v_crack, 0.025);
  EXPECT_LT(v_crack, 0.030);
  EXPECT_GT(d.event_count(), 0);
  EXPECT_EQ(d.structural_case(), 2);
}

// One laminar passage plus a relief valve per direction: below cracking Δp is the exact
// solution of a linear ODE, so the opening time is known in closed form (and by bisection).
HydraulicDamperParams LaminarWithValves(double resistance) {
  HydraulicDamperParams p = MakeBaselineHydraulic(RepresentativeLagDamper());
  RestrictorParams lam;
  lam.kind = RestrictorKind::kLaminar;
  lam.resistance = resistance;
  p.branches[0].chain = {lam};
  return p;
}

// Valve-open dynamics re-implemented here (laminar + σ = +1 valve), RK4 at 1e-7 s with cubic
// Hermite interpolation of the lift between steps and bisection for the seat contact.
double ReferenceClosingTime(const HydraulicDamperParams& p, double r, double t_open,
                            const std::function<double(double)>& vel, double t1, double t2) {
  const ReliefValveParams& rv = p.valves[1];
  const double av = kPi * rv.seat_diameter * rv.seat_diameter / 4,
               xc = rv.cracking_pressure * av / rv.stiffness;
  const double cinv = p.bulk_modulus * (1 / p.volume1 + 1 / p.volume2);
  auto f = [&](double t, const std::array<double, 3>& s) {
    const double x = s[1], gx = rv.gamma * std::abs(x);
    const double cda =
        x > 0 ? rv.cd0 * gx / (1 + gx) * kPi * rv.seat_diameter * std::sin(rv.half_angle) * x : 0;
    // Same orifice law with transition pressure as the model (a Q sqrt(Q^2 + Qt^2) = Δp).
    double qv = 0;
    if (cda > 0) {
      const double a = p.fluid_density / (2 * cda * cda), qt2 = p.transition_pressure / a,
                   rr = s[0] / a;
      qv = std::sqrt(2 * rr * rr / (qt2 + std::sqrt(qt2 * qt2 + 4 * rr * rr)));
    }
    const double fh = s[0] * av *
                      (1 - 4 * rv.cd0 * gx / (1 + gx) * (std::abs(x) / rv.seat_diameter) *
                               std::sin(2 * rv.half_angle));
    return std::array<double, 3>{cinv * (p.piston_area * vel(t) - s[0] / r - qv), s[2],
                                 (fh - rv.damping * s[2] - rv.stiffness * (x + xc)) / rv.mass};
  };
  std::array<double, 3> s{p.valves[1].cracking_pressure, 0, 0};
  auto step = [&](double t, double h) {
    auto add = [](const std::array<double, 3>& a, const std::array<double, 3>& b, double c) {
      return std::array<double, 3>{a[0] + c * b[0], a[1] + c * b[1], a[2] + c * b[2]};
    };
    const auto k1 = f(t, s), k2 = f(t + h / 2, add(s, k1, h / 2)),
               k3 = f(t + h / 2, add(s, k2, h / 2)), k4 = f(t + h, add(s, k3, h));
    for (int i = 0; i < 3; ++i) s[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  };
  // Segments aligned with the velocity breakpoints, then steps of 1e-7 s.
  double t = t_open;
  const double bp[2] = {t1, t2};
  bool was_up = false;
  for (int seg = 0; seg < 3; ++seg) {
    const double te = seg < 2 ? bp[seg] : t + 1.0;
    const int n = std::max(1, static_cast<int>(std::ceil((te - t) / 1e-7)));
    const double h = (te - t) / n;
    for (int i = 0; i < n; ++i) {
      const auto s0 = s;
      step(t, h);
      if (s[1] > 1e-9) was_up = true;
      if (was_up && s[1] < 0) {
        // Hermite cubic of x on [t, t + h], root by bisection.
        auto x = [&](double th) {
          const double h00 = 2 * th * th * th - 3 * th * th + 1,
                       h10 = th * th * th - 2 * th * th + th;
          const double h01 = -2 * th * th * th + 3 * th * th, h11 = th * th * th - th * th;
          return h00 * s0[1] + h10 * h * s0[2] + h01 * s[1] + h11 * h * s[2];
        };
        double a = 0, b = 1;
        for (int it = 0; it < 100; ++it) {
          const double m = 0.5 * (a + b);
          (x(m) > 0 ? a : b) = m;
        }
        return t + 0.5 * (a + b) * h;
      }
      t += h;
    }
  }
  return NAN;
}

TEST(HydraulicDamper, ValveEventTimesMatchBisectionReferenceTo1ns) {
  const double r = 1e11, v0 = 0.05;
  HydraulicDamperParams p = LaminarWithValves(r);
  const double cinv = p.bulk_modulus * (1 / p.volume1 + 1 / p.volume2);
  const double tau = r / cinv, pinf = r * p.piston_area * v0, pc = p.valves[1].cracking_pressure;
  // Opening: Δp(t) = pinf (1 - e^{-t/τ}) = ΔP_C, closed form and by bisection on the closed form.
  const double t_open = -tau * std::log(1 - pc / pinf);
  double a = 0, b = 1;
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (a + b);
    (pinf * -std::expm1(-m / tau) < pc ? a : b) = m;
  }
  ASSERT_NEAR(0.5 * (a + b), t_open, 1e-15);
  for (double h : {1e-3, 1.0 / 1024, 3.7e-4}) {
    HydraulicDamper d(p);
    const int k1 = static_cast<int>(std::round(0.02 / h));  // piston stops linearly over one step
    const double t1 = k1 * h, t2 = (k1 + 1) * h;
    auto vel = [&](double t) { return t <= t1 ? v0 : (t >= t2 ? 0.0 : v0 * (t2 - t) / h); };
    Drive(d, h, static_cast<int>(0.08 / h), [&](double t) { return Motion{0, vel(t)}; });
    ASSERT_GE(d.event_count(), 2);
    const ValveEvent& open = d.event(0);
    EXPECT_TRUE(open.opened);
    EXPECT_EQ(open.valve, 1);
    const double t_o = open.step_index * h + open.offset;
    EXPECT_NEAR(t_o, t_open, 1e-9) << "h = " << h;
    EXPECT_NEAR(open.delta_p, pc, 1e-6 * pc);
    const ValveEvent& close = d.event(1);
    EXPECT_FALSE(close.opened);
    const double t_c = close.step_index * h + close.offset;
    const double t_ref = ReferenceClosingTime(p, r, t_open, vel, t1, t2);
    std::printf("  h = %.6f s: open %.12f s (error %.1e s), close %.12f s (error %.1e s)\n", h, t_o,
                t_o - t_open, t_c, t_c - t_ref);
    EXPECT_NEAR(t_c, t_ref, 1e-9) << "h = " << h;
    EXPECT_EQ(d.structural_case(), 3);
  }
}

// Steady 3.5 Hz sine with peak speed vmax; returns {∮F dx, Δ flow loss, Δ stored} over cycle 3.
struct CycleEnergy {
  double loop, loss, stored, fmax;
};
CycleEnergy ThirdCycle(HydraulicDamper& d, double vmax, int per_cycle = 4000) {
  const double f = 3.5, w = 2 * kPi * f, X = vmax / w, h = 1 / (f * per_cycle);
  auto m = [&](double t) {
    return Motion{X * std::sin(w * t), X * w * std::cos(w * t), -X * w * w * std::sin(w * t)};
  };
  double loop = 0, f_prev = 0, x_prev = 0, loss0 = 0, e0 = 0, fmax = 0;
  Drive(d, h, 3 * per_cycle, m, [&](int k, const Motion& m1) {
    if (k == 2 * per_cycle) {
      loss0 = d.flow_loss();
      e0 = d.stored_energy();
    }
    if (k > 2 * per_cycle) {
      loop += 0.5 * (f_prev + d.force()) * (m1.x - x_prev);
      fmax = std::max(fmax, std::abs(d.force()));
    }
    f_prev = d.force();
    x_prev = m1.x;
  });
  return {loop, d.flow_loss() - loss0, d.stored_energy() - e0, fmax};
}

TEST(HydraulicDamper, EnergyPerCycleEqualsLoopAreaAndFlowLosses) {
  for (bool refined : {false, true}) {
    const auto s = RepresentativeLagDamper();
    HydraulicDamper d(refined ? MakeRefinedHydraulic(s) : MakeBaselineHydraulic(s));
    for (double vmax : {0.025, 0.45}) {
      d.Reset();
      const CycleEnergy e = ThirdCycle(d, vmax);
      const double balance = e.loss + e.stored;
      std::printf(
          "  %s %3.0f mm/s: loop %.4f J, losses %.4f J, stored %.2e J, diff %.1e %%, peak %.0f N\n",
          refined ? "refined " : "baseline", 1e3 * vmax, e.loop, e.loss, e.stored,
          100 * (e.loop - balance) / balance, e.fmax);
      EXPECT_GT(e.loop, 0);
      EXPECT_NEAR(e.loop, balance, 0.005 * balance);
    }
    if (!refined) {
      EXPECT_GT(d.event_count(), 2);
    }
  }
}

TEST(HydraulicDamper, NoPressureJumpAcrossEvents) {
  HydraulicDamper d(MakeBaselineHydraulic(RepresentativeLagDamper()));
  const double f = 3.5, w = 2 * kPi * f, X = 0.45 / w, h = 1e-4;
  std::vector<double> dp;
  std::vector<std::int64_t> counts;
  dp.push_back(0);
  counts.push_back(0);
  int both_open = 0;
  Drive(
      d, h, static_cast<int>(3 / (f * h)),
      [&](double t) {
        return Motion{X * std::sin(w * t), X * w * std::cos(w * t)};
      },
      [&](int, const Motion&) {
        dp.push_back(d.delta_p());
        counts.push_back(d.event_count());
        if (d.valve_open(0) && d.valve_open(1)) ++both_open;
        // Structural case agrees with the valve states and the sign of Δp (f1: Δp < 0, f2: Δp > 0).
        if (d.structural_case() == 2) {
          EXPECT_GT(d.delta_p(), 0);
        }
        if (d.structural_case() == 1) {
          EXPECT_LT(d.delta_p(), 0);
        }
      });
  EXPECT_EQ(both_open, 0);  // seed 001: at most one relief valve active at these frequencies
  int checked = 0;
  for (std::int64_t k = 0; k < d.event_count(); ++k) {
    const ValveEvent& e = d.event(k);
    if (e.opened) {
      EXPECT_NEAR(std::abs(e.delta_p), 5e6, 1.0) << "opening away from ΔP_C";
    }
  }
  for (std::size_t k = 2; k + 2 < dp.size(); ++k) {
    if (counts[k] == counts[k - 1]) continue;  // step k-1 -> k holds an event
    const double jump = std::abs(dp[k] - dp[k - 1]);
    const double around = std::max(std::abs(dp[k - 1] - dp[k - 2]), std::abs(dp[k + 1] - dp[k]));
    EXPECT_LE(jump, 2.0 * around + 1e3) << "step " << k;
    ++checked;
  }
  std::printf("  %d steps holding %lld events checked\n", checked,
              static_cast<long long>(d.event_count()));
  EXPECT_GT(checked, 4);
}

TEST(HydraulicDamper, RefinedGivesHigherForceAtHighPistonSpeed) {
  const auto s = RepresentativeLagDamper();
  HydraulicDamper base(MakeBaselineHydraulic(s)), ref(MakeRefinedHydraulic(s));
  const std::vector<double> v = {0.02, 0.1, 0.35, 0.45};
  const auto fb = RampForces(base, v, 0.0, 0.2), fr = RampForces(ref, v, 0.0, 0.2);
  SteadyBaseline steady;
  steady.secondary_cda = s.bypass_cd * s.bypass_area;
  for (std::size_t i = 0; i < v.size(); ++i) {
    std::printf("  v = %3.0f mm/s: baseline %7.0f N, refined %7.0f N (steady refined %7.0f N)\n",
                1e3 * v[i], fb[i], fr[i], steady.Force(v[i]));
    if (v[i] > 0.05) {  // above cracking the 0.2 m/s^2 ramp is quasi-static
      EXPECT_NEAR(fr[i], steady.Force(v[i]), 0.01 * steady.Force(v[i]));
    }
  }
  EXPECT_NEAR(fr[0], fb[0], 1e-6 * fb[0]);  // below cracking the models coincide
  EXPECT_GT(fr[2], 1.05 * fb[2]);
  EXPECT_GT(fr[3] - fb[3], fr[1] - fb[1]);  // the gap grows with piston speed (seed 001 Fig. 7)
}

TEST(HydraulicDamper, SeriesChainReproducesEq12AndQuadraticLaws) {
  HydraulicDamperParams p = MakeBaselineHydraulic(RepresentativeLagDamper());
  RestrictorParams o1, o2, lam;
  o1.area = 3e-6;
  o1.discharge_coefficient = 0.6;
  o2.area = 5e-6;
  o2.discharge_coefficient = 0.8;
  lam.kind = RestrictorKind::kLaminar;
  lam.resistance = 2e10;
  p.valves.clear();
  p.branches = {{{o1, o2}}};
  HydraulicDamper two(p);
  const double rho = p.fluid_density;
  const double kstar = 1 / std::sqrt(1 / std::pow(0.6 * 3e-6, 2) + 1 / std::pow(0.8 * 5e-6, 2));
  for (double dp : {1e6, 5e6, -7.5e6}) {  // the transition law is within 1e-3 of Eq. (12) here
    const double q = std::copysign(kstar * std::sqrt(2 * std::abs(dp) / rho), dp);
    EXPECT_NEAR(two.TotalFlow(dp, 0), q, 1e-3 * std::abs(q)) << dp;
  }
  p.branches = {{{o1, lam}}};
  HydraulicDamper ol(p);
  // Δp = ρ/(2 (C_D A)^2) Q^2 + R Q in the turbulent regime: Q from the quadratic (within the
  // transition-law difference); and the model's own law a Q sqrt(Q^2 + Qt^2) + R Q = Δp solved
  // here by plain bisection (the model uses safeguarded Newton) to 1e-10.
  const double a = rho / (2 * std::pow(0.6 * 3e-6, 2)), qt2 = p.transition_pressure / a;
  for (double dp : {1e6, 8e6}) {
    const double q =
        (-lam.resistance + std::sqrt(lam.resistance * lam.resistance + 4 * a * dp)) / (2 * a);
    EXPECT_NEAR(ol.TotalFlow(dp, 0), q, 1e-3 * q) << dp;
    double lo = 0, hi = dp / lam.resistance;
    for (int i = 0; i < 200; ++i) {
      const double m = 0.5 * (lo + hi);
      (a * m * std::sqrt(m * m + qt2) + lam.resistance * m < dp ? lo : hi) = m;
    }
    EXPECT_NEAR(ol.TotalFlow(dp, 0), 0.5 * (lo + hi), 1e-10 * q) << dp;
  }
}

TEST(HydraulicDamper, SemiActiveForceFollowsRestrictorOpening) {
  const auto s = RepresentativeLagDamper();
  HydraulicDamper d(MakeSemiActiveHydraulic(s), "semi_active");
  for (double u : {1.0, 0.5}) {
    d.Reset();
    const auto f = RampForces(d, {0.1, 0.3}, u);
    for (int i = 0; i < 2; ++i) {
      const double v = i == 0 ? 0.1 : 0.3;
      const double cda = s.orifice_cd * (s.restrictor_area_min +
                                         u * (s.restrictor_area_max - s.restrictor_area_min));
      const double fr = s.piston_area * s.fluid_density / 2 * std::pow(s.piston_area * v / cda, 2);
      std::printf("  u = %.1f, v = %.0f mm/s: F = %.0f N (orifice law %.0f N)\n", u, 1e3 * v, f[i],
                  fr);
      EXPECT_NEAR(f[i], fr, 0.01 * fr);
    }
    EXPECT_EQ(d.event_count(), 0);  // valves set high (seed 001 Sec. V)
  }
  // The same opening given as an area (m^2) gives the same force; out-of-range commands clamp.
  HydraulicDamperParams pa = MakeSemiActiveHydraulic(s);
  pa.command_is_area = true;
  HydraulicDamper da(pa), du(MakeSemiActiveHydraulic(s));
  const double fa = RampForces(da, {0.2}, 0.5 * s.restrictor_area_max)[0];
  EXPECT_NEAR(fa, RampForces(du, {0.2}, 0.5)[0], 1e-9 * fa);
  da.Reset();
  du.Reset();
  EXPECT_NEAR(RampForces(da, {0.2}, 1.0)[0], RampForces(du, {0.2}, 7.0)[0], 1e-9 * fa);
}

TEST(HydraulicDamper, AdvanceAllocatesNothing) {
  HydraulicDamper d(MakeRefinedHydraulic(RepresentativeLagDamper()));
  const double w = 2 * kPi * 3.5, X = 0.45 / w, h = 1e-3;
  Motion m0{};
  testing::AllocationCounter counter;
  for (int k = 1; k <= 600; ++k) {
    Motion m1{X * std::sin(w * k * h), X * w * std::cos(w * k * h)};
    d.Advance(h, m0, m1, 0.0);
    m0 = m1;
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_GT(d.event_count(), 2);
  EXPECT_TRUE(d.healthy());
}

TEST(HydraulicDamper, RejectsBadParameters) {
  auto p = MakeBaselineHydraulic(RepresentativeLagDamper());
  p.bulk_modulus = -1;
  try {
    HydraulicDamper d(p);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("hydraulic.bulk_modulus"), std::string::npos) << e.what();
  }
  p = MakeBaselineHydraulic(RepresentativeLagDamper());
  p.branches[1].chain[0].valve = 7;
  EXPECT_THROW(HydraulicDamper{p}, ConfigError);
  p = MakeBaselineHydraulic(RepresentativeLagDamper());
  p.valves[0].direction = 0;
  EXPECT_THROW(HydraulicDamper{p}, ConfigError);
  p = MakeBaselineHydraulic(RepresentativeLagDamper());
  p.branches.pop_back();  // valve 1 no longer in any branch
  EXPECT_THROW(HydraulicDamper{p}, ConfigError);
}

}  // namespace hydraulic_damper_test
}  // namespace rths::dampers
