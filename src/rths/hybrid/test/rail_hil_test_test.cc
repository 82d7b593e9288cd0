// Tests of the seed 003 rail-vehicle HIL test: the one loop (hybrid/hybrid_test.h) with the
// vehicle as its substructure (hybrid/rail_substructure.h) and the skyhook chain
// (hybrid/semi_active_chain.h).
#include <gtest/gtest.h>

#include "rths/hybrid/hybrid_test.h"
#include "rths/hybrid/rail_substructure.h"
#include "rths/hybrid/rail_tracking.h"
#include "rths/hybrid/semi_active_chain.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "rths/actuators/first_order_delay_actuator.h"
#include "rths/core/testing/limit_malloc.h"
#include "rths/dampers/bmm_damper.h"

namespace rths::hybrid {
namespace rail_hil_test_test {

// A specimen whose force is proportional to the coil current: F = g i (every force is
// achievable, of either sign), so the exact inverse is i = F_d / g.
class CurrentIsForce final : public dampers::Damper {
 public:
  explicit CurrentIsForce(double g) : g_(g) {}
  std::string_view name() const override { return "current_is_force"; }
  void Reset() override { f_ = 0; }
  void Advance(double, const Motion&, const Motion&, double i) noexcept override { f_ = g_ * i; }
  double force() const noexcept override { return f_; }
  bool healthy() const noexcept override { return true; }

 private:
  double g_, f_ = 0;
};

class ExactInverse final : public inverse::InverseModel {
 public:
  explicit ExactInverse(double g) : g_(g) {}
  std::string_view name() const override { return "exact"; }
  void Reset() noexcept override {}
  double Current(double fd, double, double, double) noexcept override { return fd / g_; }
  double i_min() const noexcept override { return -1e9; }
  double i_max() const noexcept override { return 1e9; }

