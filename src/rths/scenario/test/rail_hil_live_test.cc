// The rail HIL test (kind rail_hil) on the same step loop as the hybrid and rotor tests:
// realtime mode gives exactly the virtual result (the loop never reads the clock), the live
// view's operator stop ends the test with stop.reason = operator, and the skyhook gain c_sky
// set mid-run is the gain of Eq. (20) from the next step on (desired force = −c_sky · v̂_c).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "rths/runtime/parameters.h"
#include "rths/runtime/telemetry.h"
#include "rths/scenario/run.h"
#include "rths/scenario/scenario.h"
#include "rths/scenario/test/live_view_stub.h"

namespace rths::scenario {
namespace rail_hil_live_test {

std::string Rail() { return std::string(RTHS_SOURCE_DIR) + "/scenarios/rail_mr_hil.toml"; }

using test_support::View;  // scenario/test/live_view_stub.h

std::vector<std::vector<double>> Channels(const Recording& rec) {
  std::vector<std::vector<double>> out;
  for (std::size_t c = 0; c < rec.channel_count(); ++c) {
    const auto d = rec.data(static_cast<int>(c));
    out.emplace_back(d.begin(), d.end());
  }
  return out;
}

TEST(RailHilLive, RealtimeGivesExactlyTheVirtualResult) {
  const auto s = LoadScenario(Rail(), {"duration_s=0.6", "settle_s=0.1"});
  std::vector<std::vector<double>> virt, rt;
  RunOptions o;
  o.write_signals = false;
  o.recording = [&](const Recording& rec, const runtime::SignalFileInfo&) { virt = Channels(rec); };
  const RunResult a = RunScenario(s, o);
  o.mode = "realtime";
  o.abort_after_overruns = 0;  // a VM stall must not stop the comparison
  o.recording = [&](const Recording& rec, const runtime::SignalFileInfo&) { rt = Channels(rec); };
  const RunResult b = RunScenario(s, o);
  ASSERT_EQ(a.summary["stop"]["reason"], "completed");
  ASSERT_EQ(b.summary["stop"]["reason"], "completed");
  EXPECT_EQ(b.summary["mode"], "realtime");
  ASSERT_TRUE(b.summary.contains("realtime"));
  EXPECT_EQ(b.summary["realtime"]["steps"], 600);  // 600 loop steps; the last one finds the end
  EXPECT_FALSE(a.summary.contains("realtime"));
  ASSERT_EQ(virt.size(), rt.size());
  ASSERT_FALSE(virt.empty());
  for (std::size_t c = 0; c < virt.size(); ++c) EXPECT_EQ(virt[c], rt[c]) << "channel " << c;
  EXPECT_EQ(a.summary["tracking"]["kappa"], b.summary["tracking"]["kappa"]);
}

TEST(RailHilLive, OperatorStopAndLiveSkyhookGain) {
  const auto s = LoadScenario(Rail(), {"duration_s=2", "settle_s=0.1"});
  View view;
  RunOptions o;
  o.live = &view;
  o.write_signals = false;
  const long steps = 2000;
  long set_after = -1, stop_after = -1;
  double c_sky0 = NAN;
  o.progress = [&](double f) {
    if (set_after < 0 && f >= 0.4) {
      set_after = std::lround(f * steps);
      c_sky0 = view.params->Get("c_sky");
      EXPECT_NE(view.params->Set("c_sky", -1.0), "");  // below the range: refused
      ASSERT_EQ(view.params->Set("c_sky", 0.0), "");
    }
    if (stop_after < 0 && f >= 0.7) {
      stop_after = std::lround(f * steps);
      view.stop();
    }
  };
  std::vector<double> f_des, v_hat;
  o.recording = [&](const Recording& rec, const runtime::SignalFileInfo&) {
    const auto a = rec.data(rec.Find("f_desired")), b = rec.data(rec.Find("v_c_hat"));
    f_des.assign(a.begin(), a.end());
    v_hat.assign(b.begin(), b.end());
  };
  const RunResult r = RunScenario(s, o);
  ASSERT_GT(set_after, 0);
  ASSERT_GT(stop_after, set_after);
  EXPECT_EQ(r.summary["stop"]["reason"], "operator");
  EXPECT_EQ(r.exit_code, 3);
  // Stopped at the start of the step after the request (progress runs every steps/100).
  const double t_stop = r.summary["stop"]["time_s"].get<double>();
  EXPECT_GE(t_stop, stop_after * 1e-3 - 1e-9);
  EXPECT_LE(t_stop, (stop_after + 21) * 1e-3);
  EXPECT_EQ(f_des.size(), static_cast<std::size_t>(std::lround(t_stop * 1e3)) + 1);
  // Eq. (20) before the change with the scenario's gain, after it with 0.
  EXPECT_DOUBLE_EQ(c_sky0, r.summary["test"]["c_sky_N_s_per_m"].get<double>());
  int nonzero_before = 0;
  for (long k = 1; k < set_after; ++k) {
    // damper-side rod force = −F_d / s, F_d = −c v̂ on the vehicle side (hybrid/loop_parts.h)
    EXPECT_DOUBLE_EQ(f_des[k], -(-c_sky0 * v_hat[k]) / r.summary["test"]["force_scale"].get<double>()) << k;
    nonzero_before += f_des[k] != 0.0;
  }
  EXPECT_GT(nonzero_before, 100);
  // The chain computes the command for the next step at the end of each step, so a gain set
  // between steps s and s + 1 acts over step s + 1 -> s + 2: the sample s + 2, which shows the
  // command that acted over the step ending there, is the first with c_sky = 0.
  for (std::size_t k = set_after + 2; k < f_des.size(); ++k) ASSERT_EQ(f_des[k], 0.0) << k;
  const auto& lp = r.summary["live_parameters"]["c_sky"];
  EXPECT_EQ(lp["initial"], c_sky0);
  EXPECT_EQ(lp["final"], 0.0);
  EXPECT_EQ(lp["sets"], 1);
  EXPECT_TRUE(view.ended);
  EXPECT_EQ(view.rows_seen, f_des.size());  // the virtual run's tap: every row, in order
}

}  // namespace rail_hil_live_test
}  // namespace rths::scenario
