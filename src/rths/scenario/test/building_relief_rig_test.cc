// The composition scenarios/building_relief_damper_rig.toml — the seed-002 building with the
// seed-000 relief-valve lag damper through the seed-000 rig, first-order inverse compensator and
// γ-ramp — against its direct-coupling run (setup = "sim", the same damper, the same γ blend):
// what the rig changes is the motion it imposes on the specimen, and the tolerance on the
// building's response comes from that motion's measured error (the rig's residual delay and gain
// at the building's first mode, below). And the γ-ramp's hand-over: γ = 0 throughout gives, bit
// for bit, the direct-coupling run whose specimen is the numerical damper.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <span>
#include <string>
#include <toml++/toml.h>
#include <vector>

#include "rths/analysis/delay.h"
#include "rths/analysis/spectrum.h"
#include "rths/analysis/tracking.h"
#include "rths/core/error.h"
#include "rths/scenario/build.h"
#include "rths/scenario/scenario.h"

namespace rths::scenario {
namespace {

const std::string kScenario = std::string(RTHS_SOURCE_DIR) + "/scenarios/building_relief_damper_rig.toml";
const std::string kData = std::string(RTHS_SOURCE_DIR) + "/data/compositions/building_relief_damper_rig.toml";
// The record's strong part and the building's peaks lie in its first 12 s (El Centro's PGA at
// 2.12 s); a shorter test than the scenario's full 53.74 s.
constexpr const char* kDuration = "duration_s=12.0";

std::span<const double> Ch(const hybrid::HybridTest& t, const char* name) {
  const auto& rec = t.recording();
  return rec.data(rec.Find(name));
}

double Peak(std::span<const double> v) {
  double m = 0;
  for (double e : v) m = std::max(m, std::abs(e));
  return m;
}

struct Ran {
  BuiltTest built;
  std::unique_ptr<hybrid::HybridTest> test;
};

Ran RunScenarioTest(const std::vector<std::string>& overrides) {
  Ran r;
  r.built = BuildTest(LoadScenario(kScenario, overrides));
  r.test = std::make_unique<hybrid::HybridTest>(std::move(r.built.parts));
  r.test->Run();
  return r;
}

// The scenario's scales and ramp are the derivation's (data/compositions/, written by
// scripts/compositions/building_relief_damper_scales.py), not numbers typed in twice.
TEST(BuildingReliefRig, ScenarioCarriesTheDerivedScalesAndRamp) {
  const auto data = toml::parse_file(kData);
  const auto scen = toml::parse_file(kScenario);
  for (const char* k : {"displacement_scale", "force_scale"})
    EXPECT_EQ(scen["interface"][k].value<double>(), data["interface"][k].value<double>()) << k;
  for (const char* k : {"start_s", "ramp_s"})
    EXPECT_EQ(scen["gamma"][k].value<double>(), data["gamma"][k].value<double>()) << k;
}

// The parts the scenario builds: the rig co-simulating the relief-valve damper, the first-order
// inverse from the identification on the loaded rig (its fit), the γ blend.
TEST(BuildingReliefRig, BuildsTheRigTheIdentifiedInverseAndTheGammaBlend) {
  const BuiltTest b = BuildTest(LoadScenario(kScenario, {kDuration}));
  EXPECT_EQ(b.info.actuator, "rig");
  EXPECT_EQ(b.info.compensation, "first_order_inverse");
  EXPECT_EQ(b.info.damper, "hydraulic_baseline");
  EXPECT_EQ(b.info.numerical_damper, "piecewise_linear_relief");
  EXPECT_TRUE(b.parts.specimen_in_actuator);
  ASSERT_NE(b.blend, nullptr);
  EXPECT_TRUE(b.info.identified);
  std::printf("identified G_n(s) = %.2f/(s + %.2f), R^2 = %.5f\n", b.info.compensator_gain_1_s,
              b.info.compensator_pole_1_s, b.info.identification_r_squared);
  EXPECT_GT(b.info.identification_r_squared, 0.99);
  // The direct-coupling run keeps the blend and the damper, without rig, compensator or sensors.
  const BuiltTest sim = BuildTest(LoadScenario(kScenario, {kDuration, "setup=sim"}));
  EXPECT_EQ(sim.parts.actuator, nullptr);
  EXPECT_NE(sim.blend, nullptr);
  EXPECT_EQ(sim.info.damper, "hydraulic_baseline");
}

// The composition against its direct-coupling run. The rig imposes on the specimen the target
// xd through H(iω) = X_m/X_d; measured in the run itself at the building's first mode f1 (the
// response is first-mode dominated: 16 % added damping ratio, data/compositions/) by single-bin
// DFTs of xm and xd over the γ = 1 part: the residual delay τ_res = −arg H/ω1 and the gain |H|.
// A motion error H − 1 of the specimen's motion changes the damper force by at most the same
// relative amount (the relief damper's force grows less than linearly with its speed above
// cracking), and the building's response by no more than the damper force's share in it:
//   |peak_rig − peak_sim| / peak_sim <= |H(iω1) − 1| = |(1 − |H|) + |H| (1 − e^{−iω1 τ_res})|,
// and likewise for the damper force. The residual delay's own part is ω1 |τ_res|, the rest the
// gain of the first-order inverse at f1 (the identified g/p is not 1). J1–J3 (seed 002) of the
// run are reported (J1 searches lags >= 0 only: a leading rig gives J1 = 0 at its bound).
// Measured (duration 12 s): τ_res = −0.86 ms (a lead: the hold's dt/2 and more), ω1|τ_res| =
// 0.59 %, |H| = 0.982, |H − 1| = 1.90 %; peak differences 0.14–0.48 %.
TEST(BuildingReliefRig, AgreesWithItsDirectCouplingRunWithinTheRigsMotionError) {
  Ran rig = RunScenarioTest({kDuration});
  Ran sim = RunScenarioTest({kDuration, "setup=sim"});
  ASSERT_EQ(rig.test->stop().reason, "completed");
  ASSERT_EQ(sim.test->stop().reason, "completed");
  const double dt = rig.test->parts().time.dt();
  const double f1 = toml::parse_file(kData)["derivation"]["f1_hz"].value_or(0.0);
  ASSERT_GT(f1, 0.0);
  const auto xd = Ch(*rig.test, "xd"), xm = Ch(*rig.test, "xm");
  const double ramp_end = rig.built.info.gamma_start_s + rig.built.info.gamma_ramp_s;
  const auto i0 = static_cast<std::size_t>(std::ceil(ramp_end / dt));
  const std::complex<double> h =
      analysis::DftBin(xm.subspan(i0), dt, f1) / analysis::DftBin(xd.subspan(i0), dt, f1);
  const double w1 = 2 * M_PI * f1, tau = -std::arg(h) / w1;
  const double tol = std::abs(h - 1.0);
  const auto lag = analysis::EstimateDelay(xd, xm, dt, -0.05, 0.05);
  const auto j = analysis::ComputeInterfaceTracking(xd, xm, dt);
  std::printf("rig at f1 = %.4f Hz: residual delay %.4f ms (w1 |tau| = %.4f %%), gain %.5f, |H - 1| = %.4f %%; "
              "cross-correlation lag %.4f ms\n",
              f1, tau * 1e3, 100 * w1 * std::abs(tau), std::abs(h), 100 * tol, lag.lag_s * 1e3);
  std::printf("J1 = %.2f ms (at bound: %d), J1_refined = %.3f ms, J2 = %.3f %%, J3 = %.3f %%\n", j.j1_ms,
              j.j1_at_bound, j.j1_refined_ms, j.j2_pct, j.j3_pct);
  std::printf("%-10s %12s %12s %10s\n", "peak", "rig", "sim", "rel diff");
  for (const char* name : {"drift1", "drift2", "drift3", "aabs1", "aabs2", "aabs3", "fd"}) {
    const double a = Peak(Ch(*rig.test, name)), b = Peak(Ch(*sim.test, name));
    const double rel = std::abs(a - b) / b;
    std::printf("%-10s %12.6g %12.6g %9.3f%%\n", name, a, b, 100 * rel);
    EXPECT_LE(rel, tol) << name << ": rig " << a << ", sim " << b;
  }
}

// Bad input in the new tables: errors naming the file, the key and the value.
TEST(BuildingReliefRig, BadKeysAreErrorsNamingTheKey) {
  auto message = [](const std::vector<std::string>& o, const std::function<void(Scenario&)>& edit = {}) {
    Scenario s = LoadScenario(kScenario, o);
    if (edit) edit(s);
    try {
      BuildTest(s);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({}, [](Scenario& s) { s.root.erase("numerical_damper"); }).find("numerical_damper"), std::string::npos);
  EXPECT_NE(message({}, [](Scenario& s) { s.root.erase("gamma"); }).find("gamma"), std::string::npos);
  EXPECT_NE(message({"lab.rig.gain_1_s=200"}).find("lab.rig.gain_1_s"), std::string::npos);
  EXPECT_NE(message({"lab.rig.rig.p_dbb=30"}).find("lab.rig.rig.p_dbb"), std::string::npos);
  EXPECT_NE(message({"lab.rig.identification.f1_hz=600"}).find("lab.rig.identification.f1_hz"), std::string::npos);
  EXPECT_NE(message({"gamma.ramp_s=-1"}).find("gamma.ramp_s"), std::string::npos);
  EXPECT_NE(message({"lab.rig.rig.valves=0"}).find("lab.rig.rig.valves"), std::string::npos);
}

// γ = 0 throughout (the ramp never starts): whatever the rig and the specimen do, the building
// sees exactly the parallel numerical damper — bit for bit the direct-coupling run whose specimen
// is that numerical damper with no blend.
TEST(BuildingReliefRig, GammaZeroGivesExactlyTheNumericalDamperRun) {
  Ran rig = RunScenarioTest({"duration_s=3.0", "gamma.start_s=1e6"});
  // The direct-coupling run with the numerical damper as the specimen and no blend.
  Scenario plain = LoadScenario(kScenario, {"duration_s=3.0", "setup=sim", "damper.model=\"piecewise_linear_relief\""});
  plain.root.erase("gamma");
  plain.root.erase("numerical_damper");
  BuiltTest pb = BuildTest(plain);
  ASSERT_EQ(pb.blend, nullptr);
  hybrid::HybridTest no_blend(std::move(pb.parts));
  no_blend.Run();
  ASSERT_EQ(rig.test->recording().size(), no_blend.recording().size());
  for (const char* ch : {"x1", "x2", "x3", "v1", "aabs1", "aabs3", "xd"}) {
    auto u = Ch(*rig.test, ch), v = Ch(no_blend, ch);
    for (std::size_t i = 0; i < u.size(); ++i) ASSERT_EQ(u[i], v[i]) << ch << " sample " << i;
  }
  // The rig did run: its measured force is not the numerical one.
  const auto fm = Ch(*rig.test, "fm"), fnum = Ch(*rig.test, "F_num");
  EXPECT_NE(fm[fm.size() / 2], fnum[fnum.size() / 2]);
}

}  // namespace
}  // namespace rths::scenario
