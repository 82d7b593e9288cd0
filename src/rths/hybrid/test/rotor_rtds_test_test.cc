#include <gtest/gtest.h>

#include "rths/hybrid/gamma_blend.h"
#include "rths/hybrid/hybrid_test.h"
#include "rths/hybrid/rotor_substructure.h"

#include <atomic>
#include <cmath>
#include <cstdio>

#include "rths/actuators/first_order_delay_actuator.h"
#include "rths/actuators/inertia_compensation.h"
#include "rths/compensation/first_order_inverse.h"
#include "rths/core/testing/limit_malloc.h"
#include "rths/dampers/hydraulic_damper.h"
#include "rths/dampers/linear_viscous.h"
#include "rths/dampers/piecewise_linear_relief.h"

namespace rths::hybrid {
namespace rotor_rtds_test_test {

using structures::kBladeModes;

// Seed 000's RTDS test in the words of its parts: assembled into the one loop by Make().
struct RotorRtdsParts {
  std::unique_ptr<structures::RotorBlade> blade;
  std::unique_ptr<dampers::Damper> specimen, numerical_damper;
  std::unique_ptr<actuators::Actuator> actuator;
  std::unique_ptr<compensation::Compensator> compensator;
  std::unique_ptr<actuators::DisplacementSensor> lvdt;
  std::unique_ptr<actuators::InertiaCompensatedLoadCell> load_cell;
  GammaRamp gamma;
  TimeBase time{1000.0};
  Tick steps = 0;
  FailsafeConfig failsafe;
};

struct RotorRtds {
  std::unique_ptr<HybridTest> test;
  RotorSubstructure* rotor = nullptr;
  GammaBlend* blend = nullptr;
};

RotorRtds Make(RotorRtdsParts r) {
  RotorRtds out;
  TestParts p;
  auto rotor = std::make_unique<RotorSubstructure>(std::move(r.blade), structures::DamperForcing::kExact, r.time);
  out.rotor = rotor.get();
  p.substructure = std::move(rotor);
  p.damper = std::move(r.specimen);
  auto blend = std::make_unique<GammaBlend>(std::move(r.numerical_damper), 1, r.gamma, r.time.dt());
  out.blend = blend.get();
  p.blend = std::move(blend);
  p.actuator = std::move(r.actuator);
  p.compensator = std::move(r.compensator);
  p.lvdt = std::move(r.lvdt);
  if (r.load_cell)
    p.load_cell = std::make_unique<ForceSensorOf<actuators::InertiaCompensatedLoadCell>>(std::move(*r.load_cell));
  p.envelope = actuators::PerformanceEnvelope{};
  p.time = r.time;
  p.steps = r.steps;
  p.failsafe = r.failsafe;
  p.scaling = {1.0, 1.0};
  p.safe_ramp_s = 0.0;
  p.channels.target = {"z", ""};
  p.channels.target_velocity = {"z_dot", ""};
  p.channels.measured = {"x", ""};
  p.channels.measured_true = {"x_true", ""};
  p.channels.force_measured = {"F_meas", ""};
  p.channels.force_true = {"F_specimen", ""};
  p.channels.force_fed_back = {"F_fb", ""};
  out.test = std::make_unique<HybridTest>(std::move(p));
  return out;
}

std::unique_ptr<dampers::Damper> Hydraulic() {
  return std::make_unique<dampers::HydraulicDamper>(
      dampers::MakeBaselineHydraulic(dampers::RepresentativeLagDamper()), "hydraulic_baseline");
}
std::unique_ptr<dampers::Damper> Piecewise() {
  return std::make_unique<dampers::PiecewiseLinearRelief>(dampers::PiecewiseLinearReliefParams{});
}
std::unique_ptr<dampers::Damper> Viscous(double c) {
  return std::make_unique<dampers::LinearViscous>(dampers::LinearViscousParams{c, 0.0});
}

// The seed 000 rig stand-in: G(s) = 169.3/(s + 169.3) (Eq. 17's pole, unit DC gain) plus an
// optional pure delay, the inverse (s + a)/b, LVDT and load-cell noise.
RotorRtdsParts Parts(double duration, double a, double b, double delay = 0.0) {
  RotorRtdsParts p;
  p.blade = std::make_unique<structures::RotorBlade>(structures::RepresentativeBlade5b3p5Hz());
  p.specimen = Hydraulic();
  p.numerical_damper = Piecewise();
  p.actuator = std::make_unique<actuators::FirstOrderDelayActuator>(
      actuators::FirstOrderDelayActuator::Params{1.0 / 169.3, delay}, 1e-3);
  p.compensator = std::make_unique<compensation::FirstOrderInverse>(identification::FirstOrderModel{b, a});
  p.lvdt = std::make_unique<actuators::DisplacementSensor>(actuators::SensorParams{5e-6, 16, 0.077, 2});
  actuators::InertiaCompensationParams lc;
  lc.force_sensor = {20.0, 16, 100e3, 3};
  lc.accelerometer = {0.05, 0, 0.0, 4};
  p.load_cell = std::make_unique<actuators::InertiaCompensatedLoadCell>(lc);
  p.time = TimeBase(1000.0);
  p.steps = p.time.StepsIn(duration);
  p.gamma = {2.0, 2.0};
  p.failsafe.stroke_m = 0.07;
  p.failsafe.velocity_mps = 0.6;
  p.failsafe.force_N = 50e3;
  p.failsafe.response_m = 0.06;
  p.failsafe.window_s = 0.3;
  p.failsafe.growth_factor = 1.3;
  p.failsafe.growth_windows = 4;
  p.failsafe.error_floor_m = 1e-3;
  p.failsafe.response_floor_m = 0.04;
  return p;
}

std::span<const double> Ch(const HybridTest& t, const char* name) {
  const int c = t.recording().Find(name);
  EXPECT_GE(c, 0) << name;
  return t.recording().data(c);
}

// The nominal inverse of the transfer system keeps the loop stable through γ = 1 and tracks:
// held over each step, the command for the end of the step makes x lead z by half a step, so
// the residual error is z(t) − z(t + dt/2) ≈ −ż dt/2 — an rms of rms(ż)·dt/2 predicted from the
// velocity alone, and a delay of −dt/2. Measured: rms 0.108 mm (prediction within 3 %), delay
// −0.49 ms; without compensation the error is 11× larger.
TEST(RotorRtds, NominalCompensatorStaysStableThroughGammaOneAndTracks) {
  RotorRtds test_parts = Make(Parts(6.0, 169.3, 169.3));
  HybridTest& test = *test_parts.test;
  test.Run();
  EXPECT_EQ(test.stop().reason, "completed");
  EXPECT_NEAR(test.stop().time_s, 6.0, 1e-12);
  auto t = Ch(test, "t"), z = Ch(test, "z"), x = Ch(test, "x"), zd = Ch(test, "z_dot"), g = Ch(test, "gamma");
  double se = 0, sv = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < 4.0) continue;
    ASSERT_EQ(g[i], 1.0);
    se += (z[i] - x[i]) * (z[i] - x[i]);
    sv += zd[i] * zd[i];
    ++n;
  }
  const double rms = std::sqrt(se / n), predicted = std::sqrt(sv / n) * 0.5e-3;
  std::printf("nominal: rms(z - x) %.4f mm, predicted rms(z_dot) dt/2 %.4f mm\n", rms * 1e3, predicted * 1e3);
  EXPECT_NEAR(rms, predicted, 0.15 * predicted);
  // Uncompensated (command = z): the full first-order lag, ~5.9 ms at 3.5 Hz.
  RotorRtdsParts p = Parts(6.0, 169.3, 169.3);
  p.compensator.reset();
  RotorRtds raw_parts = Make(std::move(p));
  HybridTest& raw = *raw_parts.test;
  raw.Run();
  auto z2 = Ch(raw, "z"), x2 = Ch(raw, "x");
  double se2 = 0;
  for (std::size_t i = 4000; i < z2.size(); ++i) se2 += (z2[i] - x2[i]) * (z2[i] - x2[i]);
  std::printf("uncompensated: rms(z - x) %.4f mm\n", std::sqrt(se2 / (z2.size() - 4000)) * 1e3);
  EXPECT_GT(std::sqrt(se2 / (z2.size() - 4000)), 5 * rms);
}

