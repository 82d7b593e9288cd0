#include "rths/scenario/build.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "rths/core/error.h"
#include "rths/dampers/current_driver.h"
#include "rths/dampers/hyperbolic_tangent.h"
#include "rths/scenario/damper_params.h"
#include "rths/scenario/run.h"

namespace rths::scenario {
namespace build_test {

std::string Benchmark() { return std::string(RTHS_SOURCE_DIR) + "/scenarios/building_mr_benchmark.toml"; }

TEST(BuildTest, SetupsChooseTheirIntegratorTransferSystemAndCompensation) {
  for (auto [setup, integ, act, comp] : {std::tuple{"sim", "cr", "", ""},
                                         {"illinois", "rk4", "servo_hydraulic", "model_based_ff_fb"},
                                         {"lehigh", "cr", "first_order_delay", "lehigh_inverse"}}) {
    auto s = LoadScenario(Benchmark(), {"excitation.source=synthetic", "duration_s=0.2", std::string("setup=") + setup});
    auto b = BuildTest(s);
    EXPECT_EQ(b.info.integrator, integ) << setup;
    EXPECT_EQ(b.info.actuator, act) << setup;
    EXPECT_EQ(b.info.compensation, comp) << setup;
    EXPECT_EQ(b.parts.actuator != nullptr, std::string(setup) != "sim");
    EXPECT_EQ(b.parts.steps, 205);  // 0.2 s at 1024 Hz, rounded to the nearest tick
  }
}

TEST(BuildTest, UncontrolledHasNoDamperAndNoController) {
  auto s = LoadScenario(Benchmark(), {"excitation.source=synthetic", "duration_s=0.2", "control=uncontrolled", "setup=lehigh"});
  auto b = BuildTest(s);
  EXPECT_EQ(b.parts.damper, nullptr);
  EXPECT_EQ(b.controller, nullptr);
  EXPECT_EQ(b.parts.semi_active, nullptr);
  EXPECT_EQ(b.parts.actuator, nullptr);
}

TEST(BuildTest, CommittedDamperParametersLoadAndAreMonotone) {
  auto p = ReadMrTanhParams(std::string(RTHS_SOURCE_DIR) + "/data/dampers/mr200kn_tanh.toml");
  EXPECT_NO_THROW(p.Validate());
  EXPECT_LT(p.f0.Evaluate(0.0), p.f0.Evaluate(2.5));
  EXPECT_LE(p.f0.Evaluate(2.5), p.f0.Evaluate(7.5));
}

// The committed 200 kN set's current chain (driver + coil + field lag) against the first-order
// law identified for the Lord 20-ton (200 kN) damper on a current driver, H(s) = eta/(s + eta),
// eta = 31.4 1/s (Yang et al., Eng. Struct. 24 (2002); data/dampers/mr200kn_tanh.toml): the
// effective current reaches 1 - 1/e of a command step at t = 1/eta, for a step up and a step down.
TEST(BuildTest, CommittedCurrentChainHasYang2002TimeConstant) {
  const auto p = ReadMrTanhParams(std::string(RTHS_SOURCE_DIR) + "/data/dampers/mr200kn_tanh.toml");
  const double eta = 31.4, h = 1.0 / 8192.0;
  // Time at which i_f first crosses from + (to - from) (1 - 1/e), linearly interpolated.
  auto t63 = [&](double from, double to, double* t95) {
    dampers::CurrentDriver d(p.driver);
    for (int k = 0; k < 8 * 8192; ++k) d.Advance(h, from);  // settle
    const double l63 = from + (to - from) * (1.0 - std::exp(-1.0)), l95 = from + 0.95 * (to - from);
    double prev = d.field_current(), t = -1.0;
    *t95 = -1.0;
    for (int k = 1; k <= 8192 && *t95 < 0.0; ++k) {
      d.Advance(h, to);
      const double now = d.field_current();
      if (t < 0.0 && (now - l63) * (to - from) >= 0.0) t = (k - 1 + (l63 - prev) / (now - prev)) * h;
      if ((now - l95) * (to - from) >= 0.0) *t95 = k * h;
      prev = now;
    }
    return t;
  };
  double up95 = 0.0, down95 = 0.0;
  const double up = t63(0.0, 2.5, &up95), down = t63(2.5, 0.0, &down95);
  std::printf("  [chain] 0->2.5 A: 63.2 %% at %.1f ms, 95 %% at %.1f ms; 2.5->0 A: %.1f ms, %.1f ms "
              "(first-order law: %.1f ms, %.1f ms)\n",
              1e3 * up, 1e3 * up95, 1e3 * down, 1e3 * down95, 1e3 / eta, 3e3 / eta);
  EXPECT_NEAR(up, 1.0 / eta, 0.03 / eta);
  EXPECT_NEAR(down, 1.0 / eta, 0.03 / eta);

  // The force at a constant 50 mm/s (seed 002 Figs. 6-7 protocol) with the committed set: 90 % of
  // the 0 -> 2.5 A rise with a 2.5 A and a 7.5 A (over-driven) command; 90 % of the 2.5 -> 0 A
  // decay with a 0 A and a -7.5 A (back-driven) command. Seed 002: over-driving raises the force
  // faster, back-driving cuts it faster.
  auto force_step = [&](double before, double after, double level, bool rising) {
    dampers::HyperbolicTangentDamper d(p);
    const double v = 0.05, dt = 1.0 / 1024;
    const int n_pre = 1024, n = 1024;
    const double x0 = -v * (n_pre + 0.5 * n) * dt;
    rths::Motion m{x0, v, 0.0};
    double t_cross = -1.0, f_end = 0.0;
    for (int j = 0; j < n_pre + n; ++j) {
      const rths::Motion next{x0 + v * (j + 1) * dt, v, 0.0};
      d.Advance(dt, m, next, j < n_pre ? before : after);
      m = next;
      if (j >= n_pre && t_cross < 0.0 && level > 0.0 &&
          (rising ? d.force() >= level : d.force() <= level))
        t_cross = (j - n_pre + 1) * dt;
      f_end = d.force();
    }
    return level > 0.0 ? t_cross : f_end;
  };
  const double f_off = force_step(0.0, 0.0, -1.0, true), f_on = force_step(2.5, 2.5, -1.0, true);
  const double rise25 = force_step(0.0, 2.5, f_off + 0.9 * (f_on - f_off), true);
  const double rise75 = force_step(0.0, 7.5, f_off + 0.9 * (f_on - f_off), true);
  const double decay0 = force_step(2.5, 0.0, f_off + 0.1 * (f_on - f_off), false);
  const double decay_bd = force_step(2.5, -7.5, f_off + 0.1 * (f_on - f_off), false);
  std::printf("  [chain] 50 mm/s, %.1f -> %.1f kN: 90 %% rise %.1f ms (2.5 A), %.1f ms (7.5 A); "
              "90 %% decay %.1f ms (0 A), %.1f ms (-7.5 A)\n",
              f_off / 1e3, f_on / 1e3, 1e3 * rise25, 1e3 * rise75, 1e3 * decay0, 1e3 * decay_bd);
  EXPECT_GT(rise75, 0.0);
  EXPECT_LT(rise75, rise25);
  EXPECT_GT(decay_bd, 0.0);
  EXPECT_LT(decay_bd, decay0);
}

TEST(BuildTest, LehighAlphaScalesWithTheRate) {
  // α = rate × 29/1024 s: at 4096 Hz the Lehigh compensator uses 116 samples; the run completes.
  auto s = LoadScenario(Benchmark(), {"excitation.source=synthetic", "duration_s=2.0", "setup=lehigh", "rate_hz=4096"});
  RunOptions o;
  o.reference = false;
  auto r = RunScenario(s, o);
  EXPECT_EQ(r.summary["stop"]["reason"], "completed");
  EXPECT_EQ(r.summary["steps"].get<long>(), 8192);
}

}  // namespace build_test
}  // namespace rths::scenario

