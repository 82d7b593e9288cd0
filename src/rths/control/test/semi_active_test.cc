// Passive, clipped-optimal and over-driven/back-driven controllers: Eq. (19) truth table,
// back-driving conditions (a), (b), (c) on scripted force sequences, the desired-force levels of
// the bang-bang and force-tracking designs in a closed loop under El Centro, the factory, and
// allocation-free Update.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "rths/control/make_controller.h"
#include "rths/control/semi_active.h"
#include "rths/core/error.h"
#include "rths/core/testing/limit_malloc.h"
#include "test_support.h"

namespace rths::control {
namespace semi_active_test {

constexpr double kDt = 1e-3;
constexpr double kKN = 1e3;

TEST(ClippedOptimal, TruthTableOfEq19) {
  constexpr double i = 2.5;
  // Same sign and |f_c| > |F|: on.
  EXPECT_EQ(ClippedOptimalCurrent(150 * kKN, 100 * kKN, i), i);
  EXPECT_EQ(ClippedOptimalCurrent(-150 * kKN, -100 * kKN, i), i);
  // Same sign, |f_c| < |F|: off.
  EXPECT_EQ(ClippedOptimalCurrent(50 * kKN, 100 * kKN, i), 0.0);
  EXPECT_EQ(ClippedOptimalCurrent(-50 * kKN, -100 * kKN, i), 0.0);
  // Opposite signs: off, whatever the magnitudes.
  EXPECT_EQ(ClippedOptimalCurrent(-500 * kKN, 100 * kKN, i), 0.0);
  EXPECT_EQ(ClippedOptimalCurrent(500 * kKN, -100 * kKN, i), 0.0);
  // Boundaries: H(0) = 0.
  EXPECT_EQ(ClippedOptimalCurrent(100 * kKN, 100 * kKN, i), 0.0);
  EXPECT_EQ(ClippedOptimalCurrent(100 * kKN, 0.0, i), 0.0);
}

std::shared_ptr<const LqgDesign> Design(bool bang_bang) {
  static const auto bb = std::make_shared<const LqgDesign>(
      DesignLqg(LqgSpecFor(true, ControllerDesignInputs{})));
  static const auto ft = std::make_shared<const LqgDesign>(
      DesignLqg(LqgSpecFor(false, ControllerDesignInputs{})));
  return bang_bang ? bb : ft;
}

// Drives the ODBD logic from "on" (f_c = +400 kN, F = 150 kN) to "off" (f_c = −400 kN) and
// returns the commands for the scripted |F| sequence that follows.
std::vector<double> SwitchOffThen(OverDrivenBackDrivenController& c,
                                  const std::vector<double>& forces_after) {
  std::vector<double> out;
  out.push_back(c.Step(400 * kKN, 150 * kKN));  // on
  for (double f : forces_after) out.push_back(c.Step(-400 * kKN, f));
  return out;
}

TEST(OverDrivenBackDriven, OverDrivesAtSevenAndAHalfAmps) {
  OverDrivenBackDrivenController c("odbd", Design(true), OdbdParams::BangBang());
  EXPECT_EQ(c.Step(400 * kKN, 100 * kKN), 7.5);
  EXPECT_EQ(c.Step(-400 * kKN, -100 * kKN), 7.5);
}

TEST(OverDrivenBackDriven, ProportionalDriveForForceTracking) {
  OverDrivenBackDrivenController c("odbd_ft", Design(false), OdbdParams::ForceTracking());
  const double kp = 7.5 / 200e3;
  EXPECT_NEAR(c.Step(140 * kKN, 100 * kKN), kp * 40 * kKN, 1e-12);  // 1.5 A
  EXPECT_NEAR(c.Step(-110 * kKN, -100 * kKN), kp * 10 * kKN, 1e-12);
  EXPECT_EQ(c.Step(900 * kKN, 100 * kKN), 7.5);  // clamped at the over-drive level
  EXPECT_EQ(c.Step(-300 * kKN, 10 * kKN), 0.0);  // wrong sign: off (|F| < 25 kN, no back-drive)
}

TEST(OverDrivenBackDriven, EngagesWhenCurrentIsSwitchedOffWithLargeForce) {
  OverDrivenBackDrivenController c("odbd", Design(true), OdbdParams::BangBang());
  const auto cmd = SwitchOffThen(c, {150 * kKN, 140 * kKN, 120 * kKN});
  EXPECT_EQ(cmd[0], 7.5);
  EXPECT_EQ(cmd[1], -7.5);
  EXPECT_EQ(cmd[2], -7.5);
  EXPECT_EQ(cmd[3], -7.5);
  EXPECT_TRUE(c.back_driving());
  // Clipped-optimal turning on again ends back-driving at once.
  EXPECT_EQ(c.Step(400 * kKN, 100 * kKN), 7.5);
  EXPECT_FALSE(c.back_driving());
}

TEST(OverDrivenBackDriven, ConditionB_NotEngagedWhenPreviousCommandWasZero) {
  OverDrivenBackDrivenController c("odbd", Design(true), OdbdParams::BangBang());
  // From rest (previous command 0 A) the logic says "off" with a large, purely velocity-induced
  // force: nothing to back-drive.
  EXPECT_EQ(c.Step(-400 * kKN, 150 * kKN), 0.0);
  EXPECT_EQ(c.Step(-400 * kKN, 160 * kKN), 0.0);
  EXPECT_FALSE(c.back_driving());
}

TEST(OverDrivenBackDriven, ConditionC_ThresholdBlocksAndDisengages) {
  {
    // Switched off while |F| < 25 kN: not engaged.
    OverDrivenBackDrivenController c("odbd", Design(true), OdbdParams::BangBang());
    EXPECT_EQ(c.Step(400 * kKN, 20 * kKN), 7.5);
    EXPECT_EQ(c.Step(-400 * kKN, 24 * kKN), 0.0);
    EXPECT_FALSE(c.back_driving());
  }
  for (auto params : {OdbdParams::BangBang(), OdbdParams::ForceTracking()}) {
    // Engaged at 150 kN; disengaged the step |F| falls below 25 kN (before t_min: (c) has no
    // time restriction), then (b) keeps it off although |F| rises again.
    OverDrivenBackDrivenController c("odbd", Design(true), params);
    const auto cmd = SwitchOffThen(c, {150 * kKN, 90 * kKN, 40 * kKN, 24 * kKN, 30 * kKN, 60 * kKN});
    EXPECT_EQ(cmd[3], -7.5);
    EXPECT_EQ(cmd[4], 0.0);
    EXPECT_EQ(cmd[5], 0.0);
    EXPECT_EQ(cmd[6], 0.0);
    // Negative forces: the threshold is on the magnitude.
    OverDrivenBackDrivenController n("odbd", Design(true), params);
    EXPECT_GT(n.Step(-400 * kKN, -150 * kKN), 0.0);
    EXPECT_EQ(n.Step(400 * kKN, -150 * kKN), -7.5);
    EXPECT_EQ(n.Step(400 * kKN, -26 * kKN), -7.5);
    EXPECT_EQ(n.Step(400 * kKN, -24 * kKN), 0.0);
  }
}

// |F| falls for `fall` steps from 150 kN by 2 kN per step, then rises by 2 kN per step.
std::vector<double> FallThenRise(int fall, int rise) {
  std::vector<double> f;
  double v = 150 * kKN;
  for (int i = 0; i < fall; ++i) f.push_back(v -= 2 * kKN);
  for (int i = 0; i < rise; ++i) f.push_back(v += 2 * kKN);
  return f;
}

TEST(OverDrivenBackDriven, ConditionA_DisengagesWhenForceRisesAfterMinimumTime) {
  const OdbdParams p = OdbdParams::BangBang();
  const int min_steps = static_cast<int>(std::lround(p.min_engage_time / kDt));  // 20
  {
    // A rise after t_min: disengaged on the first step |F| exceeds its minimum by > 1 kN.
    OverDrivenBackDrivenController c("odbd", Design(true), p);
    const auto cmd = SwitchOffThen(c, FallThenRise(30, 5));
    for (int k = 1; k <= 30; ++k) EXPECT_EQ(cmd[k], -7.5) << k;
    EXPECT_EQ(cmd[31], 0.0);  // |F| = min + 2 kN
    EXPECT_EQ(cmd[32], 0.0);  // stays off: (b)
    EXPECT_FALSE(c.back_driving());
  }
  {
    // A rise within t_min is ignored (the field has not collapsed yet) ...
    OverDrivenBackDrivenController c("odbd", Design(true), p);
    const auto cmd = SwitchOffThen(c, FallThenRise(5, 30));
    for (int k = 1; k < min_steps; ++k) EXPECT_EQ(cmd[k], -7.5) << k;
    // ... and acted on once t_min has elapsed.
    EXPECT_EQ(cmd[min_steps + 1], 0.0);
  }
  {
    // A rise within the tolerance (load-cell noise) does not disengage.
    OverDrivenBackDrivenController c("odbd", Design(true), p);
    std::vector<double> f = FallThenRise(30, 0);
    for (int i = 0; i < 10; ++i) f.push_back(f[29] + 0.5 * kKN);
    const auto cmd = SwitchOffThen(c, f);
    EXPECT_EQ(cmd.back(), -7.5);
  }
  {
    // Controller 4 has no condition (a): the same rise keeps back-driving until (c).
    OverDrivenBackDrivenController c("odbd_ft", Design(false), OdbdParams::ForceTracking());
    const auto cmd = SwitchOffThen(c, FallThenRise(30, 5));
    EXPECT_EQ(cmd[31], -7.5);
    EXPECT_EQ(cmd[35], -7.5);
    EXPECT_TRUE(c.back_driving());
  }
}

// ---------------------------------------------------------------------------------------------
// Closed loop: the seed-002 building (exact ZOH), the simple test damper (test_support.h) at
// the seed's interface scales (stroke 1:5, force 1:2), El Centro NS.

struct ClosedLoop {
  double peak_drift[3] = {0, 0, 0};
  double peak_acc[3] = {0, 0, 0};
  double peak_force = 0.0;
  double frac_over_capacity = 0.0;    // |f_c| > 200 kN, strong motion 1–10 s
  double frac_within_capacity = 0.0;  // |f_c| ≤ 200 kN, strong motion 1–10 s
  double peak_desired = 0.0;
};

ClosedLoop RunClosedLoop(Controller& ctl, const std::vector<double>& ag) {
  const test::Plant p = test::MakePlant(kDt);
  test::TestDamper damper;
  Eigen::VectorXd z = Eigen::VectorXd::Zero(6);
  ClosedLoop r;
  int strong = 0, over = 0;
  ctl.Reset();
  for (std::size_t k = 0; k < ag.size(); ++k) {
    const double t = static_cast<double>(k) * kDt;
    const double force = damper.Force(z(3) / 5.0);  // damper (specimen) force, N
    const double f = 0.5 * force;                   // on the structure
    const Eigen::VectorXd y5 = p.c * z + p.d * Eigen::Vector2d(ag[k], f);
    const double y[5] = {y5(0), y5(1), y5(2), y5(3), force};
    const double command = ctl.Update(y);
    const double fc = ctl.desired_force();
    if (t >= 1.0 && t < 10.0 && std::isfinite(fc)) {
      ++strong;
      if (std::abs(fc) > kDamperCapacity) ++over;
      r.peak_desired = std::max(r.peak_desired, std::abs(fc));
    }
    for (int i = 0; i < 3; ++i) {
      const double drift = z(i) - (i > 0 ? z(i - 1) : 0.0);
      r.peak_drift[i] = std::max(r.peak_drift[i], std::abs(drift));
      r.peak_acc[i] = std::max(r.peak_acc[i], std::abs(y5(i)));
    }
    r.peak_force = std::max(r.peak_force, std::abs(force));
    z = p.phi * z + p.gamma * Eigen::Vector2d(ag[k], f);
    damper.Advance(command, kDt);
  }
  if (strong > 0) {
    r.frac_over_capacity = static_cast<double>(over) / strong;
    r.frac_within_capacity = 1.0 - r.frac_over_capacity;
  }
  return r;
}

class ClosedLoopTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ag_ = new std::vector<double>(test::LoadElCentro(kDt, 20.0));
    results_ = new std::map<std::string, ClosedLoop>();
    std::printf("%-32s %7s %7s %7s %7s %7s %7s %8s %8s %6s\n", "controller (test damper)",
                "d1 mm", "d2 mm", "d3 mm", "a1 g", "a2 g", "a3 g", "F kN", "fc_max", ">cap");
    for (std::string_view name : kControllerNames) {
      auto ctl = MakeController(name);
      const ClosedLoop r = RunClosedLoop(*ctl, *ag_);
      (*results_)[std::string(name)] = r;
      std::printf("%-32s %7.1f %7.1f %7.1f %7.3f %7.3f %7.3f %8.1f %8.0f %6.3f\n",
                  std::string(name).c_str(), 1e3 * r.peak_drift[0], 1e3 * r.peak_drift[1],
                  1e3 * r.peak_drift[2], r.peak_acc[0] / 9.80665, r.peak_acc[1] / 9.80665,
                  r.peak_acc[2] / 9.80665, r.peak_force / kKN, r.peak_desired / kKN,
                  r.frac_over_capacity);
    }
  }
  static void TearDownTestSuite() {
    delete ag_;
    delete results_;
  }
  static std::vector<double>* ag_;
  static std::map<std::string, ClosedLoop>* results_;
};
std::vector<double>* ClosedLoopTest::ag_ = nullptr;
std::map<std::string, ClosedLoop>* ClosedLoopTest::results_ = nullptr;