// A delay-induced instability: a linear viscous specimen (40 kN s/m, no relief valves, so the
// force is not bounded) behind an extra transfer-system delay of 0.6 s — far beyond the lag-1
// mode's critical delay of about π/(2ω) — grows until the failsafe stops the test, after γ has
// reached 1; the same delay with γ held at 0 (the loop never closed through the specimen) runs
// to the end. Measured: failsafe:response at 16.1 s.
TEST(RotorRtds, StronglyReducedCompensationTripsTheFailsafeAndRecordsWhenAndWhy) {
  auto make = [](double gamma_start) {
    RotorRtdsParts p = Parts(30.0, 169.3, 169.3, 0.6);
    p.specimen = Viscous(40e3);
    p.numerical_damper = Viscous(40e3);
    p.gamma = {gamma_start, 2.0};
    return p;
  };
  RotorRtds test_parts = Make(make(1.0));
  HybridTest& test = *test_parts.test;
  test.Run();
  const std::string reason(test.stop().reason);
  std::printf("reduced: %s at %.3f s\n", reason.c_str(), test.stop().time_s);
  EXPECT_TRUE(reason == "failsafe:instability" || reason == "failsafe:response") << reason;
  EXPECT_GT(test.stop().time_s, 3.0);
  EXPECT_LT(test.stop().time_s, 30.0);
  // The recording ends at the trip.
  EXPECT_DOUBLE_EQ(Ch(test, "t").back(), test.stop().time_s);
  EXPECT_EQ(test.stop().tick, static_cast<Tick>(test.recording().size()) - 1);
  RotorRtds open_parts = Make(make(1e9));
  HybridTest& open = *open_parts.test;
  open.Run();
  EXPECT_EQ(open.stop().reason, "completed");
}