#include "rths/core/testing/limit_malloc.h"
#include "rths/hybrid/hybrid_test.h"

namespace rths::scenario {
namespace build_test {

// The step path of every full benchmark configuration — tanh damper with its driver, LQG
// controllers, servo-hydraulic or lag+delay actuator, compensators, sensors — allocates nothing.
TEST(BuildTest, EveryBenchmarkConfigurationStepsWithoutAllocating) {
  for (const char* setup : {"sim", "illinois", "lehigh"}) {
    for (const char* control : {"passive_on", "clipped_optimal_bang_bang", "odbd_force_tracking"}) {
      auto s = LoadScenario(Benchmark(), {"excitation.source=synthetic", "duration_s=3.0",
                                          std::string("setup=") + setup, std::string("control=") + control});
      hybrid::HybridTest t(BuildTest(s).parts);
      for (int k = 0; k < 200; ++k) t.Step();
      testing::AllocationCounter counter;
      for (int k = 0; k < 2000; ++k) t.Step();
      EXPECT_EQ(counter.count(), 0u) << setup << " " << control;
    }
  }
}

}  // namespace build_test
}  // namespace rths::scenario

namespace rths::scenario {
namespace build_test {

// A lab table keeps the settings of every compensator; choosing another one must not turn those
// settings into "unknown key" errors.
TEST(BuildTest, EveryCompensatorBuildsFromTheBenchmarkLabTables) {
  for (const char* comp : {"none", "lehigh_inverse", "polynomial", "ats", "model_based_ff_fb"}) {
    auto s = LoadScenario(Benchmark(), {"excitation.source=synthetic", "duration_s=0.5", "setup=illinois",
                                        std::string("lab.illinois.compensation=") + comp});
    EXPECT_EQ(BuildTest(s).info.compensation, comp);
  }
}

}  // namespace build_test
}  // namespace rths::scenario