TEST_F(ClosedLoopTest, BangBangDesiredForceExceedsCapacity) {
  ASSERT_FALSE(ag_->empty());
  for (const char* name : {"clipped_optimal_bang_bang", "odbd_bang_bang"}) {
    EXPECT_GT(results_->at(name).frac_over_capacity, 0.95) << name;
  }
}

TEST_F(ClosedLoopTest, ForceTrackingDesiredForceStaysMostlyWithinCapacity) {
  for (const char* name : {"clipped_optimal_force_tracking", "odbd_force_tracking"}) {
    EXPECT_GT(results_->at(name).frac_within_capacity, 0.9) << name;
  }
}

TEST_F(ClosedLoopTest, SemiActiveControllersBeatPassiveOff) {
  // The damper is dissipative whatever the current, and every controller puts current in when
  // the LQG asks for more force: top-floor acceleration and first-storey drift must be below
  // the passive-off values (seed 002 Table 1 shows the same for every controller).
  const ClosedLoop& off = results_->at("passive_off");
  for (std::string_view name : kControllerNames) {
    if (name == "passive_off") continue;
    const ClosedLoop& r = results_->at(std::string(name));
    EXPECT_LT(r.peak_acc[2], off.peak_acc[2]) << name;
    EXPECT_LT(r.peak_drift[0], off.peak_drift[0]) << name;
  }
}