TEST(RotorRtds, StepAllocatesNothing) {
  RotorRtds test_parts = Make(Parts(1.0, 169.3, 169.3));
  HybridTest& test = *test_parts.test;
  for (int k = 0; k < 10; ++k) test.Step();
  rths::testing::AllocationCounter counter;
  for (int k = 0; k < 500; ++k) ASSERT_TRUE(test.Step());
  EXPECT_EQ(counter.count(), 0u);
}

// Ideal transfer system (direct coupling) and γ = 1 from the start: the loop is a plain coupled
// simulation of blade and damper. Independent implementation here: RK4 on the blade with the
// damper force held over the step, the damper driven by the kinematic length change and piston
// velocity. The specimen (piecewise-linear) differs from the numerical damper (viscous), so the
// equality also shows that γ = 1 feeds back the specimen alone.
TEST(RotorRtds, DirectCouplingAtGammaOneEqualsACoupledSimulation) {
  const double dt = 1e-3;
  const Tick steps = 3000;
  RotorRtdsParts p;
  p.blade = std::make_unique<structures::RotorBlade>(structures::RepresentativeBlade5b3p5Hz());
  p.specimen = Piecewise();
  p.numerical_damper = Viscous(1e5);
  p.time = TimeBase(1.0 / dt);
  p.steps = steps;
  p.gamma = {0.0, 0.0};
  RotorRtds test_parts = Make(std::move(p));
  HybridTest& test = *test_parts.test;
  test.Run();
  ASSERT_EQ(test.stop().reason, "completed");

  const structures::RotorBlade blade(structures::RepresentativeBlade5b3p5Hz());
  auto damper = Piecewise();
  structures::ModalState y = structures::ModalState::Zero(), k1, k2, k3, k4;
  structures::DamperKinematics kin;
  blade.Kinematics(0.0, y.head<kBladeModes>(), y.tail<kBladeModes>(), kin);
  const double l0 = kin.length;
  Motion prev{0.0, kin.piston_velocity, 0.0};
  double f = 0.0, max_dz = 0.0, max_dphi = 0.0;
  auto z = Ch(test, "z");
  auto phi1 = Ch(test, "phi1");
  const double omega = blade.rotor_speed();
  for (Tick k = 0; k < steps; ++k) {
    const double t = k * dt;
    auto deriv = [&](double tt, const structures::ModalState& s, structures::ModalState& d) {
      blade.Derivative(tt, s, f, structures::DamperForcing::kExact, d);
    };
    deriv(t, y, k1);
    deriv(t + dt / 2, y + dt / 2 * k1, k2);
    deriv(t + dt / 2, y + dt / 2 * k2, k3);
    deriv(t + dt, y + dt * k3, k4);
    y += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    blade.Kinematics(omega * (k + 1) * dt, y.head<kBladeModes>(), y.tail<kBladeModes>(), kin);
    const Motion next{kin.length - l0, kin.piston_velocity, 0.0};
    damper->Advance(dt, prev, next, 0.0);
    prev = next;
    f = damper->force();
    max_dz = std::max(max_dz, std::abs(next.x - z[static_cast<std::size_t>(k + 1)]));
    max_dphi = std::max(max_dphi, std::abs(y(0) - phi1[static_cast<std::size_t>(k + 1)]));
  }
  EXPECT_LT(max_dz, 1e-12);
  EXPECT_LT(max_dphi, 1e-12);
  EXPECT_NEAR(Ch(test, "F_fb").back(), f, 1e-9 * std::abs(f));
}