namespace rths::scenario {
namespace build_test {

// The hydraulic lag-damper models (issue 3 item 1) are reachable from a scenario and run in the
// loop; a lightly loaded 15 kN damper under the benchmark building completes.
TEST(BuildTest, HydraulicDamperModelsBuildAndRun) {
  for (const char* model : {"hydraulic_baseline", "hydraulic_refined", "hydraulic_semi_active", "piecewise_linear_relief"}) {
    auto s = LoadScenario(Benchmark(), {"excitation.source=synthetic", "duration_s=1.0", "control=passive_off",
                                        std::string("damper.model=") + model});
    auto b = BuildTest(s);
    EXPECT_EQ(b.info.damper, model);
    hybrid::HybridTest t(std::move(b.parts));
    EXPECT_EQ(t.Run().reason, "completed") << model;
  }
}

}  // namespace build_test
}  // namespace rths::scenario

namespace rths::scenario {
namespace build_test {

// A stop requested before the first step (a signal during set-up) still gives a complete summary:
// stop.reason "signal" at t = 0, exit status 3, and no tracking criteria from a 1-sample record.
TEST(RunScenario, StopBeforeTheFirstStepGivesACompleteSummary) {
  auto s = LoadScenario(Benchmark(), {"excitation.source=synthetic", "duration_s=1.0", "setup=lehigh"});
  std::atomic<const char*> flag{"signal"};
  RunOptions o;
  o.stop_flag = &flag;
  auto r = RunScenario(s, o);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.summary["stop"]["reason"], "signal");
  EXPECT_EQ(r.summary["stop"]["time_s"].get<double>(), 0.0);
  EXPECT_TRUE(r.summary["tracking"].contains("note"));
}

}  // namespace build_test
}  // namespace rths::scenario

namespace rths::scenario {
namespace build_test {

// The LVDT's converter must not hide a stroke-limit crossing by saturating at the limit: a far
// too strong excitation trips failsafe:stroke in the emulated lab as it does with direct coupling.
// (The Illinois servo-valve cannot drive the loaded actuator fast enough to reach its stroke
// limit at all in this test: its flow saturates first.)
TEST(RunScenario, StrokeLimitTripsInTheEmulatedLabsToo) {
  for (const char* setup : {"sim", "lehigh"}) {
    auto s = LoadScenario(Benchmark(), {"excitation.source=synthetic", "duration_s=10.0", "control=passive_off",
                                        "excitation.scale=40.0", std::string("setup=") + setup,
                                        "failsafe.velocity_mm_s=1e8", "failsafe.force_kN=1e8", "failsafe.instability=false",
                                        "failsafe.response_mm=1e6"});
    RunOptions o;
    o.reference = false;
    auto r = RunScenario(s, o);
    EXPECT_EQ(r.summary["stop"]["reason"], "failsafe:stroke") << setup;
    EXPECT_EQ(r.exit_code, 3) << setup;
  }
}

// A lab run too short for the J1 search still completes with a summary (the criteria are
// reported as not computed) rather than failing as bad input.
TEST(RunScenario, ShortLabRunReportsTrackingAsNotComputed) {
  auto s = LoadScenario(Benchmark(), {"excitation.source=synthetic", "duration_s=0.03", "setup=lehigh"});
  auto r = RunScenario(s, RunOptions{});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.summary["stop"]["reason"], "completed");
  EXPECT_TRUE(r.summary["tracking"].contains("note"));
}

}  // namespace build_test
}  // namespace rths::scenario

