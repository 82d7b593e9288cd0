// Live gains of the seed-002 controllers (controller.h, semi_active.h): the published names,
// units and ranges; a bound gain changed between Update calls changes the command exactly as
// Eq. (19) and the over-/back-driving rules say (checked against an independent LQG estimator
// fed the same measurements, not against the controller's own earlier output); unbound or
// design-valued gains are bit-identical to a controller never bound; Update stays
// allocation-free with bound gains.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "rths/control/make_controller.h"
#include "rths/control/semi_active.h"
#include "rths/core/testing/limit_malloc.h"
#include "test_support.h"

namespace rths::control {
namespace live_gains_test {

constexpr double kDt = 1e-3;
constexpr double kKN = 1e3;

using Y = std::array<double, 5>;

// Measurements of the seed-002 building (test_support's independent plant) under a 1.1 Hz,
// 3 m/s² sine ground acceleration with the stand-in MR damper held at 1.5 A: an open-loop
// sequence, so every controller sees the same y whatever it commands.
const std::vector<Y>& Measurements() {
  static const std::vector<Y> ys = [] {
    const test::Plant p = test::MakePlant(kDt);
    test::TestDamper damper;
    Eigen::VectorXd z = Eigen::VectorXd::Zero(6);
    std::vector<Y> out;
    for (int k = 0; k < 3000; ++k) {
      const double ag = 3.0 * std::sin(2.0 * M_PI * 1.1 * k * kDt);
      const double force = damper.Force(z(3) / 5.0);
      const double f = 0.5 * force;
      const Eigen::VectorXd y5 = p.c * z + p.d * Eigen::Vector2d(ag, f);
      out.push_back({y5(0), y5(1), y5(2), y5(3), force});
      z = p.phi * z + p.gamma * Eigen::Vector2d(ag, f);
      damper.Advance(1.5, kDt);
    }
    return out;
  }();
  return ys;
}

std::shared_ptr<const LqgDesign> Design(bool bang_bang) {
  static const auto bb = std::make_shared<const LqgDesign>(DesignLqg(LqgSpecFor(true, ControllerDesignInputs{})));
  static const auto ft = std::make_shared<const LqgDesign>(DesignLqg(LqgSpecFor(false, ControllerDesignInputs{})));
  return bang_bang ? bb : ft;
}

const LiveGain* FindGain(const Controller& c, std::string_view name) {
  for (const LiveGain& g : c.live_gains())
    if (g.name == name) return &g;
  return nullptr;
}

std::vector<std::string> GainNames(const Controller& c) {
  std::vector<std::string> n;
  for (const LiveGain& g : c.live_gains()) n.push_back(g.name);
  return n;
}

// Eq. (19) written out here: i_max when (f_c − F) F > 0, else 0.
double Heaviside(double x) { return x > 0.0 ? 1.0 : 0.0; }

TEST(LiveGains, NamesUnitsAndRangesAsPublished) {
  using V = std::vector<std::string>;
  EXPECT_EQ(GainNames(*MakeController("passive_off")), V{"passive_current"});
  EXPECT_EQ(GainNames(*MakeController("passive_on")), V{"passive_current"});
  EXPECT_EQ(GainNames(*MakeController("clipped_optimal_bang_bang")), (V{"max_current", "desired_force_scale"}));
  EXPECT_EQ(GainNames(*MakeController("clipped_optimal_force_tracking")), (V{"max_current", "desired_force_scale"}));
  EXPECT_EQ(GainNames(*MakeController("odbd_bang_bang")),
            (V{"over_drive_current", "back_drive_current", "force_threshold", "desired_force_scale"}));
  EXPECT_EQ(GainNames(*MakeController("odbd_force_tracking")),
            (V{"over_drive_current", "back_drive_current", "proportional_gain", "force_threshold",
               "desired_force_scale"}));

  struct Expect {
    const char* controller;
    const char* gain;
    const char* unit;
    double design, min, max;
  };
  const Expect table[] = {
      {"passive_off", "passive_current", "A", 0.0, 0.0, 7.5},
      {"passive_on", "passive_current", "A", 2.5, 0.0, 7.5},
      {"clipped_optimal_bang_bang", "max_current", "A", 2.5, 0.0, 7.5},
      {"clipped_optimal_force_tracking", "desired_force_scale", "1", 1.0, 0.0, 3.0},
      {"odbd_bang_bang", "over_drive_current", "A", 7.5, 0.0, 7.5},
      {"odbd_bang_bang", "back_drive_current", "A", -7.5, -7.5, 0.0},
      {"odbd_bang_bang", "force_threshold", "N", 25e3, 0.0, 200e3},
      {"odbd_force_tracking", "proportional_gain", "A/N", 7.5 / 200e3, 0.0, 10 * 7.5 / 200e3},
      {"odbd_force_tracking", "desired_force_scale", "1", 1.0, 0.0, 3.0},
  };
  for (const Expect& e : table) {
    auto c = MakeController(e.controller);
    const LiveGain* g = FindGain(*c, e.gain);
    ASSERT_NE(g, nullptr) << e.controller << " " << e.gain;
    EXPECT_EQ(g->unit, e.unit) << e.controller << " " << e.gain;
    EXPECT_DOUBLE_EQ(g->design, e.design) << e.controller << " " << e.gain;
    EXPECT_DOUBLE_EQ(g->min, e.min) << e.controller << " " << e.gain;
    EXPECT_DOUBLE_EQ(g->max, e.max) << e.controller << " " << e.gain;
    EXPECT_FALSE(g->description.empty());
  }
}

TEST(LiveGains, RangeHoldsAConfiguredDesignBeyondTheDriverLimit) {
  ControllerDesignInputs in;
  in.passive_on_current = 10.0;  // a scenario may ask for it (the driver then clamps to 7.5 A)
  auto c = MakeController("passive_on", in);
  EXPECT_EQ(FindGain(*c, "passive_current")->max, 10.0);
}

TEST(LiveGains, UnknownGainIsRefusedWithTheNamesItHas) {
  auto c = MakeController("clipped_optimal_bang_bang");
  std::atomic<double> v{1.0};
  try {
    c->BindGain("over_drive_current", &v);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("clipped_optimal_bang_bang"), std::string::npos) << m;
    EXPECT_NE(m.find("\"over_drive_current\""), std::string::npos) << m;
    EXPECT_NE(m.find("max_current, desired_force_scale"), std::string::npos) << m;
  }
}

TEST(LiveGains, PassiveCommandsTheBoundCurrentFromTheNextUpdate) {
  PassiveController c("passive_on", 2.5);
  std::atomic<double> i{2.5};
  c.BindGain("passive_current", &i);
  const Y& y = Measurements()[100];
  EXPECT_EQ(c.Update(y), 2.5);
  i.store(1.0, std::memory_order_relaxed);
  EXPECT_EQ(c.Update(y), 1.0);
  i.store(7.5, std::memory_order_relaxed);
  EXPECT_EQ(c.Update(y), 7.5);
  i.store(9.0, std::memory_order_relaxed);  // outside the range (the registry refuses it): clamped
  EXPECT_EQ(c.Update(y), 7.5);
  i.store(std::nan(""), std::memory_order_relaxed);  // NaN reads as the design value
  EXPECT_EQ(c.Update(y), 2.5);
  c.BindGain("passive_current", nullptr);  // unbound: the design value
  i.store(0.5, std::memory_order_relaxed);
  EXPECT_EQ(c.Update(y), 2.5);
}

// Clipped-optimal with max_current = 1.2 A and a desired_force_scale changed along the way: each
// command is in {0, 1.2} and equals 1.2 · H((s f_c − F) F) for the f_c of an independent
// estimator fed the same measurements; desired_force() is s f_c.
TEST(LiveGains, ClippedOptimalFollowsEq19WithTheLiveGains) {
  for (bool bang_bang : {true, false}) {
    ClippedOptimalController c("co", Design(bang_bang));
    LqgEstimator reference(Design(bang_bang));
    std::atomic<double> i_max{2.5}, scale{1.0};
    c.BindGain("max_current", &i_max);
    c.BindGain("desired_force_scale", &scale);
    int on = 0, off = 0;
    const auto& ys = Measurements();
    for (std::size_t k = 0; k < ys.size(); ++k) {
      if (k == 500) i_max.store(1.2, std::memory_order_relaxed);
      if (k == 1000) scale.store(0.4, std::memory_order_relaxed);
      if (k == 2000) scale.store(2.5, std::memory_order_relaxed);
      const double s = k < 1000 ? 1.0 : (k < 2000 ? 0.4 : 2.5);
      const double im = k < 500 ? 2.5 : 1.2;
      const double fc = reference.DesiredDamperForce();
      const double F = ys[k][4];
      const double cmd = c.Update(ys[k]);
      reference.Advance(ys[k]);
      ASSERT_EQ(cmd, im * Heaviside((s * fc - F) * F)) << bang_bang << " k " << k;
      ASSERT_NEAR(c.desired_force(), s * fc, 1e-9 * std::abs(fc) + 1e-9) << k;
      if (k >= 500) {
        ASSERT_TRUE(cmd == 0.0 || cmd == 1.2) << k;
        (cmd > 0 ? on : off) += 1;
      }
    }
    // Both branches of H were exercised.
    EXPECT_GT(on, 100) << bang_bang;
    EXPECT_GT(off, 100) << bang_bang;
  }
}

TEST(LiveGains, ClippedOptimalMaxCurrentZeroTurnsItOff) {
  ClippedOptimalController c("co", Design(true));
  std::atomic<double> i_max{2.5};
  c.BindGain("max_current", &i_max);
  const auto& ys = Measurements();
  int on = 0;
  for (std::size_t k = 0; k < 1000; ++k) on += c.Update(ys[k]) == 2.5;
  ASSERT_GT(on, 0);
  i_max.store(0.0, std::memory_order_relaxed);
  for (std::size_t k = 1000; k < ys.size(); ++k) ASSERT_EQ(c.Update(ys[k]), 0.0) << k;
}

// Over-driving, back-driving and the threshold of (c) with bound values, on the scripted forces
// of semi_active_test: the equations of semi_active.h with i_od, i_bd and the threshold replaced.
TEST(LiveGains, OdbdUsesTheLiveOverDriveBackDriveAndThreshold) {
  OverDrivenBackDrivenController c("odbd", Design(true), OdbdParams::BangBang());
  std::atomic<double> i_od{7.5}, i_bd{-7.5}, thr{25e3};
  c.BindGain("over_drive_current", &i_od);
  c.BindGain("back_drive_current", &i_bd);
  c.BindGain("force_threshold", &thr);
  i_od.store(5.0, std::memory_order_relaxed);
  i_bd.store(-3.0, std::memory_order_relaxed);
  EXPECT_EQ(c.Step(400 * kKN, 150 * kKN), 5.0);    // (f_c − F) F > 0: over-driven at the live i_od
  EXPECT_EQ(c.Step(-400 * kKN, 150 * kKN), -3.0);  // switched off from 5 A with |F| ≥ 25 kN: i_bd
  EXPECT_TRUE(c.back_driving());
  thr.store(160e3, std::memory_order_relaxed);      // now |F| = 150 kN < threshold: (c) disengages
  EXPECT_EQ(c.Step(-400 * kKN, 150 * kKN), 0.0);
  EXPECT_FALSE(c.back_driving());
  // With the raised threshold a switch-off at 150 kN does not engage; at 170 kN it does.
  EXPECT_EQ(c.Step(400 * kKN, 150 * kKN), 5.0);
  EXPECT_EQ(c.Step(-400 * kKN, 150 * kKN), 0.0);
  EXPECT_EQ(c.Step(400 * kKN, 170 * kKN), 5.0);
  EXPECT_EQ(c.Step(-400 * kKN, 170 * kKN), -3.0);
  // back_drive_current 0: the engaged state commands 0 A.
  i_bd.store(0.0, std::memory_order_relaxed);
  EXPECT_EQ(c.Step(-400 * kKN, 170 * kKN), 0.0);
}

// Controller 4 through Update: on the steps where (s f_c − F) F > 0 the command is
// clamp(k_p |s f_c − F|, 0, i_od) with the live k_p, s and i_od (f_c from the independent
// estimator); on the others it is 0 or the back-drive current.
TEST(LiveGains, OdbdProportionalDriveUsesTheLiveGainScaleAndClamp) {
  OverDrivenBackDrivenController c("odbd_ft", Design(false), OdbdParams::ForceTracking());
  LqgEstimator reference(Design(false));
  std::atomic<double> kp{7.5 / 200e3}, i_od{7.5}, scale{1.0};
  c.BindGain("proportional_gain", &kp);
  c.BindGain("over_drive_current", &i_od);
  c.BindGain("desired_force_scale", &scale);
  const double kp_live = 4 * 7.5 / 200e3, i_od_live = 2.0, s_live = 1.5;
  kp.store(kp_live, std::memory_order_relaxed);
  i_od.store(i_od_live, std::memory_order_relaxed);
  scale.store(s_live, std::memory_order_relaxed);
  int on = 0, clamped = 0;
  for (const Y& y : Measurements()) {
    const double fc = s_live * reference.DesiredDamperForce();
    const double F = y[4];
    const double cmd = c.Update(y);
    reference.Advance(y);
    ASSERT_NEAR(c.desired_force(), fc, 1e-9 * std::abs(fc) + 1e-9);
    if ((fc - F) * F > 0.0) {
      const double expect = std::clamp(kp_live * std::abs(fc - F), 0.0, i_od_live);
      ASSERT_NEAR(cmd, expect, 1e-12);
      ++on;
      clamped += expect == i_od_live;
    } else {
      ASSERT_TRUE(cmd == 0.0 || cmd == -7.5) << cmd;
    }
  }
  EXPECT_GT(on, 100);
  EXPECT_GT(clamped, 0);       // the live i_od clamp was reached
  EXPECT_LT(clamped, on);      // and the proportional part was used
}

TEST(LiveGains, OdbdDesiredForceScaleZeroNeverDrives) {
  for (const char* name : {"odbd_bang_bang", "odbd_force_tracking"}) {
    auto c = MakeController(name);
    std::atomic<double> scale{0.0};
    c->BindGain("desired_force_scale", &scale);
    // s = 0: (0 − F) F = −F² ≤ 0, never on, so (b) never lets back-driving start either.
    for (const Y& y : Measurements()) ASSERT_EQ(c->Update(y), 0.0) << name;
  }
}

std::uint64_t Bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// Unbound gains, gains bound then unbound, and gains bound to atomics holding the design values
// all give the commands and desired forces of a controller never bound, bit for bit.
TEST(LiveGains, UnboundOrDesignValuedGainsAreBitIdentical) {
  for (std::string_view name : kControllerNames) {
    auto never = MakeController(name);
    auto unbound = MakeController(name);
    auto at_design = MakeController(name);
    std::vector<std::unique_ptr<std::atomic<double>>> sources;
    for (const LiveGain& g : unbound->live_gains()) {
      sources.push_back(std::make_unique<std::atomic<double>>(-123.0));
      unbound->BindGain(g.name, sources.back().get());
      unbound->BindGain(g.name, nullptr);
    }
    for (const LiveGain& g : at_design->live_gains()) {
      sources.push_back(std::make_unique<std::atomic<double>>(g.design));
      at_design->BindGain(g.name, sources.back().get());
    }
    int nonzero = 0;
    for (const Y& y : Measurements()) {
      const double a = never->Update(y), b = unbound->Update(y), c = at_design->Update(y);
      ASSERT_EQ(Bits(a), Bits(b)) << name;
      ASSERT_EQ(Bits(a), Bits(c)) << name;
      ASSERT_EQ(Bits(never->desired_force()), Bits(unbound->desired_force())) << name;
      ASSERT_EQ(Bits(never->desired_force()), Bits(at_design->desired_force())) << name;
      nonzero += a != 0.0;
    }
    if (name != "passive_off") {
      EXPECT_GT(nonzero, 0) << name;
    }
  }
}

TEST(LiveGains, UpdateWithBoundGainsAllocatesNothing) {
  std::vector<std::unique_ptr<Controller>> all;
  std::vector<std::unique_ptr<std::atomic<double>>> sources;
  for (std::string_view name : kControllerNames) {
    all.push_back(MakeController(name));
    for (const LiveGain& g : all.back()->live_gains()) {
      sources.push_back(std::make_unique<std::atomic<double>>(g.design));
      all.back()->BindGain(g.name, sources.back().get());
    }
  }
  const std::vector<Y>& ys = Measurements();  // built before counting
  double sink = 0.0;
  testing::AllocationCounter counter;
  for (int k = 0; k < 200; ++k) {
    for (auto& s : sources) s->store(s->load(std::memory_order_relaxed) * 0.999, std::memory_order_relaxed);
    for (auto& c : all) sink += c->Update(ys[static_cast<std::size_t>(k)]);
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace live_gains_test
}  // namespace rths::control