 private:
  double g_;
};

// Linear sweep f0 -> f1 over T, amplitude A (the seed's 1.5–2 Hz, 4 mm track input).
std::vector<double> Sweep(double dt, std::size_t n, double f0, double f1, double amp) {
  std::vector<double> y(n);
  const double T = dt * static_cast<double>(n - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = dt * static_cast<double>(i);
    y[i] = amp * std::sin(2 * std::numbers::pi * (f0 * t + 0.5 * (f1 - f0) * t * t / T));
  }
  return y;
}

// Seed 003's HIL test in the words of its parts: assembled into the one loop by Make().
struct RailHilParts {
  std::unique_ptr<structures::RailVehicleLateral> vehicle;
  std::vector<double> track;
  std::unique_ptr<actuators::Actuator> servo;
  std::unique_ptr<dampers::Damper> specimen;
  std::unique_ptr<actuators::LoadCell> load_cell;
  std::unique_ptr<control::Skyhook> skyhook;
  std::unique_ptr<inverse::InverseModel> inverse;
  std::unique_ptr<control::CurrentLoop> current_loop;
  InterfaceScaling scaling{1.0, 6.0};
  Tick steps = 0;
};

std::unique_ptr<HybridTest> Make(RailHilParts r) {
  TestParts p;
  p.substructure = std::make_unique<RailSubstructure>(std::move(r.vehicle), std::move(r.track));
  p.actuator = std::move(r.servo);
  p.damper = std::move(r.specimen);
  if (r.load_cell) p.load_cell = std::make_unique<ForceSensorOf<actuators::LoadCell>>(std::move(*r.load_cell));
  SkyhookChainParts ch;
  ch.skyhook = std::move(r.skyhook);
  ch.inverse = std::move(r.inverse);
  ch.current_loop = std::move(r.current_loop);
  ch.scaling = r.scaling;
  p.semi_active = std::make_unique<SkyhookChain>(std::move(ch));
  p.scaling = r.scaling;
  p.time = TimeBase(1000.0);
  p.steps = r.steps;
  p.safe_ramp_s = 0.0;
  p.channels.target = {"d_target", ""};
  p.channels.measured = {"d", ""};
  p.channels.velocity = {"d_dot", ""};
  p.channels.force_true = {"f_specimen", ""};
  p.channels.force_measured = {"f_measured", ""};
  p.channels.coil_current = {};
  return std::make_unique<HybridTest>(std::move(p));
}

RailHilParts Parts(Tick steps, std::unique_ptr<dampers::Damper> specimen,
                   std::unique_ptr<inverse::InverseModel> inv, bool current_loop, bool servo) {
  const double dt = 1e-3;
  RailHilParts p;
  p.vehicle = std::make_unique<structures::RailVehicleLateral>(structures::Seed003RailVehicle(), dt);
  p.track = Sweep(dt, static_cast<std::size_t>(steps) + 1, 1.5, 2.0, 4e-3);
  p.specimen = std::move(specimen);
  p.inverse = std::move(inv);
  p.skyhook = std::make_unique<control::Skyhook>(control::SkyhookParams{}, dt);
  if (current_loop) {
    control::FuzzyPiCurrentParams cp;
    p.current_loop = std::make_unique<control::CurrentLoop>(cp, dampers::CoilParams{}, dt);
  }
  if (servo) {
    actuators::FirstOrderDelayActuator::Params sp;
    sp.tau = 0.002;
    sp.delay = 0.001;
    p.servo = std::make_unique<actuators::FirstOrderDelayActuator>(sp, dt);
  }
  actuators::LoadCellParams lc;
  lc.sensor.noise_sigma = 1.0;
  p.load_cell = std::make_unique<actuators::LoadCell>(lc);
  p.steps = steps;
  return p;
}

TEST(RailHil, TrackingIndexIsEq21) {
  // F_m = sin, F_d = 0.9 sin: Σ(F_m − F_d)² / Σ(F_m − mean)² = 0.01 exactly (zero-mean F_m over
  // whole periods), κ = 0.99; RMSE = 0.1 · rms(sin) = 0.1/√2.
  std::vector<double> fm(1000), fd(1000);
  for (int i = 0; i < 1000; ++i) {
    fm[i] = std::sin(2 * std::numbers::pi * i / 100.0);
    fd[i] = 0.9 * fm[i];
  }
  auto r = TrackingIndex(fm, fd);
  EXPECT_NEAR(r.kappa, 0.99, 1e-12);
  EXPECT_NEAR(r.rmse, 0.1 / std::sqrt(2.0), 1e-12);
  EXPECT_EQ(r.samples, 1000u);
  // A constant offset of F_m's mean does not enter the denominator: F_d = 0 everywhere gives κ = 0
  // for a zero-mean F_m.
  std::vector<double> zero(1000, 0.0);
  EXPECT_NEAR(TrackingIndex(fm, zero).kappa, 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(TrackingIndex(zero, fm).kappa));  // F_m constant
}

// With an achievable desired force and its exact inverse, the only errors are the loop's
// one-step latency, the current loop and 1 N of load-cell noise: κ close to 1. The skyhook
// force must also damp the carbody compared with no damper force at all.
TEST(RailHil, ExactInverseTracksTheDesiredForce) {
  const double g = 1000.0;  // N/A
  const Tick steps = 6000;
  auto test_test = Make(Parts(steps, std::make_unique<CurrentIsForce>(g), std::make_unique<ExactInverse>(g), true, true));
  HybridTest& test = *test_test;
  auto stop = test.Run();
  ASSERT_EQ(stop.reason, "completed");
  const auto& rec = test.recording();
  auto fm = rec.data(rec.Find("f_measured"));
  auto fd = rec.data(rec.Find("f_desired"));
  auto r = TrackingIndex(fm, fd, 1000);
  std::printf("exact inverse: kappa %.5f, rmse %.3f N, peak desired %.1f N\n", r.kappa, r.rmse,
              *std::max_element(fd.begin(), fd.end()));
  EXPECT_GT(r.kappa, 0.98);
  EXPECT_LT(r.kappa, 1.0);
  // Open loop (no force): the carbody velocity RMS must be larger.
  auto open_test = Make(Parts(steps, std::make_unique<CurrentIsForce>(0.0), std::make_unique<ExactInverse>(g), false, false));
  HybridTest& open = *open_test;
  open.Run();
  auto rms = [](std::span<const double> x) {
    double s = 0;
    for (double v : x) s += v * v;
    return std::sqrt(s / x.size());
  };
  const double v_ctl = rms(rec.data(rec.Find("v_c")));
  const double v_open = rms(open.recording().data(open.recording().Find("v_c")));
  std::printf("carbody velocity rms: skyhook %.4g m/s, no damper %.4g m/s\n", v_ctl, v_open);
  EXPECT_LT(v_ctl, v_open);
  // The velocity estimate follows the true velocity (order-2 high-pass at 0.05 Hz, 1.5–2 Hz input).
  const auto vc = rec.data(rec.Find("v_c")), vh = rec.data(rec.Find("v_c_hat"));
  auto vt = TrackingIndex(vc, vh, 2000);
  EXPECT_GT(vt.kappa, 0.95);
}

// The ×6 (seed 003 Sec. 4.2) is applied once each way. A force-proportional specimen (F = g i)
// with its exact inverse, an ideal current loop, servo and load cell delivers what it is asked:
// the coil current over a step is the mean of the two commands around it, so the damper gives
// the mean of the two desired rod forces, and the carbody must then receive the mean of the two
// skyhook forces, −C_sky (ŷ_k−1 + ŷ_k)/2, computed here from the recorded velocity estimate and
// C_sky alone — whatever the scale. The same run with s = 1 and with s = 6 moves the vehicle
// identically (a second ×6 anywhere would multiply its damping by 6); the rod forces asked of
// the damper differ by the factor 6 exactly.
TEST(RailHil, TheForceScaleIsAppliedOnceEachWay) {
  const double g = 1000.0, c_sky = control::SkyhookParams{}.c_sky;
  const Tick steps = 3000;
  auto run = [&](double s) {
    auto p = Parts(steps, std::make_unique<CurrentIsForce>(g), std::make_unique<ExactInverse>(g), false, false);
    p.load_cell.reset();
    p.scaling.force = s;
    auto t = Make(std::move(p));
    EXPECT_EQ(t->Run().reason, "completed");
    return t;
  };
  auto six = run(6.0), one = run(1.0);
  const auto& rec = six->recording();
  auto ch = [](const HybridTest& t, const char* n) { return t.recording().data(t.recording().Find(n)); };
  auto f_veh = ch(*six, "f_vehicle"), f_meas = ch(*six, "f_measured"), f_des = ch(*six, "f_desired");
  auto f_des_veh = ch(*six, "f_desired_vehicle"), v_hat = ch(*six, "v_c_hat");
  double scale = 0;
  for (std::size_t j = 2; j + 1 < rec.size(); ++j) {
    scale = std::max(scale, std::abs(f_veh[j + 1]));
    // The skyhook's force is Eq. (20) on the vehicle side; the damper is asked for it / 6.
    ASSERT_NEAR(f_des_veh[j], -c_sky * v_hat[j], 1e-9 * std::abs(c_sky * v_hat[j]) + 1e-12) << j;
    ASSERT_NEAR(f_des[j], c_sky * v_hat[j] / 6.0, 1e-9 * std::abs(c_sky * v_hat[j]) + 1e-12) << j;
    // The vehicle gets −6 × the measured rod force, and that is the skyhook force delivered.
    ASSERT_NEAR(f_veh[j + 1], -6.0 * f_meas[j], 1e-9 * std::abs(f_meas[j]) + 1e-12) << j;
    const double delivered = -c_sky * 0.5 * (v_hat[j - 1] + v_hat[j]);
    ASSERT_NEAR(f_veh[j + 1], delivered, 1e-9 * std::abs(delivered) + 1e-9) << j;
  }
  EXPECT_GT(scale, 100.0);  // the check had forces to check
  auto yc6 = ch(*six, "y_c"), yc1 = ch(*one, "y_c"), fd1 = ch(*one, "f_desired");
  for (std::size_t j = 0; j < rec.size(); ++j) {
    ASSERT_NEAR(yc6[j], yc1[j], 1e-12 + 1e-9 * std::abs(yc1[j])) << j;
    ASSERT_NEAR(6.0 * f_des[j], fd1[j], 1e-9 * std::abs(fd1[j]) + 1e-12) << j;
  }
}

TEST(RailHil, StepAllocatesNothing) {
  auto bmm = std::make_unique<dampers::BmmDamper>(dampers::Seed003BmmParams());
  auto test_test = Make(Parts(1000, std::move(bmm), std::make_unique<ExactInverse>(200.0), true, true));
  HybridTest& test = *test_test;
  for (int k = 0; k < 10; ++k) test.Step();
  rths::testing::AllocationCounter counter;
  for (int k = 0; k < 500; ++k) ASSERT_TRUE(test.Step());
  EXPECT_EQ(counter.count(), 0u);
}

TEST(RailHil, MissingPartsAreRejected) {
  auto p = Parts(10, std::make_unique<CurrentIsForce>(1.0), nullptr, false, false);
  EXPECT_THROW(Make(std::move(p)), std::invalid_argument);  // the chain needs its inverse model
  auto q = Parts(10, std::make_unique<CurrentIsForce>(1.0), std::make_unique<ExactInverse>(1.0), false, false);
  q.track.resize(5);
  EXPECT_THROW(Make(std::move(q)), std::invalid_argument);  // a track shorter than the test
}

}  // namespace rail_hil_test_test
}  // namespace rths::hybrid