// Labs users define: `setup = "NAME"` selects the [lab.NAME] table (docs/scenarios.md,
// "[lab.NAME]"); nothing about a lab is chosen in code by its name.
namespace rths::scenario {
namespace build_test {

const std::string kBenchmark = Benchmark();
const std::string kMyRig = std::string(RTHS_SOURCE_DIR) + "/scenarios/examples/my_rig.toml";

std::string ErrorOf(const Scenario& s) {
  try {
    BuildTest(s);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// The shipped example: a rig of the user's own, its limits taken from its table (one servo-valve
// of three: a third of Lehigh's 1.0 m/s; seed 002's 534 kN load cell), runs to completion.
TEST(LabTables, UserDefinedRigRuns) {
  auto s = LoadScenario(kMyRig, {"duration_s=3.0"});
  auto b = BuildTest(s);
  EXPECT_EQ(b.info.setup, "my_rig");
  EXPECT_EQ(b.info.actuator, "first_order_delay");
  EXPECT_EQ(b.info.compensation, "lehigh_inverse");
  ASSERT_NE(b.parts.lvdt, nullptr);
  EXPECT_NEAR(b.parts.failsafe.velocity_mps, 0.3333, 1e-12);
  EXPECT_NEAR(b.parts.failsafe.stroke_m, 0.292, 1e-12);
  EXPECT_NEAR(b.parts.failsafe.force_N, 281.25e3, 1e-6);  // min(534 kN load cell, 1.25 x 225 kN damper rating)
  auto r = RunScenario(s, RunOptions{});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.summary["stop"]["reason"], "completed");
  EXPECT_EQ(r.summary["setup"], "my_rig");
  EXPECT_GT(r.summary["peaks"]["damper_force_kN"].get<double>(), 1.0);
}

// A table holding the [lab.lehigh] values under another name gives the Lehigh run exactly:
// what a lab is comes from its table only.
TEST(LabTables, ACopyOfTheLehighTableRunsAsLehigh) {
  const std::vector<std::string> sets = {"excitation.source=synthetic", "duration_s=2.0", "control=passive_off"};
  auto lehigh = LoadScenario(kBenchmark, sets);
  ApplyOverride(lehigh.root, "setup=lehigh", "test");
  auto copy = LoadScenario(kBenchmark, sets);
  auto* lab = copy.root["lab"].as_table();
  ASSERT_NE(lab, nullptr);
  lab->insert("a_copy", *(*lab)["lehigh"].as_table());
  ApplyOverride(copy.root, "setup=a_copy", "test");
  auto a = RunScenario(lehigh, RunOptions{}).summary, b = RunScenario(copy, RunOptions{}).summary;
  EXPECT_EQ(b["setup"], "a_copy");
  for (const char* block : {"stop", "peaks", "tracking", "test", "failsafe"}) EXPECT_EQ(a[block], b[block]) << block;
}

// A setup with no table of its name is bad input naming the file, the key, the value and the
// setups the file has.
TEST(LabTables, SetupWithoutItsTableIsAnError) {
  auto s = LoadScenario(kBenchmark, {"setup=my_rig"});
  const std::string e = ErrorOf(s);
  for (const char* part : {"building_mr_benchmark.toml", "'setup'", "\"my_rig\"", "[lab.my_rig]", "sim, illinois, lehigh"})
    EXPECT_NE(e.find(part), std::string::npos) << part << " not in: " << e;
}

// Unknown keys, missing required keys and values out of range inside a lab table are errors
// naming the key, in the setup's table and in the other labs' tables.
TEST(LabTables, BadLabKeysAreErrors) {
  struct Case {
    std::vector<std::string> sets;
    std::string key;
  };
  for (const auto& c : std::vector<Case>{
           {{"setup=my_rig", "lab.my_rig.stroke_m=0.3"}, "lab.my_rig.stroke_m"},
           {{"setup=sim", "lab.my_rig.stroke_m=0.3"}, "lab.my_rig.stroke_m"},
           {{"setup=my_rig", "lab.my_rig.sensors.noise=1"}, "lab.my_rig.sensors.noise"},
           {{"setup=my_rig", "lab.my_rig.velocity_mm_s=-1"}, "lab.my_rig.velocity_mm_s"},
           {{"setup=my_rig", "lab.my_rig.actuator=servo_hydraulic"}, "lab.my_rig.servo_hydraulic.kp_per_m"},
           {{"setup=my_rig", "lab.my_rig.actuator=hexapod"}, "lab.my_rig.actuator"}}) {
    const std::string e = ErrorOf(LoadScenario(kMyRig, c.sets));
    EXPECT_NE(e.find("'" + c.key + "'"), std::string::npos) << c.key << " not in: " << e;
  }
  // A required key removed from the table in use.
  auto s = LoadScenario(kMyRig, {"duration_s=1.0"});
  s.root["lab"]["my_rig"].as_table()->erase("load_cell_kN");
  EXPECT_NE(ErrorOf(s).find("'lab.my_rig.load_cell_kN'"), std::string::npos) << ErrorOf(s);
}

}  // namespace build_test
}  // namespace rths::scenario
