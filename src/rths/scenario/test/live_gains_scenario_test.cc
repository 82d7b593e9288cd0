// The controller's live gains end to end through `rths run`'s path (RunScenario with a live
// view, as `--dashboard` runs it): every live gain is declared in the run's parameter registry
// next to `current_scale`, with its design value; a value set mid-run reaches the command from
// the next step on; summary.json reports initial and final values.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "rths/runtime/parameters.h"
#include "rths/runtime/telemetry.h"
#include "rths/scenario/run.h"
#include "rths/scenario/scenario.h"

namespace rths::scenario {
namespace live_gains_scenario_test {

std::string Benchmark() { return std::string(RTHS_SOURCE_DIR) + "/scenarios/building_mr_benchmark.toml"; }

// A live view that keeps the run's registry (what the dashboard gets) and ignores the rows.
class RegistryView final : public runtime::LiveView, runtime::RowConsumer {
 public:
  void BeginRun(const runtime::LiveRun& run) override { params = run.parameters; }
  runtime::RowConsumer* rows() override { return this; }
  void EndRun(const nlohmann::json&) override { ended = true; }
  void OnRows(std::uint64_t, std::span<const double>, std::size_t) override {}
  runtime::ParameterRegistry* params = nullptr;
  bool ended = false;
};

TEST(LiveGainsScenario, EveryGainIsAParameterWithItsDesignValue) {
  RegistryView view;
  RunOptions o;
  o.live = &view;
  o.write_signals = false;
  std::vector<std::string> names;
  o.progress = [&](double) {
    if (names.empty() && view.params)
      for (const auto& p : view.params->ToJson()) names.push_back(p["name"].get<std::string>());
  };
  auto s = LoadScenario(Benchmark(), {"excitation.source=synthetic", "duration_s=0.2", "control=odbd_force_tracking"});
  const RunResult r = RunScenario(s, o);
  EXPECT_EQ(names, (std::vector<std::string>{"current_scale", "over_drive_current", "back_drive_current",
                                             "proportional_gain", "force_threshold", "desired_force_scale"}));
  const auto& lp = r.summary["live_parameters"];
  EXPECT_EQ(lp["current_scale"]["initial"], 1.0);
  EXPECT_EQ(lp["over_drive_current"]["initial"], 7.5);
  EXPECT_EQ(lp["back_drive_current"]["min"], -7.5);
  EXPECT_EQ(lp["force_threshold"]["initial"], 25e3);
  EXPECT_DOUBLE_EQ(lp["proportional_gain"]["initial"].get<double>(), 7.5 / 200e3);
  for (const auto& [k, v] : lp.items()) EXPECT_FALSE(v["changed"].get<bool>()) << k;
  EXPECT_TRUE(view.ended);

  // Without a live view there is no registry and no live_parameters block.
  RunOptions plain_options;
  plain_options.write_signals = false;
  const RunResult plain = RunScenario(s, plain_options);
  EXPECT_FALSE(plain.summary.contains("live_parameters"));
}

// Clipped-optimal (bang-bang) at 1024 Hz for 4 s of the synthetic record; half-way through,
// from the step thread between two steps (the progress callback), max_current is set to 0 in the
// registry as POST /api/parameter would: i_cmd is 2.5 A or 0 before and 0 from the next step on.
TEST(LiveGainsScenario, MaxCurrentZeroMidRunTurnsTheCommandOffFromTheNextStep) {
  RegistryView view;
  RunOptions o;
  o.live = &view;
  o.write_signals = false;
  auto s = LoadScenario(Benchmark(), {"excitation.source=synthetic", "duration_s=4.0",
                                      "control=clipped_optimal_bang_bang", "setup=sim"});
  const long steps = 4 * 1024;
  long set_after = -1;
  std::string refused;
  o.progress = [&](double f) {
    if (set_after < 0 && f >= 0.5) {
      set_after = std::lround(f * steps);
      refused = view.params->Set("max_current", 7.6);  // above the driver's 7.5 A: refused
      ASSERT_EQ(view.params->Set("max_current", 0.0), "");
    }
  };
  std::vector<double> i_cmd, fm;
  o.recording = [&](const Recording& rec, const runtime::SignalFileInfo&) {
    const auto i = rec.data(rec.Find("i_cmd"));
    const auto f = rec.data(rec.Find("fm"));
    i_cmd.assign(i.begin(), i.end());
    fm.assign(f.begin(), f.end());
  };
  const RunResult r = RunScenario(s, o);
  ASSERT_EQ(r.summary["stop"]["reason"], "completed");
  EXPECT_NE(refused.find("max_current = 7.6: outside the allowed range [0, 7.5]"), std::string::npos) << refused;
  ASSERT_GT(set_after, 1000);
  ASSERT_LT(set_after, steps - 1000);
  ASSERT_EQ(i_cmd.size(), static_cast<std::size_t>(steps) + 1);
  int on = 0;
  for (long k = 1; k <= set_after; ++k) {
    ASSERT_TRUE(i_cmd[k] == 0.0 || i_cmd[k] == 2.5) << k << " " << i_cmd[k];
    on += i_cmd[k] == 2.5;
  }
  EXPECT_GT(on, 100);
  double peak_after = 0;
  for (long k = set_after + 1; k <= steps; ++k) {
    ASSERT_EQ(i_cmd[k], 0.0) << k;
    peak_after = std::max(peak_after, std::abs(fm[k]));
  }
  EXPECT_GT(peak_after, 1e3);  // the damper still carries force (passive-off level)

  const auto& m = r.summary["live_parameters"]["max_current"];
  EXPECT_EQ(m["initial"], 2.5);
  EXPECT_EQ(m["final"], 0.0);
  EXPECT_TRUE(m["changed"].get<bool>());
  EXPECT_EQ(m["sets"], 1);  // the refused 7.6 is not counted
  EXPECT_EQ(m["unit"], "A");
  EXPECT_FALSE(r.summary["live_parameters"]["desired_force_scale"]["changed"].get<bool>());
  EXPECT_NE(FormatSummary(r.summary).find("live parameters changed: max_current 2.5 -> 0"), std::string::npos)
      << FormatSummary(r.summary);
}

}  // namespace live_gains_scenario_test
}  // namespace rths::scenario
