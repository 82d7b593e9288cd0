#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <vector>

#include "rths/actuators/performance_envelope.h"
#include "rths/actuators/rig_actuator.h"
#include "rths/actuators/sensors.h"
#include "rths/core/error.h"
#include "rths/core/testing/limit_malloc.h"
#include "rths/dampers/hydraulic_damper.h"
#include "rths/dampers/linear_viscous.h"
#include "rths/identification/first_order_model.h"

namespace rths::actuators {
namespace rig_actuator_test {

constexpr double kPi = std::numbers::pi;
constexpr double kDt = 1e-3;

RigActuatorParams Frictionless(double specimen_c) {
  RigActuatorParams p = InstronRigParams();
  p.coulomb_friction_n = p.breakaway_friction_n = 0.0;
  p.specimen_damping = specimen_c;
  return p;
}

// The mechanism tests below run the rig without a specimen. At the seed's normalization
// (x_fs = 70 mm) the specimen-free loop's oil-column mode is unstable (rig_actuator.h: linearized
// poles 36.9 +- 1339i /s), so they use half the proportional gain (x_fs = 140 mm), a stable
// specimen-free loop; what they check (the linearization, the dead zone, the end stops) does not
// depend on the gain.
RigActuatorParams SpecimenFree(RigActuatorParams p) {
  p.full_scale_m = 0.14;
  return p;
}

std::complex<double> HoldFactor(double w, double h) {
  const std::complex<double> j(0.0, 1.0);
  return (std::exp(j * w * h) - 1.0) / (j * w * h);
}

TEST(RigActuator, InstronUnitsMapToTheDocumentedGains) {
  const RigActuatorParams p = InstronRigParams();
  EXPECT_NEAR(std::pow(10.0, 32.0 / 20.0), 39.81, 0.01);
  // +-100 % of the bipolar LVDT signal = +-70 mm, half the 140 mm full-scale deflection
  // (seed 000 Sec. 2.2), the same half-span as the end stops.
  EXPECT_NEAR(p.full_scale_m, p.stroke_m, 1e-15);
  EXPECT_NEAR(p.proportional_gain(), 39.81 / 0.07, 0.2);  // 569 /m
  const auto q = p.LinearEquivalent();
  EXPECT_NEAR(q.ki / q.kp, 1.21, 1e-12);
  EXPECT_NEAR(q.kd / q.kp, 0.8e-3, 1e-15);
  EXPECT_NEAR(p.rated_force(), 50e3, 1e-6);
  EXPECT_NEAR(p.rated_velocity(), 0.5, 1e-12);
  EXPECT_NEAR(p.valves * p.valve_flow_m3s * 6e4, 75.0, 1e-9);  // l/min
}

// The linearized G(s) (servo_hydraulic_actuator.h with LinearEquivalent()) against the simulated
// sampled frequency response, friction off, small amplitude (no saturation; the square-root law's
// pressure dependence is second order: at 10 um and 40 Hz, |p| / 2 P_s = 0.25 % with c = 1e5).
TEST(RigActuator, SimulatedFrequencyResponseMatchesLinearizedTransferFunction) {
  for (double c : {0.0, 1.0e5}) {
    const RigActuatorParams p = SpecimenFree(Frictionless(c));
    RigActuator act(p, kDt);
    const TransferFunction tf = LinearizedTransferFunction(p.LinearEquivalent(), c);
    for (double f : {1.0, 5.0, 10.0, 20.0, 40.0}) {
      const double w = 2 * kPi * f;
      const auto g_sim = SineResponse(act, kDt, f, 1e-5, c, 0.0, 4.0, 2.0);
      const auto g_an = tf.Evaluate({0.0, w}) * HoldFactor(w, kDt);
      SCOPED_TRACE(::testing::Message() << "c=" << c << " f=" << f);
      EXPECT_NEAR(std::abs(g_sim) / std::abs(g_an), 1.0, 0.005);
      EXPECT_NEAR(std::arg(g_sim / g_an) * 180 / kPi, 0.0, 0.3);
    }
  }
  // The corner of the unloaded loop: |G| at 25 Hz, for the record (about -3 dB at 27 Hz).
  const TransferFunction tf0 =
      LinearizedTransferFunction(SpecimenFree(Frictionless(0)).LinearEquivalent(), 0);
  std::printf("unloaded rig: |G(25 Hz)| = %.3f, phase delay at 3.5 Hz = %.2f ms\n",
              std::abs(tf0.Evaluate({0, 2 * kPi * 25})),
              -std::arg(tf0.Evaluate({0, 2 * kPi * 3.5})) / (2 * kPi * 3.5) * 1e3);
}

// At full opening against a constant opposing force F the steady velocity is on the valve-limited
// envelope: U(A p, v) = 1 on the hydraulic force (seal friction included in A p), less leakage.
TEST(RigActuator, FullSpoolSteadyVelocityLiesOnThePerformanceEnvelope) {
  RigActuatorParams p = Frictionless(0.0);
  const PerformanceEnvelope env = p.envelope();
  for (double f : {0.0, 10e3, 25e3, 40e3}) {
    RigActuator act(p, kDt);
    double v = 0, fh = 0;
    for (int k = 0; k < 400 && act.motion().x < 0.05; ++k) {
      act.Advance(kDt, 0.07, f, 0.0);  // command at the end stop: drive saturated
      v = act.motion().v;
      fh = act.hydraulic_force();
    }
    SCOPED_TRACE(::testing::Message() << "F=" << f);
    EXPECT_GT(act.motion().x, 0.02);
    EXPECT_NEAR(act.spool(), 1.0, 1e-6);
    // Leakage k_l p (<= 4e-6 m^3/s of 1.25e-3) and the smoothing of the root (< 1e-4).
    EXPECT_NEAR(env.Utilization(fh, v), 1.0, 0.006);
    EXPECT_NEAR(fh, f + p.viscous_friction * v, 1.0);  // steady: no acceleration
  }
}

// Seal friction: at each reversal of a slow command the piston stands still while the hydraulic
// force reverses inside the breakaway force, then breaks away (the dead zone of seed 000 Step 2).
// Near the turning points the Stribeck drop (F_s > F_c) also gives short stick-slip episodes.
// No specimen: the driving force is the hydraulic force A p.
TEST(RigActuator, FrictionDeadZoneAtDirectionChanges) {
  RigActuatorParams p = SpecimenFree(InstronRigParams());
  p.specimen_damping = 0.0;
  RigActuator act(p, kDt);
  const double w = 2 * kPi * 1.0;
  const int n = 3000;
  std::vector<int> held(n);
  std::vector<double> fh(n);
  double max_dx_held = 0, max_fd_held = 0;
  for (int k = 0; k < n; ++k) {
    const double x0 = act.motion().x;
    act.Advance(kDt, 0.002 * std::sin(w * (k + 1) * kDt), 0.0, 0.0);
    held[k] = act.held_whole_step();
    fh[k] = act.hydraulic_force();
    if (held[k]) {
      max_dx_held = std::max(max_dx_held, std::abs(act.motion().x - x0));
      max_fd_held = std::max(max_fd_held, std::abs(fh[k]));
    }
  }
  EXPECT_EQ(max_dx_held, 0.0);                     // the piston does not move...
  EXPECT_LE(max_fd_held, p.breakaway_friction_n);  // ...while |A p| is within the breakaway
  // Each command reversal (t = 0.25 + 0.5 j s) lies in a held interval over which the hydraulic
  // force changes sign: the dead zone.
  for (int j = 0; j < 6; ++j) {
    const int kr = 250 + 500 * j;
    int a = kr, b = kr;
    while (a > 0 && held[a - 1]) --a;
    while (b + 1 < n && held[b + 1]) ++b;
    // the held interval that starts nearest after the reversal, within 40 ms
    if (!held[kr]) {
      a = kr;
      while (a < kr + 40 && !held[a]) ++a;
      b = a;
      while (b + 1 < n && held[b + 1]) ++b;
    }
    SCOPED_TRACE(::testing::Message() << "reversal at " << kr << " ms: held " << a << "-" << b);
    ASSERT_TRUE(held[a]);
    EXPECT_LT(fh[a] * fh[b], 0.0);
    EXPECT_GE(b - a + 1, 5);  // several ms of standstill
    if (j == 0) std::printf("dead zone at the first reversal: %d ms, A p %.0f -> %.0f N\n",
                            b - a + 1, fh[a], fh[b]);
  }
  // Frictionless, the same command never holds the piston.
  RigActuator free(SpecimenFree(Frictionless(0.0)), kDt);
  for (int k = 0; k < n; ++k) {
    free.Advance(kDt, 0.002 * std::sin(w * (k + 1) * kDt), 0.0, 0.0);
    ASSERT_FALSE(free.stuck());
  }
}

TEST(RigActuator, EndStopHoldsThePiston) {
  RigActuator act(SpecimenFree(Frictionless(0.0)), kDt);
  for (int k = 0; k < 1000; ++k) act.Advance(kDt, 0.2, 0.0, 0.0);
  EXPECT_TRUE(act.at_stroke_limit());
  EXPECT_DOUBLE_EQ(act.motion().x, 0.07);
  EXPECT_EQ(act.motion().v, 0.0);
  for (int k = 0; k < 1000; ++k) act.Advance(kDt, 0.0, 0.0, 0.0);
  EXPECT_FALSE(act.at_stroke_limit());
  EXPECT_NEAR(act.motion().x, 0.0, 1e-4);
}

// RK4 order: the substep error falls as h^4 where the right-hand side is smooth: no friction,
// no saturation, and a spool that keeps its sign (the critical-centre law
// Q ~ s phi(P_s - sgn(s) p) has a kink at s = 0, where the order drops to ~2). Command: a
// 50 mm/s ramp with an 8 Hz, 0.5 mm ripple. A linear viscous specimen c, with the tangent
// c_t = c (exact): fed back once per step, and co-simulated (exchanged every substep).
TEST(RigActuator, Rk4SubstepConvergenceOrderFour) {
  for (bool cosim : {false, true}) {
    const double c = 2e4;
    auto run = [&](double max_substep) {
      RigActuatorParams p = Frictionless(c);
      p.max_substep = max_substep;
      RigActuator act(p, kDt);
      dampers::LinearViscous specimen({c, 0.0});
      if (cosim) act.AttachSpecimen(&specimen);
      double f = 0;
      for (int i = 0; i < 200; ++i) {
        const double t1 = (i + 1) * kDt;
        act.Advance(kDt, 0.05 * t1 + 0.0005 * std::sin(2 * kPi * 8.0 * t1), f, 0.0);
        EXPECT_GE(act.spool(), 0.0);
        f = c * act.motion().v;
      }
      if (cosim) {
        EXPECT_NEAR(specimen.force(), f, 1e-9 * std::abs(f));
      }
      return act.motion();
    };
    const Motion ref = run(kDt / 1024);
    std::vector<double> err;
    for (int n : {4, 8, 16}) {
      const Motion m = run(kDt / n);
      err.push_back(std::abs(m.x - ref.x) + 1e-3 * std::abs(m.v - ref.v));
    }
    const double order1 = std::log2(err[0] / err[1]), order2 = std::log2(err[1] / err[2]);
    std::printf("%s: RK4 substep errors %.3e %.3e %.3e, orders %.2f %.2f\n",
                cosim ? "co-simulated" : "per step", err[0], err[1], err[2], order1, order2);
    EXPECT_NEAR(order1, 4.0, 0.3);
    EXPECT_NEAR(order2, 4.0, 0.3);
  }
}

// The stiff compressible lag damper needs the substep exchange (see rig_actuator.h): the
// co-simulated force is within 1 % RMS of a 16x finer co-simulation, while exchanging once per
// 1 ms step is off by several %. 5 mm at 3.5 Hz, frictionless rig, 2 s.
TEST(RigActuator, CoSimulatedLagDamperCouplingConverges) {
  auto run = [](bool cosim, double max_substep) {
    RigActuatorParams p = Frictionless(1e5);
    p.max_substep = max_substep;
    RigActuator rig(p, kDt);
    dampers::HydraulicDamper d(dampers::MakeBaselineHydraulic(dampers::RepresentativeLagDamper()));
    if (cosim) rig.AttachSpecimen(&d);
    rig.Reset();
    Motion m = rig.motion();
    double f = 0;
    std::vector<double> force;
    for (int k = 0; k < 2000; ++k) {
      rig.Advance(kDt, 0.005 * std::sin(2 * kPi * 3.5 * (k + 1) * kDt), f, 0.0);
      if (!cosim) d.Advance(kDt, m, rig.motion(), 0.0);
      m = rig.motion();
      f = d.force();
      force.push_back(f);
    }
    return force;
  };
  const auto ref = run(true, 1.0 / (16 * 16384));
  auto rms_error = [&](const std::vector<double>& f) {
    double e = 0, s = 0;
    for (std::size_t k = 500; k < f.size(); ++k) {
      e += (f[k] - ref[k]) * (f[k] - ref[k]);
      s += ref[k] * ref[k];
    }
    return std::sqrt(e / s);
  };
  const double e_cosim = rms_error(run(true, 1.0 / 16384));
  const double e_step = rms_error(run(false, 1.0 / 16384));
  std::printf("lag damper coupling, RMS force error: co-simulated %.3f %%, per 1 ms step %.2f %%\n",
              100 * e_cosim, 100 * e_step);
  EXPECT_LT(e_cosim, 0.01);
  EXPECT_GT(e_step, 2 * e_cosim);
}

TEST(RigActuator, RejectsBadParametersWithTheScenarioKey) {
  RigActuatorParams p = InstronRigParams();
  p.breakaway_friction_n = 100;  // below the Coulomb level
  try {
    RigActuator act(p, kDt);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("actuator.breakaway_friction_N"), std::string::npos)
        << e.what();
  }
  p = InstronRigParams();
  p.oil_volume_m3 = 1e-4;
  EXPECT_THROW(p.Validate("s.toml"), ConfigError);
  p = InstronRigParams();
  p.specimen_damping = -1.0;
  EXPECT_THROW(p.Validate(), ConfigError);
  EXPECT_THROW(RigActuator(InstronRigParams(), 0.0), ConfigError);
  p = InstronRigParams();
  p.SetRating(100e3, 0.25);
  EXPECT_NEAR(p.rated_force(), 100e3, 1e-6);
  EXPECT_NEAR(p.rated_velocity(), 0.25, 1e-12);
}

// Seed 000 Step 2 on the emulated rig: the 0-10 Hz, 60 s, +-5 mm sweep with the representative
// baseline hydraulic lag damper as specimen (co-simulated) and LVDT noise (+-0.01 % of 140 mm,
// as sigma). Measured: 204.8/(s + 199.8), as with the shipped scenario's 5 um LVDT (the seed's
// 15 % band is checked in rotor_rtds_scenario_test).
// The seed's rig gave 166.5/(s + 169.3); this one gives what it gives (printed, and recorded in
// docs/validation.md). Checks: a plausible first-order model (DC gain near 1, 15-50 Hz corner),
// a good fit, a stable coupled sweep, and no allocation in the loop's actuator step.
TEST(RigActuator, IdentifiedFirstOrderModelWithTheLagDamper) {
  const auto spec = dampers::RepresentativeLagDamper();
  dampers::HydraulicDamper damper(dampers::MakeBaselineHydraulic(spec));
  RigActuator rig(InstronRigParams(), kDt);
  DisplacementSensor lvdt({14e-6, 0, 0.0, 5});
  const auto fit = identification::IdentifyTransferSystem(rig, &damper, &lvdt,
                                                          identification::SineSweepSpec{}, kDt);
  std::printf("rig + lag damper: G_n(s) = %.1f/(s + %.1f), DC gain %.4f, corner %.1f Hz, "
              "rms %.1f um, R^2 %.5f (equation error %.1f/(s + %.1f))\n",
              fit.model.gain, fit.model.pole, fit.model.gain / fit.model.pole,
              fit.model.pole / (2 * kPi), fit.rms_error_m * 1e6, fit.r_squared,
              fit.equation_error_model.gain, fit.equation_error_model.pole);
  EXPECT_NEAR(fit.model.gain / fit.model.pole, 1.0, 0.05);
  EXPECT_GT(fit.model.pole, 2 * kPi * 15);
  EXPECT_LT(fit.model.pole, 2 * kPi * 50);
  EXPECT_GT(fit.r_squared, 0.99);
  EXPECT_TRUE(damper.healthy());
  // Peak damper force and utilization over the sweep: within the rig's capacity.
  EnvelopeMonitor mon(InstronRigParams().envelope());
  double fmax = 0;
  rig.Reset();
  damper.Reset();
  Motion m = rig.motion();
  double f = 0;
  rths::testing::AllocationCounter counter;
  rig.AttachSpecimen(&damper);
  for (std::size_t k = 0; k + 1 < fit.command.size(); k += 1) {
    rig.Advance(kDt, fit.command[k], f, 0.0);  // advances the damper too
    m = rig.motion();
    f = damper.force();
    fmax = std::max(fmax, std::abs(f));
    mon.Add(f, m.v);
  }
  EXPECT_EQ(counter.count(), 0u);
  std::printf("sweep: peak damper force %.2f kN, peak utilization %.3f\n", fmax * 1e-3,
              mon.peak());
  EXPECT_LT(mon.peak(), 1.0);
}

}  // namespace rig_actuator_test
}  // namespace rths::actuators