// Direct coupling with a linear viscous damper converges to the continuously coupled ODE
// (force c·V_d(φ, φ̇) inside the derivative, RK4 at dt/20) at first order in dt: the damper
// force is held over each step (a zero-order hold, O(dt) error). Measured error ratio for
// dt = 2 ms → 1 ms → 0.5 ms: about 2 each halving.
TEST(RotorRtds, DirectCouplingConvergesAtFirstOrderToTheContinuousCoupling) {
  const double c = 2e5, T = 1.0;
  const structures::RotorBlade blade(structures::RepresentativeBlade5b3p5Hz());
  // Reference: RK4 with the damper force evaluated at every stage.
  auto reference = [&](double h) {
    structures::ModalState y = structures::ModalState::Zero(), k1, k2, k3, k4;
    structures::DamperKinematics kin;
    auto deriv = [&](double tt, const structures::ModalState& s, structures::ModalState& d) {
      blade.Kinematics(blade.rotor_speed() * tt, s.head<kBladeModes>(), s.tail<kBladeModes>(), kin);
      blade.Derivative(tt, s, c * kin.piston_velocity, structures::DamperForcing::kExact, d);
    };
    const int n = static_cast<int>(std::lround(T / h));
    for (int k = 0; k < n; ++k) {
      const double t = k * h;
      deriv(t, y, k1);
      deriv(t + h / 2, y + h / 2 * k1, k2);
      deriv(t + h / 2, y + h / 2 * k2, k3);
      deriv(t + h, y + h * k3, k4);
      y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return y;
  };
  const structures::ModalState ref = reference(5e-5);
  double err[3];
  int i = 0;
  for (double dt : {2e-3, 1e-3, 5e-4}) {
    RotorRtdsParts p;
    p.blade = std::make_unique<structures::RotorBlade>(structures::RepresentativeBlade5b3p5Hz());
    p.specimen = Viscous(c);
    p.numerical_damper = Viscous(c);
    p.time = TimeBase(1.0 / dt);
    p.steps = p.time.StepsIn(T);
    p.gamma = {0.0, 0.0};
    RotorRtds test_parts = Make(std::move(p));
  HybridTest& test = *test_parts.test;
    test.Run();
    err[i++] = (test_parts.rotor->state() - ref).head<kBladeModes>().norm() / ref.head<kBladeModes>().norm();
  }
  std::printf("relative modal error: %.3e %.3e %.3e (ratios %.2f %.2f)\n", err[0], err[1], err[2], err[0] / err[1],
              err[1] / err[2]);
  EXPECT_NEAR(err[0] / err[1], 2.0, 0.3);
  EXPECT_NEAR(err[1] / err[2], 2.0, 0.3);
}

// γ = 0 throughout: whatever the rig does (actuator, noisy sensors, a different specimen), the
// blade sees exactly the parallel numerical damper — bit for bit the direct-coupling run whose
// specimen is that numerical damper model at γ = 1.
TEST(RotorRtds, GammaZeroGivesExactlyTheNumericalDamperResult) {
  RotorRtdsParts a = Parts(1.5, 245.0, 241.0);
  a.gamma = {1e9, 5.0};
  RotorRtds with_rig_parts = Make(std::move(a));
  HybridTest& with_rig = *with_rig_parts.test;
  with_rig.Run();
  RotorRtdsParts b;
  b.blade = std::make_unique<structures::RotorBlade>(structures::RepresentativeBlade5b3p5Hz());
  b.specimen = Piecewise();
  b.numerical_damper = Viscous(1.0);
  b.time = TimeBase(1000.0);
  b.steps = b.time.StepsIn(1.5);
  b.gamma = {0.0, 0.0};
  RotorRtds numerical_parts = Make(std::move(b));
  HybridTest& numerical = *numerical_parts.test;
  numerical.Run();
  ASSERT_EQ(with_rig.recording().size(), numerical.recording().size());
  for (const char* ch : {"z", "z_dot", "phi1", "phi4", "phi8", "F_fb"}) {
    auto u = Ch(with_rig, ch), v = Ch(numerical, ch);
    for (std::size_t i = 0; i < u.size(); ++i) ASSERT_EQ(u[i], v[i]) << ch << " sample " << i;
  }
  // The rig did run: its measured force is not the numerical one.
  EXPECT_NE(Ch(with_rig, "F_meas")[1000], Ch(with_rig, "F_num")[1000]);
}

TEST(RotorRtds, GammaRampAndEnvelope) {
  GammaRamp g{3.0, 5.0};
  EXPECT_EQ(g.Value(2.999), 0.0);
  EXPECT_DOUBLE_EQ(g.Value(5.5), 0.5);
  EXPECT_EQ(g.Value(8.0), 1.0);
  EXPECT_EQ(g.Value(100.0), 1.0);
  EXPECT_EQ((GammaRamp{0.0, 0.0}).Value(0.0), 1.0);
  actuators::PerformanceEnvelope e;
  EXPECT_DOUBLE_EQ(e.Utilization(50e3, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(e.Utilization(0.0, -0.5), 1.0);
  EXPECT_DOUBLE_EQ(e.Utilization(-25e3, 0.25), 0.75);
}


// The dashboard's γ: a live value replaces the ramp in the blend (γ = 0: F_fb = F_num exactly,
// whatever the ramp says), NaN goes back to the ramp; the recorded γ is the one used.
TEST(RotorRtds, LiveGammaOverridesTheRampAndNaNFollowsIt) {
  RotorRtdsParts a = Parts(1.0, 245.0, 241.0);
  a.gamma = {0.0, 0.0};  // the schedule says fully physical from the start
  const GammaRamp ramp = a.gamma;
  std::atomic<double> g{0.0};
  RotorRtds test_parts = Make(std::move(a));
  HybridTest& test = *test_parts.test;
  test_parts.blend->SetOverride(&g);
  for (int k = 0; k < 500; ++k) ASSERT_TRUE(test.Step());
  g.store(std::nan(""));
  while (test.Step()) {
  }
  EXPECT_EQ(test.live_phase(), 2);
  EXPECT_STREQ(test.live_reason(), "completed");
  auto gamma = Ch(test, "gamma"), fb = Ch(test, "F_fb"), fnum = Ch(test, "F_num"), fm = Ch(test, "F_meas");
  auto t = Ch(test, "t");
  for (std::size_t k = 1; k <= 500; ++k) {
    ASSERT_EQ(gamma[k], 0.0) << k;
    ASSERT_EQ(fb[k], fnum[k]) << k;
  }
  for (std::size_t k = 501; k < gamma.size(); ++k) {
    ASSERT_EQ(gamma[k], ramp.Value(t[k])) << k;
    ASSERT_EQ(fb[k], fm[k]) << k;  // γ = 1
  }
}

}  // namespace rotor_rtds_test_test
}  // namespace rths::hybrid