// ---------------------------------------------------------------------------------------------

TEST(MakeController, BuildsEveryNamedControllerAndRejectsOthers) {
  for (std::string_view name : kControllerNames) {
    auto c = MakeController(name);
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(c->name(), name);
  }
  std::vector<double> y = {0, 0, 0, 0, 0};
  EXPECT_EQ(MakeController("passive_off")->Update(y), 0.0);
  EXPECT_EQ(MakeController("passive_on")->Update(y), 2.5);
  EXPECT_TRUE(std::isnan(MakeController("passive_on")->desired_force()));
  for (const char* bad : {"skyhook", "uncontrolled", ""}) {
    try {
      MakeController(bad);
      ADD_FAILURE() << "expected ConfigError for " << bad;
    } catch (const ConfigError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("control"), std::string::npos) << m;
      EXPECT_NE(m.find("odbd_force_tracking"), std::string::npos) << m;
      EXPECT_NE(m.find(std::string("\"") + bad + "\""), std::string::npos) << m;
    }
  }
}

TEST(Controllers, BadMeasurementsCommandZeroAndAreCounted) {
  ClippedOptimalController c("co", Design(true));
  const std::vector<double> short_y = {1.0, 2.0};
  EXPECT_EQ(c.Update(short_y), 0.0);
  const std::vector<double> nan_y = {0, 0, NAN, 0, 1e5};
  EXPECT_EQ(c.Update(nan_y), 0.0);
  EXPECT_EQ(c.faults(), 2u);
  EXPECT_TRUE(c.estimator().state().allFinite());
}

TEST(Controllers, UpdateAllocatesNothing) {
  std::vector<std::unique_ptr<Controller>> all;
  for (std::string_view name : kControllerNames) all.push_back(MakeController(name));
  const double y[5] = {0.3, -0.2, 0.5, 0.01, 120e3};
  double sink = 0.0;
  testing::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    for (auto& c : all) {
      sink += c->Update(y);
      sink += std::isfinite(c->desired_force()) ? c->desired_force() : 0.0;
    }
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
  // The counter is live in this binary: a design (configure time) does allocate.
  testing::AllocationCounter control_sample;
  auto again = MakeController("clipped_optimal_force_tracking");
  EXPECT_GT(control_sample.count(), 0u);
}

}  // namespace semi_active_test
}  // namespace rths::control
