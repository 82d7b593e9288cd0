// Tests of the rail_hil scenario kind (scenario/rail_hil.h, scenarios/rail_mr_hil.toml).
#include "rths/scenario/rail_hil.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "rths/core/error.h"

namespace rths::scenario {
namespace rail_hil_scenario_test {

const std::string kScenario = std::string(RTHS_SOURCE_DIR) + "/scenarios/rail_mr_hil.toml";

std::string ErrorOf(const std::vector<std::string>& ov) {
  try {
    ReadRailHil(LoadScenario(kScenario, ov));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RailHilScenario, ShortRunsGiveFiniteKappaAndRmse) {
  for (const char* inv : {"lookup", "tf_bpnn"}) {
    auto s = LoadScenario(kScenario, {"duration_s=4", "settle_s=1", std::string("inverse=\"") + inv + "\""});
    RunOptions o;
    auto r = RunScenario(s, o);
    const auto& j = r.summary;
    EXPECT_EQ(r.exit_code, 0) << inv;
    EXPECT_EQ(j["kind"], "rail_hil");
    ASSERT_TRUE(j["tracking"]["kappa"].is_number()) << inv;
    ASSERT_TRUE(j["tracking"]["rmse_N"].is_number()) << inv;
    const double kappa = j["tracking"]["kappa"].get<double>(), rmse = j["tracking"]["rmse_N"].get<double>();
    std::printf("%s 45 C, 4 s: kappa %.3f, rmse %.1f N, F_d rms %.1f N, F_m rms %.1f N\n", inv, kappa, rmse,
                j["tracking"]["desired_force_rms_N"].get<double>(), j["tracking"]["measured_force_rms_N"].get<double>());
    EXPECT_TRUE(std::isfinite(kappa));
    EXPECT_LE(kappa, 1.0);
    EXPECT_GT(rmse, 0.0);
    EXPECT_GT(j["carbody"]["velocity_rms_m_s"].get<double>(), 0.0);
    EXPECT_GT(j["peaks"]["current_A"].get<double>(), 0.0);
    EXPECT_LE(j["peaks"]["current_A"].get<double>(), 1.2);
    EXPECT_FALSE(FormatSummary(j).empty());
  }
}

TEST(RailHilScenario, BadKeysAreRejected) {
  auto has = [](const std::string& msg, std::initializer_list<const char*> parts) {
    EXPECT_FALSE(msg.empty());
    for (const char* p : parts) EXPECT_NE(msg.find(p), std::string::npos) << msg << " lacks " << p;
  };
  has(ErrorOf({"inverse=\"neural\""}), {"inverse", "neural", "lookup", "tf_bpnn"});
  has(ErrorOf({"temperature_C=500"}), {"temperature_C", "500"});
  has(ErrorOf({"bogus_key=1"}), {"bogus_key"});
  has(ErrorOf({"track.input=\"step\""}), {"track.input", "step"});
  has(ErrorOf({"skyhook.wrong=1"}), {"skyhook.wrong"});
  has(ErrorOf({"tf_bpnn_model=\"missing.json\""}), {"tf_bpnn_model", "missing.json", "not found"});
  has(ErrorOf({"inverse=\"lookup\"", "lookup_model=\"../data/inverse/tf_bpnn_bmm_45C.json\""}), {"lookup_model", "tf_bpnn"});
  has(ErrorOf({"damper.temperature_C=20"}), {"damper.temperature_C"});
  has(ErrorOf({"settle_s=40"}), {"settle_s", "duration_s"});
  has(ErrorOf({"damper.model=\"linear_viscous\"", "temperature_C=20"}), {"temperature_C", "bmm"});
  EXPECT_EQ(ErrorOf({}), "");
}

}  // namespace rail_hil_scenario_test
}  // namespace rths::scenario
