// BMM parameter files (scenario/damper_params.h) and the Fig. 9-calibrated set
// data/dampers/bmm_seed003_fig9.toml (identification/bmm_calibration.h).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "rths/core/error.h"
#include "rths/dampers/bmm_damper.h"
#include "rths/scenario/characterization.h"
#include "rths/scenario/damper_params.h"
#include "rths/scenario/scenario.h"

namespace rths::scenario {
namespace bmm_params_test {

const std::string kFig9 = std::string(RTHS_SOURCE_DIR) + "/data/dampers/bmm_seed003_fig9.toml";
const std::string kChar = std::string(RTHS_SOURCE_DIR) + "/scenarios/bmm_characterization.toml";

std::string Write(const std::string& name, const std::string& text) {
  auto p = std::filesystem::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p.string();
}

std::string ErrorOf(const std::string& path) {
  try {
    ReadBmmParams(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

void ExpectParts(const std::string& msg, std::initializer_list<std::string> parts) {
  EXPECT_FALSE(msg.empty());
  for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << msg << " lacks " << p;
}

// The committed calibrated set: only the τ1 cubic differs from the documented one, by the
// recorded common scale.
TEST(BmmParams, CalibratedFileLoadsAndDiffersOnlyInTheYieldStressScale) {
  std::optional<BmmCalibrationRecord> cal;
  const dampers::BmmParams p = ReadBmmParams(kFig9, &cal);
  const dampers::BmmParams doc = dampers::Seed003BmmParams();
  ASSERT_TRUE(cal.has_value());
  const double s = cal->yield_stress_scale;
  std::printf("calibrated tau1 scale %.6f: tau1(0.4 A) = %.0f Pa, tau1(1 A) = %.0f Pa; recorded steady force %.3f N\n",
              s, p.YieldStressAt(0.4), p.YieldStressAt(1.0), cal->steady_force_N);
  EXPECT_GT(s, 1.0);
  for (std::size_t k = 0; k < 4; ++k)
    EXPECT_NEAR(p.yield_stress_cubic[k], s * doc.yield_stress_cubic[k], 1e-12 * std::abs(s * doc.yield_stress_cubic[k]));
  EXPECT_EQ(p.friction_force, doc.friction_force);
  EXPECT_EQ(p.correction_force, doc.correction_force);
  EXPECT_EQ(p.maxwell_stiffness, doc.maxwell_stiffness);
  EXPECT_EQ(p.viscosity, doc.viscosity);
  EXPECT_EQ(p.delta, doc.delta);
  EXPECT_EQ(p.alpha, doc.alpha);
  EXPECT_EQ(p.effective_length, doc.effective_length);
  EXPECT_EQ(p.viscosity_activation_K, doc.viscosity_activation_K);
  EXPECT_EQ(p.yield_stress_temp_coeff, doc.yield_stress_temp_coeff);
  EXPECT_EQ(p.viscosity_law, doc.viscosity_law);
  EXPECT_EQ(p.carrier_kv1_mm2_s, doc.carrier_kv1_mm2_s);
  EXPECT_EQ(p.carrier_kv2_mm2_s, doc.carrier_kv2_mm2_s);
  EXPECT_EQ(p.carrier_kv1_C, doc.carrier_kv1_C);
  EXPECT_EQ(p.carrier_kv2_C, doc.carrier_kv2_C);
  EXPECT_EQ(cal->target_steady_force_N, 500.0);
}

// The bmm_characterization scenario picks either set; the calibrated one gives the seed's 500 N
// (by construction: the scenario's own steady-force computation, a different code path from the
// calibration program's) and the documented one stays at its 63.4 N.
TEST(BmmParams, CharacterizationScenarioPicksEitherSet) {
  auto doc = RunCharacterization(LoadScenario(kChar), RunOptions{});
  auto cal = RunCharacterization(LoadScenario(kChar, {"damper.parameters=\"../data/dampers/bmm_seed003_fig9.toml\""}),
                                 RunOptions{});
  const double fd = doc.summary["damper"]["steady_force_N"].get<double>();
  const double fc = cal.summary["damper"]["steady_force_N"].get<double>();
  std::printf("0.4 A, 0.01 m/s: documented %.1f N, calibrated %.1f N (outward %.1f N)\n", fd, fc,
              cal.summary["damper"]["steady_force_up_N"].get<double>());
  EXPECT_EQ(doc.summary["damper"]["parameters"], "seed003_documented");
  EXPECT_EQ(cal.summary["damper"]["parameters"], "../data/dampers/bmm_seed003_fig9.toml");
  EXPECT_NEAR(fd, 63.4, 0.5);
  EXPECT_NEAR(fc, 500.0, 0.5);
}

// Seed 003 Fig. 6 with the calibrated set: 1 Hz, 10 mm sine, 0 to 1 A by 0.1 A; the peak and the
// mean |F| rise with current, and the integration stays converged.
TEST(BmmParams, CalibratedDamperIsMonotoneInCurrentAt1Hz10mm) {
  const dampers::BmmParams p = ReadBmmParams(kFig9);
  const double w = 2 * std::numbers::pi, X = 0.010, h = 1e-3;
  double last_peak = 0, last_mean = 0;
  for (int k = 0; k <= 10; ++k) {
    dampers::BmmDamper d(p);
    d.Reset();
    Motion m{0.0, X * w, 0.0};
    double peak = 0, mean = 0;
    int n = 0;
    for (int j = 1; j <= 2000; ++j) {
      const double t = j * h;
      const Motion next{X * std::sin(w * t), X * w * std::cos(w * t), 0.0};
      d.Advance(h, m, next, 0.1 * k);
      m = next;
      if (j > 1000) {
        peak = std::max(peak, std::abs(d.force()));
        mean += std::abs(d.force());
        ++n;
      }
    }
    mean /= n;
    std::printf("calibrated, 1 Hz 10 mm, %.1f A: peak %.1f N, mean |F| %.1f N\n", 0.1 * k, peak, mean);
    EXPECT_GT(peak, last_peak) << 0.1 * k << " A";
    EXPECT_GT(mean, last_mean) << 0.1 * k << " A";
    EXPECT_TRUE(d.healthy());
    EXPECT_EQ(d.newton_failures(), 0);
    last_peak = peak;
    last_mean = mean;
  }
}

// Exact steady force at constant piston velocity v (Eq. (9)–(13) with Q̇ = v̇ = 0): no time stepping.
double ExactSteadyForce(const dampers::BmmParams& p, double current, double v) {
  dampers::BmmDamper d(p);
  const dampers::BmmFluid f = d.FluidAt(current);
  const double aa = p.piston_area - p.rod_area, q = aa * v, w = p.gap_area / p.gap;
  const double n = 6.0 * f.mu1 * std::abs(q) / (w * p.gap * p.gap);
  const double dp = 2.0 * dampers::BiplasticWallStress(f, n) * p.effective_length / p.gap;
  return aa * dp * std::tanh(p.tanh_gain * q) + p.friction_force * std::tanh(p.friction_gain * v) + p.correction_force;
}

// Issue 4 item 3 with the calibrated set (yield-dominated): colder is stronger, and the scenario's
// steady force at 45, 31, 20 °C follows the exact steady solution of the temperature laws
// (Arrhenius μ1, linear τ1; representative coefficients, not tuned).
TEST(BmmParams, CalibratedDamperIsStrongerWhenColdAsTheTemperatureLawsGive) {
  const dampers::BmmParams p = ReadBmmParams(kFig9);
  double f45 = 0, last = 0;
  for (double t : {45.0, 31.0, 20.0}) {
    auto r = RunCharacterization(LoadScenario(kChar, {"damper.parameters=\"../data/dampers/bmm_seed003_fig9.toml\"",
                                                      "motion.velocity_m_s=0.05", fmt::format("motion.temperature_C={}", t)}),
                                 RunOptions{});
    const double f = r.summary["damper"]["steady_force_N"].get<double>();
    dampers::BmmParams pt = p;
    pt.temperature_C = t;
    const double exact = 0.5 * (ExactSteadyForce(pt, 0.4, 0.05) - ExactSteadyForce(pt, 0.4, -0.05));
    if (t == 45.0) f45 = f;
    std::printf("calibrated, 0.4 A, 0.05 m/s, %.0f C: %.1f N (exact %.1f N), ratio to 45 C %.3f\n", t, f, exact,
                f / f45);
    EXPECT_NEAR(f, exact, 5e-3 * exact);
    EXPECT_GT(f, last);
    last = f;
  }
}

// Issue 12 item 4, backward compatibility: a parameter file from before the ASTM D341 law (E/R
// given, no viscosity_law) keeps its Arrhenius law; a file naming no temperature law gets the
// ASTM D341 default; the law's name is checked.
TEST(BmmParams, OldFilesKeepTheirTemperatureLaw) {
  const std::string head = "model = \"bmm\"\n[parameters]\n";
  const auto old_file = ReadBmmParams(Write("bmm_old_law.toml", head + "viscosity_activation_K = 2585\n"
                                                                         "yield_stress_temp_coeff = 0.004\n"));
  EXPECT_EQ(old_file.viscosity_law, dampers::ViscosityLaw::kArrhenius);
  EXPECT_EQ(old_file.yield_stress_temp_coeff, 0.004);
  const auto plain = ReadBmmParams(Write("bmm_no_law.toml", head + "friction_force = 98.5\n"));
  EXPECT_EQ(plain.viscosity_law, dampers::ViscosityLaw::kAstmD341);
  EXPECT_EQ(plain.yield_stress_temp_coeff, 0.0);
  const auto named = ReadBmmParams(Write("bmm_named_law.toml", head + "viscosity_law = \"astm_d341\"\n"
                                                                       "viscosity_activation_K = 3000\n"));
  EXPECT_EQ(named.viscosity_law, dampers::ViscosityLaw::kAstmD341);
  const auto bad = Write("bmm_bad_law.toml", head + "viscosity_law = \"vogel\"\n");
  ExpectParts(ErrorOf(bad), {bad, "parameters.viscosity_law", "vogel", "astm_d341"});
  const auto thick = Write("bmm_bad_carrier.toml", head + "carrier_kv2_mm2_s = 25\n");
  ExpectParts(ErrorOf(thick), {thick, "parameters.carrier_kv2_mm2_s", "25"});
  // The old law at 20 °C: μ1 ×2.25 and τ1 ×1.1 (exp(2585 (1/293.15 − 1/318.15)), 1 + 0.004·25).
  EXPECT_NEAR(old_file.ViscosityFactor(20.0), std::exp(2585.0 * (1 / 293.15 - 1 / 318.15)), 1e-12);
  EXPECT_NEAR(old_file.YieldStressFactor(20.0), 1.1, 1e-12);
}

// Issue 12 item 4: the committed rail specimen gives at 45 °C exactly the force it gave under the
// pre-issue-12 law (so the look-up table and the TF-BPNN built from it at 45 °C stay valid).
TEST(BmmParams, CalibratedFileAt45CIsUnchangedByTheNewLaw) {
  dampers::BmmParams now = ReadBmmParams(kFig9);
  dampers::BmmParams before = now;
  before.viscosity_law = dampers::ViscosityLaw::kArrhenius;
  before.viscosity_activation_K = 2585.0;
  before.yield_stress_temp_coeff = 0.004;
  now.temperature_C = before.temperature_C = 45.0;
  for (double v : {0.01, 0.05}) {
    EXPECT_EQ(ExactSteadyForce(now, 0.4, v), ExactSteadyForce(before, 0.4, v)) << v;
  }
  auto r = RunCharacterization(LoadScenario(kChar, {"damper.parameters=\"../data/dampers/bmm_seed003_fig9.toml\""}),
                               RunOptions{});
  EXPECT_NEAR(r.summary["damper"]["steady_force_N"].get<double>(), 500.0, 0.5);
}

TEST(BmmParams, WriteReadRoundTripsExactly) {
  dampers::BmmParams p = dampers::Seed003BmmParams();
  p.yield_stress_cubic = {1.0 / 3.0, -2.0 / 7.0, 5281.123456789, -3000.5};
  p.friction_force = 101.0 / 3.0;
  p.substeps = 3;
  BmmCalibrationRecord rec;
  rec.method = "test";
  rec.yield_stress_scale = 2.5;
  const std::string f = (std::filesystem::temp_directory_path() / "bmm_roundtrip.toml").string();
  WriteBmmParams(f, p, "round trip \"quoted\"", rec);
  std::optional<BmmCalibrationRecord> back_rec;
  const dampers::BmmParams q = ReadBmmParams(f, &back_rec);
  EXPECT_EQ(q.yield_stress_cubic, p.yield_stress_cubic);
  EXPECT_EQ(q.friction_force, p.friction_force);
  EXPECT_EQ(q.substeps, 3);
  EXPECT_EQ(q.viscosity_law, p.viscosity_law);
  EXPECT_EQ(q.carrier_kv2_mm2_s, p.carrier_kv2_mm2_s);
  dampers::BmmParams arr = p;
  arr.viscosity_law = dampers::ViscosityLaw::kArrhenius;
  WriteBmmParams(f, arr, "arrhenius", std::nullopt);
  EXPECT_EQ(ReadBmmParams(f).viscosity_law, dampers::ViscosityLaw::kArrhenius);
  WriteBmmParams(f, p, "round trip \"quoted\"", rec);
  ASSERT_TRUE(back_rec.has_value());
  EXPECT_EQ(back_rec->yield_stress_scale, 2.5);
}

TEST(BmmParams, BadFilesNameTheFileTheKeyAndTheValue) {
  const std::string head = "model = \"bmm\"\n[parameters]\n";
  auto f1 = Write("bmm_bad_delta.toml", head + "delta = 1.5\n");
  ExpectParts(ErrorOf(f1), {f1, "parameters.delta", "1.5"});
  auto f2 = Write("bmm_bad_key.toml", head + "deltta = 0.1\n");
  ExpectParts(ErrorOf(f2), {f2, "parameters.deltta"});
  auto f3 = Write("bmm_bad_type.toml", head + "friction_force = \"lots\"\n");
  ExpectParts(ErrorOf(f3), {f3, "parameters.friction_force", "number"});
  auto f4 = Write("bmm_bad_cubic.toml", head + "yield_stress_cubic = [1, 2, 3]\n");
  ExpectParts(ErrorOf(f4), {f4, "parameters.yield_stress_cubic", "4"});
  auto f5 = Write("bmm_neg_cubic.toml", head + "yield_stress_cubic = [0, -1000, 0, 0]\n");
  ExpectParts(ErrorOf(f5), {f5, "parameters.yield_stress_cubic", "negative"});
  auto f6 = Write("bmm_bad_model.toml", "model = \"mr_tanh\"\n[parameters]\n");
  ExpectParts(ErrorOf(f6), {f6, "model", "mr_tanh", "bmm"});
  auto f7 = Write("bmm_no_table.toml", "model = \"bmm\"\n");
  ExpectParts(ErrorOf(f7), {f7, "parameters", "required"});
  auto f8 = Write("bmm_rod.toml", head + "rod_area = 0.01\n");
  ExpectParts(ErrorOf(f8), {f8, "parameters.rod_area", "0.01", "piston_area"});
  auto f9 = Write("bmm_cal.toml", head + "[calibration]\nyield_stress_scale = -1\n");
  ExpectParts(ErrorOf(f9), {f9, "calibration.yield_stress_scale", "-1"});
  ExpectParts(ErrorOf("/nonexistent/bmm.toml"), {"/nonexistent/bmm.toml", "not found"});
  // From a scenario: the damper.parameters key and the file it looked for.
  try {
    RunCharacterization(LoadScenario(kChar, {"damper.parameters=\"missing_bmm.toml\""}), RunOptions{});
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    ExpectParts(e.what(), {"damper.parameters", "missing_bmm.toml", "not found", "seed003_documented"});
  }
}

}  // namespace bmm_params_test
}  // namespace rths::scenario
