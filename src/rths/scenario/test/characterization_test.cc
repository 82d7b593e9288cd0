#include "rths/scenario/characterization.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "rths/core/error.h"
#include "rths/dampers/bmm_damper.h"
#include "rths/runtime/parameters.h"
#include "rths/runtime/telemetry.h"
#include "rths/scenario/run.h"
#include "rths/scenario/scenario.h"
#include "rths/scenario/test/live_view_stub.h"

namespace rths::scenario {
namespace characterization_test {

std::string Write(const std::string& name, const std::string& text) {
  auto p = std::filesystem::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p.string();
}

// A linear viscous damper under a sine dissipates exactly π c ω X² per cycle; its equivalent
// damping is c.
TEST(Characterization, LinearViscousEnergyPerCycleIsPiCOmegaXSquared) {
  auto f = Write("char_lin.toml",
                 "kind = \"characterization\"\nrate_hz = 2000\n[motion]\nfrequency_hz = 3.5\n"
                 "velocity_amplitude_mm_s = 450\ncycles = 3\nramp_cycles = 1\n"
                 "[damper]\nmodel = \"linear_viscous\"\nc_N_s_per_m = 3.0e4\n");
  auto r = RunCharacterization(LoadScenario(f), RunOptions{});
  ASSERT_EQ(r.summary["stop"]["reason"], "completed");
  const double w = 2 * M_PI * 3.5, X = 0.45 / w;
  EXPECT_NEAR(r.summary["energy_per_cycle_J"].get<double>(), M_PI * 3.0e4 * w * X * X, 1e-4 * M_PI * 3.0e4 * w * X * X);
  EXPECT_NEAR(r.summary["equivalent_damping_N_s_per_m"].get<double>(), 3.0e4, 3.0);
  EXPECT_NEAR(r.summary["peaks"]["damper_force_kN"].get<double>(), 3.0e4 * 0.45 / 1e3, 1e-3);
}

// The seed 000 identification test at 450 mm/s on the baseline hydraulic lag damper: the peak
// force lies near the representative design point (about 15 kN at 350 mm/s, relief valves open
// above ~27.5 mm/s, so ~16.4 kN at 450 mm/s quasi-statically) and the loop dissipates energy.
TEST(Characterization, BaselineHydraulicDamperAt450MmPerS) {
  auto r = RunCharacterization(
      LoadScenario(std::string(RTHS_SOURCE_DIR) + "/scenarios/lag_damper_id_3p5hz_450mm_s.toml"), RunOptions{});
  ASSERT_EQ(r.summary["stop"]["reason"], "completed");
  EXPECT_NEAR(r.summary["peaks"]["damper_force_kN"].get<double>(), 16.4, 2.0);
  EXPECT_GT(r.summary["energy_per_cycle_J"].get<double>(), 0.0);
}

TEST(Characterization, MotionNeedsExactlyOneAmplitude) {
  auto f = Write("char_bad.toml",
                 "kind = \"characterization\"\n[motion]\nfrequency_hz = 3.5\namplitude_mm = 1\n"
                 "velocity_amplitude_mm_s = 450\n[damper]\nmodel = \"linear_viscous\"\n");
  EXPECT_THROW(RunCharacterization(LoadScenario(f), RunOptions{}), ConfigError);
}


// Triangular, in m: a linear viscous damper at constant speed v gives exactly c v on
// every constant-velocity sample, in both directions.
TEST(Characterization, TriangularSteadyForceOfLinearViscousIsCV) {
  auto f = Write("char_tri.toml",
                 "kind = \"characterization\"\n[motion]\ntype = \"triangular\"\namplitude_m = 0.01\n"
                 "velocity_m_s = 0.02\ncurrent_A = 0\ncycles = 2\n[damper]\nmodel = \"linear_viscous\"\n"
                 "c_N_s_per_m = 5000\n");
  auto r = RunCharacterization(LoadScenario(f), RunOptions{});
  ASSERT_EQ(r.summary["stop"]["reason"], "completed");
  EXPECT_NEAR(r.summary["damper"]["steady_force_N"].get<double>(), 100.0, 1e-9);
  EXPECT_NEAR(r.summary["damper"]["steady_force_up_N"].get<double>(), 100.0, 1e-9);
  EXPECT_NEAR(r.summary["damper"]["steady_force_down_N"].get<double>(), 100.0, 1e-9);
  EXPECT_NEAR(r.summary["peaks"]["damper_force_N"].get<double>(), 100.0, 1e-9);
  // Period 4X/v = 2 s, 2 cycles; half of each constant-velocity segment: 2 s of samples.
  EXPECT_NEAR(r.summary["damper"]["steady_samples"].get<double>(), 2000.0, 3.0);
  EXPECT_NEAR(r.summary["motion"]["frequency_hz"].get<double>(), 0.5, 1e-12);
}

// Sine, in m: mean |c v| over |v| >= 0.9 V is c V sin(θ0)/θ0, θ0 = acos(0.9).
TEST(Characterization, SineSteadyForceOfLinearViscous) {
  auto f = Write("char_sine.toml",
                 "kind = \"characterization\"\nrate_hz = 2000\n[motion]\ntype = \"sine\"\namplitude_m = 0.01\n"
                 "frequency_hz = 1.0\ncycles = 4\nramp_cycles = 0\n[damper]\nmodel = \"linear_viscous\"\nc_N_s_per_m = 5000\n");
  auto r = RunCharacterization(LoadScenario(f), RunOptions{});
  const double cv = 5000 * 0.01 * 2 * M_PI, t0 = std::acos(0.9);
  EXPECT_NEAR(r.summary["damper"]["steady_force_N"].get<double>(), cv * std::sin(t0) / t0, 2e-3 * cv);
  EXPECT_NEAR(r.summary["peaks"]["damper_force_N"].get<double>(), cv, 1e-3 * cv);
  EXPECT_NEAR(r.summary["equivalent_damping_N_s_per_m"].get<double>(), 5000.0, 5.0);
}

// scenarios/bmm_characterization.toml (seed 003 Fig. 9 conditions): the steady force is the
// exact steady BMM force at 0.01 m/s, F_c adding on the way out and subtracting on the way back.
TEST(Characterization, BmmScenarioSteadyForce) {
  auto r = RunCharacterization(LoadScenario(std::string(RTHS_SOURCE_DIR) + "/scenarios/bmm_characterization.toml"),
                               RunOptions{});
  ASSERT_EQ(r.summary["stop"]["reason"], "completed");
  const auto p = dampers::Seed003BmmParams();
  const dampers::BmmDamper d(p);
  const auto fl = d.FluidAt(0.4);
  const double aa = p.piston_area - p.rod_area, q = aa * 0.01;
  const double tau = dampers::BiplasticWallStress(fl, 6 * fl.mu1 * q / (p.gap_area * p.gap));
  const double fb = aa * 2 * tau * p.effective_length / p.gap * std::tanh(p.tanh_gain * q) +
                    p.friction_force * std::tanh(p.friction_gain * 0.01);
  const auto& dm = r.summary["damper"];
  EXPECT_NEAR(dm["steady_force_N"].get<double>(), fb, 0.005 * fb);
  EXPECT_NEAR(dm["steady_force_up_N"].get<double>(), fb + p.correction_force, 0.005 * fb);
  EXPECT_NEAR(dm["steady_force_down_N"].get<double>(), fb - p.correction_force, 0.005 * fb);
  EXPECT_EQ(dm["temperature_C"].get<double>(), 45.0);
  std::printf("bmm_characterization: steady |F| %.1f N (v > 0: %.1f N); seed 003 Fig. 9: ~500 N\n",
              dm["steady_force_N"].get<double>(), dm["steady_force_up_N"].get<double>());
}

// Issue 4 item 3 through the scenario: colder, more force (20 > 31 > 45 °C).
TEST(Characterization, BmmTemperatureOrdersTheSteadyForce) {
  double last = 0.0;
  for (const char* t : {"temperature_C=45", "temperature_C=31", "temperature_C=20"}) {
    auto r = RunCharacterization(
        LoadScenario(std::string(RTHS_SOURCE_DIR) + "/scenarios/bmm_characterization.toml", {std::string("motion.") + t, "motion.cycles=1"}), RunOptions{});
    const double f = r.summary["damper"]["steady_force_N"].get<double>();
    EXPECT_GT(f, last) << t;
    last = f;
  }
}

// Triangular, in mm (frequency and amplitude): a linear viscous damper at the constant speed
// v = 4 X f draws the constant power c v², so a period dissipates c v² / f = 16 c X² f.
TEST(Characterization, TriangularInMmDissipatesCVSquaredPerPeriod) {
  auto f = Write("char_tri_mm.toml",
                 "kind = \"characterization\"\n[motion]\ntype = \"triangular\"\nfrequency_hz = 2\namplitude_mm = 5\n"
                 "cycles = 2\n[damper]\nmodel = \"linear_viscous\"\nc_N_s_per_m = 4000\n");
  auto r = RunCharacterization(LoadScenario(f), RunOptions{});
  ASSERT_EQ(r.summary["stop"]["reason"], "completed");
  const double exact = 16 * 4000 * 0.005 * 0.005 * 2;
  EXPECT_NEAR(r.summary["energy_per_cycle_J"].get<double>(), exact, 1e-9 * exact);
  EXPECT_EQ(r.summary["motion"]["type"], "triangular");
  EXPECT_NEAR(r.summary["motion"]["velocity_amplitude_mm_s"].get<double>(), 40.0, 1e-12);
  EXPECT_FALSE(r.summary.contains("equivalent_damping_N_s_per_m"));
  EXPECT_NE(FormatCharacterizationSummary(r.summary).find("2 Hz triangular, 40.0 mm/s constant speed"), std::string::npos)
      << FormatCharacterizationSummary(r.summary);
}

// The message of the ConfigError that running the scenario file raises ("" when it runs).
std::string RunError(const std::string& file) {
  try {
    RunCharacterization(LoadScenario(file), RunOptions{});
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// Every motion key is in the [motion] table; errors name the key with its table.
TEST(Characterization, MotionTableErrorsNameTheKey) {
  auto expect_error = [](const std::string& body, const char* key) {
    const std::string m = RunError(Write(
        "char_err.toml", "kind = \"characterization\"\n[motion]\namplitude_m = 0.01\n" + body));
    ASSERT_FALSE(m.empty()) << "no error for " << body;
    EXPECT_NE(m.find(key), std::string::npos) << m;
  };
  expect_error("type = \"square\"\nvelocity_m_s = 0.01\n[damper]\nmodel = \"bmm\"\n", "'motion.type'");
  expect_error("type = \"triangular\"\nvelocity_m_s = 0.01\nfrequency_hz = 1\n[damper]\nmodel = \"bmm\"\n",
               "exactly two of frequency_hz");
  expect_error("type = \"sine\"\n[damper]\nmodel = \"bmm\"\n", "'motion.frequency_hz'");
  expect_error("velocity_amplitude_mm_s = 10\n[damper]\nmodel = \"bmm\"\n", "not both");
  expect_error("amplitude_mm = 10\nfrequency_hz = 1\n[damper]\nmodel = \"bmm\"\n", "give it once");
  expect_error("type = \"triangular\"\nvelocity_m_s = 0.01\nramp_cycles = 1\n[damper]\nmodel = \"bmm\"\n",
               "'motion.ramp_cycles'");
  expect_error("velocity_m_s = 0.01\ncurrent_A = 1\ncommand = 1\n[damper]\nmodel = \"bmm\"\n", "'motion.command'");
  expect_error("type = \"triangular\"\nvelocity_m_s = 0.01\ntemperature_C = 20\n[damper]\nmodel = \"linear_viscous\"\n",
               "motion.temperature_C");
  expect_error("type = \"triangular\"\nvelocity_m_s = 0.01\ntemperature_C = 20\n[damper]\nmodel = \"bmm\"\n"
               "temperature_C = 30\n", "motion.temperature_C");
  expect_error("type = \"triangular\"\nvelocity_m_s = 0.01\n[damper]\nmodel = \"bmm\"\ntemperature_C = 900\n",
               "damper.temperature_C");
  expect_error("type = \"triangular\"\nvelocity_m_s = 0.01\nstroke = 3\n[damper]\nmodel = \"bmm\"\n", "motion.stroke");
}

// The former top-level layout is refused, naming the file and the key and saying how to write
// it as a [motion] table; so is a top-level motion key set on the command line.
TEST(Characterization, TopLevelMotionKeysAreRefusedWithTheTableForm) {
  auto f = Write("char_flat.toml",
                 "kind = \"characterization\"\nmotion = \"triangular\"\namplitude_m = 0.01\nvelocity_m_s = 0.01\n"
                 "[damper]\nmodel = \"bmm\"\n");
  const std::string m = RunError(f);
  EXPECT_FALSE(m.empty()) << "the top-level layout ran";
  EXPECT_NE(m.find("char_flat.toml"), std::string::npos) << m;
  EXPECT_NE(m.find("key 'motion' = \"triangular\""), std::string::npos) << m;
  EXPECT_NE(m.find("[motion] then type = \"triangular\""), std::string::npos) << m;
  auto g = Write("char_flat_key.toml",
                 "kind = \"characterization\"\ncurrent_A = 0.4\n[motion]\namplitude_m = 0.01\nfrequency_hz = 1\n"
                 "[damper]\nmodel = \"bmm\"\n");
  const std::string mg = RunError(g);
  EXPECT_FALSE(mg.empty()) << "a top-level current_A ran";
  EXPECT_NE(mg.find("char_flat_key.toml"), std::string::npos) << mg;
  EXPECT_NE(mg.find("key 'current_A'"), std::string::npos) << mg;
  EXPECT_NE(mg.find("motion.current_A ([motion] then current_A = 0.4"), std::string::npos) << mg;
  EXPECT_THROW(RunCharacterization(LoadScenario(std::string(RTHS_SOURCE_DIR) + "/scenarios/bmm_characterization.toml",
                                                {"current_A=0.8"}),
                                   RunOptions{}),
               ConfigError);
}

// The one loop's modes: realtime gives exactly the virtual recording (the loop never reads the
// clock).
TEST(Characterization, RealtimeGivesExactlyTheVirtualRecording) {
  const auto s = LoadScenario(std::string(RTHS_SOURCE_DIR) + "/scenarios/bmm_sine_1hz_10mm.toml",
                              {"motion.frequency_hz=4", "motion.cycles=1"});
  std::vector<std::vector<double>> virt, rt;
  auto keep = [](std::vector<std::vector<double>>& out) {
    return [&out](const Recording& rec, const runtime::SignalFileInfo&) {
      for (std::size_t c = 0; c < rec.channel_count(); ++c) {
        const auto d = rec.data(static_cast<int>(c));
        out.emplace_back(d.begin(), d.end());
      }
    };
  };
  RunOptions o;
  o.write_signals = false;
  o.recording = keep(virt);
  const RunResult a = RunScenario(s, o);
  o.mode = "realtime";
  o.abort_after_overruns = 0;  // a VM stall must not stop the comparison
  o.recording = keep(rt);
  const RunResult b = RunScenario(s, o);
  ASSERT_EQ(a.summary["stop"]["reason"], "completed");
  ASSERT_EQ(b.summary["stop"]["reason"], "completed");
  EXPECT_EQ(b.summary["mode"], "realtime");
  ASSERT_EQ(virt.size(), rt.size());
  for (std::size_t c = 0; c < virt.size(); ++c) EXPECT_EQ(virt[c], rt[c]) << "channel " << c;
  EXPECT_EQ(a.summary["energy_per_cycle_J"], b.summary["energy_per_cycle_J"]);
}

using test_support::View;  // scenario/test/live_view_stub.h

// The dashboard's `current_scale` multiplies the held command from the next step on; its
// operator stop ends the test.
TEST(Characterization, LiveCurrentScaleAndOperatorStop) {
  const auto s = LoadScenario(std::string(RTHS_SOURCE_DIR) + "/scenarios/bmm_sine_1hz_10mm.toml");
  View view;
  RunOptions o;
  o.live = &view;
  o.write_signals = false;
  const long steps = 3000;
  long set_after = -1;
  o.progress = [&](double f) {
    if (set_after < 0 && f >= 0.3) {
      set_after = std::lround(f * steps);
      ASSERT_EQ(view.params->Set("current_scale", 0.5), "");
    }
    if (f >= 0.6) view.stop();
  };
  std::vector<double> i_cmd;
  o.recording = [&](const Recording& rec, const runtime::SignalFileInfo&) {
    const auto d = rec.data(rec.Find("i_cmd"));
    i_cmd.assign(d.begin(), d.end());
  };
  const RunResult r = RunScenario(s, o);
  ASSERT_GT(set_after, 0);
  EXPECT_EQ(r.summary["stop"]["reason"], "operator");
  EXPECT_TRUE(view.ended);
  EXPECT_GT(view.rows_seen, 0u);
  for (long k = 0; k <= set_after; ++k) ASSERT_EQ(i_cmd[k], 0.4) << k;
  for (std::size_t k = set_after + 2; k < i_cmd.size(); ++k) ASSERT_EQ(i_cmd[k], 0.2) << k;
  EXPECT_EQ(r.summary["live_parameters"]["current_scale"]["final"], 0.5);
}

}  // namespace characterization_test
}  // namespace rths::scenario
