#include "rths/hybrid/hybrid_test.h"

#include "rths/hybrid/building_substructure.h"
#include "rths/hybrid/semi_active_chain.h"

#include <gtest/gtest.h>

#include <atomic>

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "rths/actuators/first_order_delay_actuator.h"
#include "rths/control/make_controller.h"
#include "rths/control/semi_active.h"
#include "rths/core/testing/limit_malloc.h"
#include "rths/dampers/linear_viscous.h"
#include "rths/integrators/structural_integrator.h"
#include "rths/structures/linear_mdof.h"

namespace rths::hybrid {
namespace hybrid_test_test {

// A linear spring specimen: F = k x (test double for the delay-instability check).
class SpringSpecimen : public dampers::Damper {
 public:
  explicit SpringSpecimen(double k) : k_(k) {}
  std::string_view name() const override { return "spring"; }
  void Reset() override { f_ = 0; }
  void Advance(double, const Motion&, const Motion& m1, double) noexcept override { f_ = k_ * m1.x; }
  double force() const noexcept override { return f_; }
  bool healthy() const noexcept override { return std::isfinite(f_); }

 private:
  double k_, f_ = 0;
};

std::vector<double> SmoothGround(double rate, Tick steps) {
  std::vector<double> ag(static_cast<std::size_t>(steps + 1));
  for (Tick k = 0; k <= steps; ++k) {
    double t = k / rate;
    ag[static_cast<std::size_t>(k)] = 3.0 * std::sin(2 * M_PI * 1.5 * t) * std::exp(-0.3 * t) * (1 - std::exp(-5 * t));
  }
  return ag;
}

TestParts BaseParts(const std::string& integrator, double rate, Tick steps) {
  TestParts p;
  auto structure = std::make_unique<structures::LinearMdof>(structures::BenchmarkBuilding3Dof());
  auto integ = integrators::MakeStructuralIntegrator(integrator, structure->M(), structure->C(), structure->K(),
                                                     1.0 / rate, {});
  p.substructure = std::make_unique<BuildingSubstructure>(std::move(structure), std::move(integ), SmoothGround(rate, steps));
  p.time = TimeBase(rate);
  p.steps = steps;
  return p;
}

const BuildingSubstructure& Building(const TestParts& p) {
  return static_cast<const BuildingSubstructure&>(*p.substructure);
}

// The semi-active chain of a controller on the 3-storey building's sensors.
std::unique_ptr<SemiActive> Chain(std::unique_ptr<control::Controller> c) {
  return std::make_unique<ControllerChain>(std::move(c), 4);
}

// The hybrid loop with direct coupling and a linear viscous damper F = c·v must reproduce the
// linear structure with the damper's effective damping added, C' = C + s_f·s_d·c·G Gᵀ, solved
// independently by the exact (matrix-exponential, FOH) discretization. This checks the loop
// order, the interface scaling and every sign convention at once.
// Every integrator: the explicit-displacement schemes couple without lag; the others hold the
// specimen force over the step (a one-step lag). Measured: cr 1.5e-5, kr_alpha 2.2e-5, rk4,
// newmark and exact_foh 1.4e-3 of the peak first-floor displacement.
class DirectCoupling : public ::testing::TestWithParam<std::pair<const char*, double>> {};

INSTANTIATE_TEST_SUITE_P(Integrators, DirectCoupling,
                         ::testing::Values(std::pair{"cr", 1e-4}, std::pair{"kr_alpha", 1e-4},
                                           std::pair{"rk4", 5e-3}, std::pair{"newmark", 5e-3},
                                           std::pair{"exact_foh", 5e-3}),
                         [](const auto& info) { return std::string(info.param.first); });

TEST_P(DirectCoupling, ViscousDamperMatchesTheEquivalentLinearSystem) {
  const double rate = 1024, c = 2.0e6;  // N·s/m at specimen scale
  const Tick steps = 4096;
  const auto [integrator, tolerance] = GetParam();
  TestParts p = BaseParts(integrator, rate, steps);
  p.damper = std::make_unique<dampers::LinearViscous>(dampers::LinearViscousParams{c, 0.0});
  const Eigen::VectorXd G = Building(p).structure().G();
  const Eigen::MatrixXd M = Building(p).structure().M(), K = Building(p).structure().K();
  const Eigen::MatrixXd Ceq = Building(p).structure().C() + p.scaling.force * p.scaling.displacement * c * G * G.transpose();
  std::vector<double> ag = Building(p).ground_accel();
  HybridTest test(std::move(p));
  auto stop = test.Run();
  ASSERT_EQ(stop.reason, "completed");

  // Reference: exact FOH of the equivalent linear system at a 16× finer step.
  const int fine = 16;
  const double h = 1.0 / (rate * fine);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6, 6);
  A.topRightCorner(3, 3).setIdentity();
  A.bottomLeftCorner(3, 3) = -M.inverse() * K;
  A.bottomRightCorner(3, 3) = -M.inverse() * Ceq;
  Eigen::VectorXd B = Eigen::VectorXd::Zero(6);
  B.tail(3) = -Eigen::VectorXd::Ones(3);
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(8, 8);
  aug.topLeftCorner(6, 6) = A * h;
  aug.block(0, 6, 6, 1) = B * h;
  aug(6, 7) = 1.0;
  Eigen::MatrixXd E = aug.exp();
  Eigen::VectorXd z = Eigen::VectorXd::Zero(6);
  auto x1 = test.recording().data(test.recording().Find("x1"));
  auto fm = test.recording().data(test.recording().Find("fm"));
  double max_err = 0, max_x = 0, max_f_err = 0, max_f = 0;
  for (Tick k = 0; k < steps; ++k) {
    for (int j = 0; j < fine; ++j) {
      double s0 = static_cast<double>(j) / fine, s1 = static_cast<double>(j + 1) / fine;
      double u0 = ag[k] + s0 * (ag[k + 1] - ag[k]), u1 = ag[k] + s1 * (ag[k + 1] - ag[k]);
      z = E.topLeftCorner(6, 6) * z + E.block(0, 6, 6, 1) * u0 + E.block(0, 7, 6, 1) * (u1 - u0);
    }
    max_err = std::max(max_err, std::abs(z(0) - x1[k + 1]));
    max_x = std::max(max_x, std::abs(z(0)));
    // Damper force at specimen scale: c · s_d · v1.
    double f_ref = c * p.scaling.displacement * z(3);
    max_f_err = std::max(max_f_err, std::abs(f_ref - fm[k + 1]));
    max_f = std::max(max_f, std::abs(f_ref));
  }
  EXPECT_GT(max_x, 1e-3);
  EXPECT_LT(max_err / max_x, tolerance) << "max |x1 - ref| = " << max_err;
  EXPECT_LT(max_f_err / max_f, 2.5 * tolerance) << "max |F - ref| = " << max_f_err;
}

TEST(HybridTest, StepAllocatesNothing) {
  const double rate = 1024;
  TestParts p = BaseParts("cr", rate, 2000);
  p.damper = std::make_unique<dampers::LinearViscous>(dampers::LinearViscousParams{1e6, 1e5});
  p.actuator = std::make_unique<actuators::FirstOrderDelayActuator>(actuators::FirstOrderDelayActuator::Params{0.02, 0.005}, 1.0 / 1024);
  p.damper_substeps = 4;
  HybridTest test(std::move(p));
  for (int k = 0; k < 10; ++k) test.Step();
  testing::AllocationCounter counter;
  for (int k = 0; k < 1000; ++k) test.Step();
  EXPECT_EQ(counter.count(), 0u);
}

// A failsafe trip inside Step() allocates nothing either (the stop reason is a static string).
TEST(HybridTest, AFailsafeTripAllocatesNothing) {
  TestParts p = BaseParts("cr", 1024, 8000);
  p.damper = std::make_unique<dampers::LinearViscous>(dampers::LinearViscousParams{1e5, 0});
  p.actuator = std::make_unique<actuators::FirstOrderDelayActuator>(actuators::FirstOrderDelayActuator::Params{0.01, 0.0}, 1.0 / 1024);
  p.failsafe.velocity_mps = 1e-3;  // "failsafe:velocity" is longer than a short string
  HybridTest test(std::move(p));
  testing::AllocationCounter counter;
  while (test.Step()) {
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(test.stop().reason, "failsafe:velocity");
}

TEST(HybridTest, RunsAreBitForBitDeterministic) {
  auto run = [] {
    TestParts p = BaseParts("rk4", 1024, 3000);
    p.damper = std::make_unique<dampers::LinearViscous>(dampers::LinearViscousParams{1e6, 0});
    p.actuator = std::make_unique<actuators::FirstOrderDelayActuator>(actuators::FirstOrderDelayActuator::Params{0.02, 0.003}, 1.0 / 1024);
    HybridTest t(std::move(p));
    t.Run();
    auto d = t.recording().data(t.recording().Find("fm"));
    return std::vector<double>(d.begin(), d.end());
  };
  EXPECT_EQ(run(), run());
}

TEST(HybridTest, StrokeLimitTripsTheFailsafeWithReasonAndTime) {
  TestParts p = BaseParts("cr", 1024, 8000);
  p.damper = std::make_unique<dampers::LinearViscous>(dampers::LinearViscousParams{1e5, 0});
  p.actuator = std::make_unique<actuators::FirstOrderDelayActuator>(actuators::FirstOrderDelayActuator::Params{0.01, 0.0}, 1.0 / 1024);
  p.failsafe.stroke_m = 1e-3;  // 1 mm at specimen scale
  HybridTest test(std::move(p));
  auto stop = test.Run();
  EXPECT_EQ(stop.reason, "failsafe:stroke");
  EXPECT_GT(stop.time_s, 0.0);
  EXPECT_LT(stop.time_s, 8000 / 1024.0);
  // The recording holds everything up to and including the tripping sample, then the safe ramp
  // (0.5 s by default: 512 samples at 1024 Hz).
  const auto& rec = test.recording();
  const auto trip = static_cast<std::size_t>(stop.tick);
  ASSERT_EQ(rec.size(), trip + 1 + 512);
  EXPECT_DOUBLE_EQ(stop.safe_ramp_s, 0.5);
  auto xm = rec.data(rec.Find("xm"));
  EXPECT_GT(std::abs(xm[trip]), 1e-3);
  auto safe = rec.data(rec.Find("safe_ramp"));
  EXPECT_EQ(safe[trip], 0.0);
  EXPECT_EQ(safe[trip + 1], 1.0);
  EXPECT_EQ(safe.back(), 1.0);
}

// The safe stop holds the actuator at the position measured at the trip (a first-order actuator
// without delay settles on it) and ramps the current linearly to zero; the numerical model is
// frozen meanwhile.
TEST(HybridTest, SafeRampHoldsTheActuatorAndRampsTheCurrentToZero) {
  TestParts p = BaseParts("cr", 1024, 8000);
  p.damper = std::make_unique<dampers::LinearViscous>(dampers::LinearViscousParams{1e5, 0});
  p.actuator = std::make_unique<actuators::FirstOrderDelayActuator>(actuators::FirstOrderDelayActuator::Params{0.01, 0.0}, 1.0 / 1024);
  p.semi_active = Chain(std::make_unique<control::PassiveController>("passive", 2.0));
  p.failsafe.stroke_m = 1e-3;
  p.safe_ramp_s = 0.25;
  HybridTest test(std::move(p));
  auto stop = test.Run();
  ASSERT_EQ(stop.reason, "failsafe:stroke");
  const auto& rec = test.recording();
  const auto trip = static_cast<std::size_t>(stop.tick);
  ASSERT_EQ(rec.size(), trip + 1 + 256);
  auto xc = rec.data(rec.Find("xc")), xm = rec.data(rec.Find("xm")), i = rec.data(rec.Find("i_cmd"));
  auto x1 = rec.data(rec.Find("x1"));
  for (std::size_t k = trip + 1; k < rec.size(); ++k) {
    EXPECT_DOUBLE_EQ(xc[k], xm[trip]);  // held at the measured position
    EXPECT_DOUBLE_EQ(x1[k], x1[trip]);  // model frozen
    const double expected = 2.0 * static_cast<double>(rec.size() - 1 - k) / 256.0;
    EXPECT_NEAR(i[k], expected, 1e-12) << k;
  }
  EXPECT_EQ(i.back(), 0.0);
  EXPECT_NEAR(xm.back(), xm[trip], 1e-3 * std::abs(xm[trip]));  // settled on the hold (τ = 10 ms)
}

// Delay on a stiff specimen acts as negative damping (the classic RTHS instability): the
// detector must stop the test on the sustained growth, well before anything overflows.
TEST(HybridTest, DelayInstabilityIsDetected) {
  TestParts p = BaseParts("cr", 1024, 60 * 1024);
  p.damper = std::make_unique<SpringSpecimen>(4.0e8);
  p.actuator = std::make_unique<actuators::FirstOrderDelayActuator>(actuators::FirstOrderDelayActuator::Params{1e-4, 0.030}, 1.0 / 1024);
  HybridTest test(std::move(p));
  auto stop = test.Run();
  EXPECT_EQ(stop.reason, "failsafe:instability");
  EXPECT_LT(stop.time_s, 60.0);
  // Without the delay the same test completes.
  TestParts q = BaseParts("cr", 1024, 20 * 1024);
  q.damper = std::make_unique<SpringSpecimen>(4.0e8);
  HybridTest ok(std::move(q));
  EXPECT_EQ(ok.Run().reason, "completed");
}

// An external trip (the real-time executive's overrun abort, a link fault) goes through the
// same safe stop and ends with its reason.
TEST(HybridTest, RequestTripRunsTheSafeStopAndStopsWithTheReason) {
  TestParts p = BaseParts("cr", 1024, 5000);
  p.damper = std::make_unique<dampers::LinearViscous>(dampers::LinearViscousParams{1e5, 0});
  p.safe_ramp_s = 0.125;
  HybridTest test(std::move(p));
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(test.Step());
  test.RequestTrip("failsafe:overrun");
  int ramp = 0;
  while (test.Step()) ++ramp;
  EXPECT_EQ(ramp + 1, 128);
  EXPECT_EQ(test.stop().reason, "failsafe:overrun");
  EXPECT_NEAR(test.stop().time_s, 100 / 1024.0, 1e-12);
  EXPECT_NEAR(test.stop().safe_ramp_s, 0.125, 1e-12);
  EXPECT_EQ(test.recording().size(), 101u + 128u);
}

// A trip less than safe_ramp_s before the end: the ramp runs its full length past the last tick
// of the test (the recording has room for it) and records the ground at rest past the record's
// end (it read ground_accel out of bounds: a segfault of `rths run` at 100 kHz).
TEST(HybridTest, SafeRampPastTheEndOfTheTestRecordsTheGroundAtRest) {
  const Tick steps = 200;
  TestParts p = BaseParts("cr", 1024, steps);
  p.damper = std::make_unique<dampers::LinearViscous>(dampers::LinearViscousParams{1e5, 0});
  p.safe_ramp_s = 0.125;  // 128 ticks
  const std::vector<double> ag = Building(p).ground_accel();
  HybridTest test(std::move(p));
  for (int k = 0; k < 150; ++k) ASSERT_TRUE(test.Step());
  test.RequestTrip("failsafe:overrun");
  int ramp = 0;
  while (test.Step()) ++ramp;
  EXPECT_EQ(ramp + 1, 128);
  EXPECT_EQ(test.stop().reason, "failsafe:overrun");
  EXPECT_NEAR(test.stop().safe_ramp_s, 0.125, 1e-12);
  const auto& rec = test.recording();
  ASSERT_EQ(rec.size(), 151u + 128u);
  auto rag = rec.data(rec.Find("ag"));
  for (std::size_t k = 0; k < rec.size(); ++k)
    EXPECT_EQ(rag[k], k <= static_cast<std::size_t>(steps) ? ag[k] : 0.0) << k;
}

TEST(HybridTest, RequestStopEndsTheRunWithTheGivenReason) {
  TestParts p = BaseParts("cr", 1024, 5000);
  HybridTest test(std::move(p));
  for (int k = 0; k < 100; ++k) test.Step();
  test.RequestStop("operator");
  EXPECT_FALSE(test.Step());
  EXPECT_EQ(test.stop().reason, "operator");
  EXPECT_NEAR(test.stop().time_s, 100 / 1024.0, 1e-12);
}


// The dashboard's current_scale multiplies the controller's command each step: a passive 2 A
// controller scaled by 0.25 commands 0.5 A from the next step on; the phase seen by monitors
// goes running -> safe ramp (with the trip reason) -> stopped.
TEST(HybridTest, CurrentScaleMultipliesTheCommandAndThePhaseIsPublished) {
  TestParts p = BaseParts("cr", 1024, 2000);
  p.damper = std::make_unique<dampers::LinearViscous>(dampers::LinearViscousParams{1e5, 0});
  p.semi_active = Chain(std::make_unique<control::PassiveController>("passive", 2.0));
  p.safe_ramp_s = 0.125;
  std::atomic<double> scale{1.0};
  HybridTest test(std::move(p));
  test.SetCurrentScale(&scale);
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(test.Step());
  EXPECT_EQ(test.live_phase(), 0);
  EXPECT_EQ(test.live_reason(), nullptr);
  scale.store(0.25);
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(test.Step());
  const auto i = test.recording().data(test.recording().Find("i_cmd"));
  for (std::size_t k = 1; k <= 100; ++k) EXPECT_EQ(i[k], 2.0) << k;
  for (std::size_t k = 101; k <= 200; ++k) EXPECT_EQ(i[k], 0.5) << k;
  test.RequestTrip("failsafe:overrun");
  ASSERT_TRUE(test.Step());
  EXPECT_EQ(test.live_phase(), 1);
  EXPECT_STREQ(test.live_reason(), "failsafe:overrun");
  while (test.Step()) {
  }
  EXPECT_EQ(test.live_phase(), 2);
  EXPECT_STREQ(test.live_reason(), "failsafe:overrun");
}

// A live controller gain bound to an atomic (what `rths run --dashboard` does through the
// parameter registry) reaches the command from the next step on: the clipped-optimal controller
// commands 2.5 A or 0 (Eq. 19) and, once max_current is set to 0 after step 1500, exactly 0
// from sample 1501 on, with the damper really carrying force throughout.
TEST(HybridTest, LiveMaxCurrentZeroTurnsTheClippedOptimalCommandOffFromTheNextStep) {
  const double rate = 1024;
  TestParts p = BaseParts("cr", rate, 3000);
  p.damper = std::make_unique<dampers::LinearViscous>(dampers::LinearViscousParams{2e6, 0});
  control::ControllerDesignInputs in;
  in.dt = 1.0 / rate;
  auto controller = control::MakeController("clipped_optimal_bang_bang", in);
  std::atomic<double> max_current{2.5};
  controller->BindGain("max_current", &max_current);
  p.semi_active = Chain(std::move(controller));
  HybridTest test(std::move(p));
  for (int k = 0; k < 1500; ++k) ASSERT_TRUE(test.Step());
  max_current.store(0.0, std::memory_order_relaxed);
  while (test.Step()) {
  }
  ASSERT_EQ(test.stop().reason, "completed");
  const auto i = test.recording().data(test.recording().Find("i_cmd"));
  const auto f = test.recording().data(test.recording().Find("fm"));
  ASSERT_EQ(i.size(), 3001u);
  int on = 0;
  for (std::size_t k = 1; k <= 1500; ++k) {
    ASSERT_TRUE(i[k] == 0.0 || i[k] == 2.5) << k << " " << i[k];
    on += i[k] == 2.5;
  }
  EXPECT_GT(on, 50);
  double peak_force_after = 0;
  for (std::size_t k = 1501; k <= 3000; ++k) {
    ASSERT_EQ(i[k], 0.0) << k;
    peak_force_after = std::max(peak_force_after, std::abs(f[k]));
  }
  EXPECT_GT(peak_force_after, 1e3);  // the loop kept running with a loaded damper
}

}  // namespace hybrid_test_test
}  // namespace rths::hybrid
