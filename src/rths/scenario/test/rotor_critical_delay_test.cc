// Seed 000 Sec. 4 and Fig. 13–14 with the EH101-class blade computed from its structure: the
// RTDS test of scenarios/rotor_lag_damper_rtds.toml with a pure added command delay
// (compensation.extra_delay_ms) of 1.5 × the predicted critical delay τc stops on a failsafe
// (exit 3) with the interface error oscillating near the predicted crossing frequency; with
// 0.5 × τc it completes.
//
// The prediction (`rths stability`) linearizes the damper in its valves-closed regime, slope c1,
// where lag 3 limits. The test runs that system: a linear viscous specimen of slope c1 (and the
// same numerical damper for the γ-compensator), the blade without rotor forcing (the sensor noise
// seeds the motion, so the damper stays at small velocities as the c1 regime assumes), and the
// first-order transfer system of seed 000 Eq. (17), which the identified inverse compensates
// exactly, so that the loop's delay is the added delay. On the emulated Instron rig the inverse
// leaves a residual delay at the ~31 Hz crossing that is not in the prediction
// (docs/validation.md).
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "rths/scenario/rotor_stability.h"
#include "rths/scenario/run.h"
#include "rths/scenario/scenario.h"

namespace rths::scenario {
namespace rotor_critical_delay_test {

namespace fs = std::filesystem;
const fs::path kSource = RTHS_SOURCE_DIR;

// The shipped blade with its rotor forcing set to zero.
fs::path UnforcedBlade() {
  toml::table t = toml::parse_file((kSource / "data/rotor/blade_eh101_class.toml").string());
  toml::table& rf = *t["rotor_forcing"].as_table();
  for (const char* key : {"cos", "sin"})
    for (auto& row : *rf[key].as_array()) {
      toml::array& r = *row.as_array();
      const std::size_t n = r.size();
      r.clear();
      for (std::size_t k = 0; k < n; ++k) r.push_back(0.0);
    }
  const fs::path dir = fs::temp_directory_path() / "rths_rotor_critical_delay_test";
  fs::create_directories(dir);
  const fs::path out = dir / "blade_eh101_class_unforced.toml";
  std::ofstream(out) << t;
  return out;
}

TEST(RotorCriticalDelay, AddedDelayAboveThePredictionTripsAndBelowItCompletes) {
  const fs::path file = kSource / "scenarios/rotor_lag_damper_rtds.toml";
  const fs::path blade = UnforcedBlade();
  // The damper's c1 from the shipped scenario's prediction (hydraulic damper, valves closed).
  const RotorStabilityPrediction shipped =
      PredictRotorStability(LoadScenario(file.string(), {}), false);
  const double c1 = shipped.slopes.c1;
  const std::vector<std::string> base = {"blade.file=\"" + blade.string() + "\"",
                                         "damper.model=\"linear_viscous\"",
                                         "damper.c_N_s_per_m=" + std::to_string(c1),
                                         "numerical_damper.model=\"linear_viscous\"",
                                         "numerical_damper.c_N_s_per_m=" + std::to_string(c1),
                                         "actuator.model=\"first_order_delay\"",
                                         "identification.duration_s=20",
                                         "duration_s=14"};
  const RotorStabilityPrediction pred =
      PredictRotorStability(LoadScenario(file.string(), base), false);
  const double tau_c = pred.critical_delay_s;
  const double f_c = pred.crossing_frequency_rad_s / (2 * std::numbers::pi);
  ASSERT_TRUE(std::isfinite(tau_c));
  // The linear specimen at c1 is the system of the shipped prediction.
  EXPECT_NEAR(tau_c, shipped.critical_delay_s, 1e-6);
  EXPECT_EQ(pred.limiting_slope, "c1");
  // 1.5 τc is resolved at the 1 kHz loop rate (the delay line rounds to whole steps).
  ASSERT_GT(1.5 * tau_c, 5e-3);
  std::printf("predicted: tau_c %.3f ms, crossing %.2f Hz, mode %d\n", tau_c * 1e3, f_c,
              pred.limiting_mode + 1);

  auto run = [&](double factor) {
    std::vector<std::string> sets = base;
    sets.push_back("compensation.extra_delay_ms=" + std::to_string(factor * tau_c * 1e3));
    RunOptions o;
    o.reference = false;
    return RunScenario(LoadScenario(file.string(), sets), o);
  };
  const RunResult above = run(1.5);
  const std::string reason = above.summary["stop"]["reason"].get<std::string>();
  std::printf("1.5 tau_c: %s at %.3f s\n", reason.c_str(),
              above.summary["stop"]["time_s"].get<double>());
  EXPECT_EQ(reason.rfind("failsafe:", 0), 0u) << reason;
  EXPECT_EQ(above.exit_code, 3);
  // summary.json: the prediction's crossing frequency beside the observed one.
  ASSERT_TRUE(above.summary["stability_prediction"]["crossing_frequency_rad_s"].is_number());
  EXPECT_NEAR(above.summary["stability_prediction"]["crossing_frequency_rad_s"].get<double>(),
              pred.crossing_frequency_rad_s, 1e-6 * pred.crossing_frequency_rad_s);
  ASSERT_TRUE(above.summary["instability"].is_object());
  const double f_obs = above.summary["instability"]["frequency_hz"].get<double>();
  std::printf("instability: %.2f Hz (predicted crossing %.2f Hz, %+.1f %%)\n", f_obs, f_c,
              100 * (f_obs / f_c - 1));
  EXPECT_NEAR(f_obs, f_c, 0.3 * f_c);

  const RunResult below = run(0.5);
  std::printf("0.5 tau_c: %s\n", below.summary["stop"]["reason"].get<std::string>().c_str());
  EXPECT_EQ(below.summary["stop"]["reason"], "completed");
  EXPECT_EQ(below.exit_code, 0);
  fs::remove_all(blade.parent_path());
}

}  // namespace rotor_critical_delay_test
}  // namespace rths::scenario
