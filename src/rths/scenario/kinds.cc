#include "rths/scenario/kinds.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "rths/scenario/build.h"
#include "rths/scenario/characterization.h"
#include "rths/scenario/modes.h"
#include "rths/scenario/rail_hil.h"
#include "rths/scenario/rotor_rtds.h"
#include "rths/scenario/rotor_stability.h"
#include "rths/scenario/rotor_steady_state.h"

namespace rths::scenario {
namespace {

// --- kind = "rotor_rtds" (scenario/rotor_rtds.h, seed 000 Sec. 3-4) ---------------------------

// What a line of the rotor RTDS table shows: how the test ended, the identified transfer-system
// model G_n = g/(s + p) (Eq. 17), the predicted critical delay, the tracking of the interface
// (target z against LVDT x), the residual delay measured by the crossing dwell, the peaks of force
// and piston velocity, and the rig's utilization.
std::vector<TableColumn> RotorRtdsColumns() {
  return {{"stop", "stop_reason", "/stop/reason", 1.0, -1},
          {"stop [s]", "stop_time_s", "/stop/time_s", 1.0, 2},
          {"g [1/s]", "identified_gain_1_s", "/identification/gain_1_s", 1.0, 1},
          {"p [1/s]", "identified_pole_1_s", "/identification/pole_1_s", 1.0, 1},
          {"tau_c [ms]", "predicted_critical_delay_ms", "/stability_prediction/critical_delay_s", 1e3, 3},
          {"rms z-x [mm]", "tracking_rms_mm", "/tracking/rms_error_mm", 1.0, 3},
          {"max z-x [mm]", "tracking_max_mm", "/tracking/max_error_mm", 1.0, 3},
          {"res. delay [ms]", "measured_residual_delay_ms_at_crossing",
           "/compensator/measured_residual_delay_ms_at_crossing", 1.0, 3},
          {"F_meas [kN]", "peak_F_meas_kN", "/peaks/F_meas_kN", 1.0, 2},
          {"F_num [kN]", "peak_F_num_kN", "/peaks/F_num_kN", 1.0, 2},
          {"z' [mm/s]", "peak_piston_velocity_mm_s", "/peaks/z_dot_mm_s", 1.0, 1},
          {"utilization", "max_utilization", "/envelope/max_utilization", 1.0, 3}};
}

void ValidateRotorRtds(const Scenario& s) { ReadRotorRtds(s); }

// The lines of the identification, the compensator, the predicted critical delay and the residual
// delay measured at the crossing.
std::string RotorRtdsCompensationText(const nlohmann::json& j) {
  std::string out;
  const auto& id = j["identification"];
  if (!id.value("skipped", true))
    out += fmt::format("identified G_n(s) = {:.1f}/(s + {:.1f})  R^2 = {:.5f}  (seed 000 Eq. 17: 166.5/(s + 169.3))\n",
                       id["gain_1_s"].get<double>(), id["pole_1_s"].get<double>(), id["r_squared"].get<double>());
  const auto& c = j["compensator"];
  if (c.contains("pole_1_s"))
    out += fmt::format("compensator (s + {:.1f})/{:.1f}: lead {:.2f} ms at 3.5 Hz ({:+.2f} ms residual vs nominal)\n",
                       c["pole_1_s"].get<double>(), c["gain_1_s"].get<double>(), c["phase_lead_ms_at_3p5hz"].get<double>(),
                       c["residual_delay_ms_vs_nominal"].get<double>());
  if (j.contains("stability_prediction") && j["stability_prediction"].is_object()) {
    const auto& sp = j["stability_prediction"];
    if (sp.contains("critical_delay_s") && sp["critical_delay_s"].is_number())
      out += fmt::format("predicted critical delay {:.3f} ms (slope {}, mode {}: rths stability)\n",
                         sp["critical_delay_s"].get<double>() * 1e3, sp.value("limiting_slope", std::string("?")),
                         sp.contains("limiting_mode_name") && sp["limiting_mode_name"].is_string()
                             ? sp["limiting_mode_name"].get<std::string>()
                             : std::string("?"));
    else
      out += "predicted: stable for all delays\n";
  }
  if (c.contains("measured_residual_delay_ms_at_crossing") && c["measured_residual_delay_ms_at_crossing"].is_number()) {
    const auto& cc = c["crossing_check"];
    out += fmt::format("residual delay at the crossing {:.2f} Hz: measured {:.3f} ms, gain {:.3f} (+-{} mm dwell); "
                       "model-based {}\n",
                       c["measured_crossing_frequency_hz"].get<double>(), c["measured_residual_delay_ms_at_crossing"].get<double>(),
                       c["measured_gain_ratio_at_crossing"].get<double>(), cc["amplitude_mm"].get<double>(),
                       c.contains("residual_delay_ms_at_crossing") && c["residual_delay_ms_at_crossing"].is_number()
                           ? fmt::format("{:.3f} ms", c["residual_delay_ms_at_crossing"].get<double>())
                           : std::string("-"));
    if (cc.contains("warning")) out += "WARNING: " + cc["warning"].get<std::string>() + "\n";
  }
  return out;
}

// The lines of the stop, the tracking, the rig's utilization and the peaks.
std::string RotorRtdsResponseText(const nlohmann::json& j) {
  std::string out = fmt::format("stop: {} at {:.3f} s\n", j["stop"]["reason"].get<std::string>(),
                                j["stop"]["time_s"].get<double>());
  const auto& t = j["tracking"];
  out += fmt::format("tracking z - x from {:.2f} s: rms {:.3f} mm, max {:.3f} mm", t["window_start_s"].get<double>(),
                     t["rms_error_mm"].get<double>(), t["max_error_mm"].get<double>());
  if (t.contains("delay_ms")) out += fmt::format(", delay {:.3f} ms", t["delay_ms"].get<double>());
  out += "\n";
  const auto& e = j["envelope"];
  out += fmt::format("actuator utilization (whole run): max {:.3f}, above 0.5 {:.1f} %, above 0.75 {:.1f} % (limit {:.2f}: {})\n",
                     e["max_utilization"].get<double>(), 100 * e["fraction_above_0p5"].get<double>(),
                     100 * e["fraction_above_0p75"].get<double>(), e["limit"].get<double>(),
                     e["within_limit"].get<bool>() ? "within" : "EXCEEDED");
  if (e.contains("window")) {
    const auto& w = e["window"];
    out += fmt::format("  from {:.2f} s: max {:.3f}, above 0.5 {:.1f} %, above 0.75 {:.1f} % ({})\n", w["start_s"].get<double>(),
                       w["max_utilization"].get<double>(), 100 * w["fraction_above_0p5"].get<double>(),
                       100 * w["fraction_above_0p75"].get<double>(), w["within_limit"].get<bool>() ? "within" : "EXCEEDED");
  }
  const auto& p = j["peaks"];
  out += fmt::format("peaks: z {:.2f} mm, piston velocity {:.1f} mm/s, F_meas {:.2f} kN, F_num {:.2f} kN\n",
                     p["z_mm"].get<double>(), p["z_dot_mm_s"].get<double>(), p["F_meas_kN"].get<double>(),
                     p["F_num_kN"].get<double>());
  return out;
}

// The compensator scan of seed 000 Eq. (20), when the run made one.
std::string RotorRtdsScanText(const nlohmann::json& sc) {
  std::string out = "compensator scan (Eq. 20):\n";
  for (const auto& q : sc["points"])
    out += fmt::format("  a {:>9.1f}  b {:>9.1f}  extra {:>6.2f} ms  residual {:>6.2f} ms (3.5 Hz){}  {} at {:.2f} s\n",
                       q["a_1_s"].get<double>(), q["b_1_s"].get<double>(), q["extra_delay_ms"].get<double>(),
                       q["residual_delay_ms"].get<double>(),
                       q.contains("residual_delay_ms_at_crossing") && q["residual_delay_ms_at_crossing"].is_number()
                           ? fmt::format(" {:>6.2f} ms (crossing)", q["residual_delay_ms_at_crossing"].get<double>())
                           : std::string(),
                       q["stop_reason"].get<std::string>(), q["stop_time_s"].get<double>());
  if (sc.contains("crossing_frequency_hz") && sc["crossing_frequency_hz"].is_number())
    out += fmt::format("  (crossing residual delays at the predicted {:.2f} Hz, from the identified model)\n",
                       sc["crossing_frequency_hz"].get<double>());
  if (sc.contains("threshold"))
    out += fmt::format("  threshold: residual delay {:.2f} ms ({})\n", sc["threshold"]["residual_delay_ms"].get<double>(),
                       sc["threshold"]["stop_reason"].get<std::string>());
  else
    out += "  no point tripped the failsafe\n";
  return out;
}

std::string FormatRotorRtdsSummary(const nlohmann::json& j) {
  std::string out = fmt::format("{}: rotor RTDS, specimen {}, numerical damper {}, actuator {}, {} Hz, {:.2f} s\n",
                                j["scenario"].get<std::string>(), j["test"]["specimen"].get<std::string>(),
                                j["test"]["numerical_damper"].get<std::string>(), j["test"]["actuator"].get<std::string>(),
                                j["rate_hz"].get<double>(), j["duration_s"].get<double>());
  out += RotorRtdsCompensationText(j);
  out += RotorRtdsResponseText(j);
  if (j.contains("scan")) out += RotorRtdsScanText(j["scan"]);
  out += fmt::format("compute: {:.3f} s wall\n", j["timing"]["wall_s"].get<double>());
  return out;
}

// --- kind = "rail_hil" (scenario/rail_hil.h, seed 003 Sec. 4) ----------------------------------

std::string FormatRailHilSummary(const nlohmann::json& j) {
  auto d = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : std::nan(""); };
  const auto& t = j["tracking"];
  const auto& c = j["carbody"];
  std::string out = fmt::format("{}: rail-vehicle HIL, specimen {} at {:.1f} °C, inverse {}, {} Hz, {:.2f} s\n",
                                j["scenario"].get<std::string>(), j["test"]["specimen"].get<std::string>(),
                                j["temperature_C"].get<double>(), j["inverse"].get<std::string>(),
                                j["rate_hz"].get<double>(), j["duration_s"].get<double>());
  out += fmt::format("stop: {} at {:.3f} s\n", j["stop"]["reason"].get<std::string>(), j["stop"]["time_s"].get<double>());
  out += fmt::format("tracking from {:.1f} s: kappa {:.3f} (seed 003 Table 5: {}), RMSE {:.1f} N (damper side)\n",
                     t["window_start_s"].get<double>(), d(t["kappa"]),
                     t["seed_003_kappa"].is_number() ? fmt::format("{:.3f}", d(t["seed_003_kappa"])) : "--", d(t["rmse_N"]));
  out += fmt::format("  against the feasible force (0-{:.1f} A at the stroke rate): kappa {:.3f}; {:.1f} % of samples feasible "
                     "({:.1f} % dissipative); R^2 (variance of F_d) {:.3f}\n",
                     t["feasible_current_A"][1].get<double>(), d(t["kappa_feasible"]), 100.0 * d(t["feasible_fraction"]),
                     100.0 * d(t["dissipative_fraction"]), d(t["r2"]));
  out += fmt::format("force rms: desired {:.1f} N, measured {:.1f} N; peaks: desired {:.1f} N, measured {:.1f} N, current {:.3f} A\n",
                     d(t["desired_force_rms_N"]), d(t["measured_force_rms_N"]), j["peaks"]["desired_force_N"].get<double>(),
                     j["peaks"]["measured_force_N"].get<double>(), j["peaks"]["current_A"].get<double>());
  out += fmt::format("carbody rms: velocity {:.2f} mm/s (estimate {:.2f} mm/s), acceleration {:.4f} m/s^2\n",
                     d(c["velocity_rms_m_s"]) * 1e3, d(c["velocity_estimate_rms_m_s"]) * 1e3, d(c["acceleration_rms_m_s2"]));
  out += LiveParametersChanged(j);
  out += fmt::format("compute: {:.3f} s wall\n", j["timing"]["wall_s"].get<double>());
  return out;
}

// --- the hybrid test (scenario/build.h, run.h: a scenario without a kind) ----------------------

bool IsHybrid(const Scenario&) { return true; }  // last: what no other kind claims
RunResult RunHybrid(const Scenario& s, const RunOptions& o) { return RunScenario(s, BuildTest(s), o); }
void ValidateHybrid(const Scenario& s) { BuildTest(s); }

}  // namespace

// --- the registry, in matching order -----------------------------------------------------------

const std::vector<Kind>& Kinds() {
  static const std::vector<Kind> kinds = {
      {.name = "characterization",
       .matches = IsCharacterization,
       .run = RunCharacterization,
       .modes = {"virtual", "realtime", "lab"},
       .live_view = true,
       .format_summary = FormatCharacterizationSummary,
       .lab_rig = CharacterizationLabRig},
      {.name = "rotor_rtds",
       .matches = IsRotorRtds,
       .run = RunRotorRtds,
       .modes = {"virtual", "realtime", "lab"},
       .live_view = true,
       .format_summary = FormatRotorRtdsSummary,
       .validate = ValidateRotorRtds,
       .table_columns = RotorRtdsColumns(),
       .lab_rig = RotorRtdsLabRig,
       .stability = RotorStabilityReport},
      {.name = "rail_hil",
       .matches = IsRailHil,
       .run = RunRailHil,
       .modes = {"virtual", "realtime", "lab"},
       .live_view = true,
       .format_summary = FormatRailHilSummary,
       .table = RunRailHilTable,
       .lab_rig = RailHilLabRig},
      {.name = "rotor_steady_state",
       .matches = IsRotorSteadyState,
       .run = RunRotorSteadyState,
       .modes = {"virtual"},
       .format_summary = FormatRotorSteadyStateSummary,
       .sweep_analysis = true,
       .stability = RotorStabilityReport},
      {.name = "hybrid",
       .scenarios = "hybrid-test scenarios (the building benchmark and others without a kind)",
       .matches = IsHybrid,
       .run = RunHybrid,
       .modes = {"virtual", "realtime", "lab"},
       .live_view = true,
       .format_summary = FormatHybridSummary,
       .validate = ValidateHybrid,
       .table = RunHybridTable,
       .lab_rig = HybridLabRig,
       .simapp = ServeHybridSimApp}};
  return kinds;
}

const Kind& KindOf(const Scenario& s) {
  for (const Kind& k : Kinds())
    if (k.matches(s)) return k;
  return Kinds().back();
}

const Kind* FindKind(std::string_view name) {
  for (const Kind& k : Kinds())
    if (k.name == name) return &k;
  return nullptr;
}

bool RunsIn(const Kind& k, std::string_view mode) {
  return std::find(k.modes.begin(), k.modes.end(), mode) != k.modes.end();
}

std::string KindNames(const std::function<bool(const Kind&)>& has) {
  std::string names;
  for (const Kind& k : Kinds())
    if (has(k)) names += (names.empty() ? "" : ", ") + k.name;
  return names;
}

std::string DescribeKinds(const std::function<bool(const Kind&)>& has) {
  std::string lead;
  std::vector<std::string> named;
  for (const Kind& k : Kinds()) {
    if (!has(k)) continue;
    if (k.scenarios.empty()) named.push_back(k.name);
    else lead += (lead.empty() ? "" : " and ") + k.scenarios;
  }
  std::string list;
  for (std::size_t i = 0; i < named.size(); ++i)
    list += (i == 0 ? "" : i + 1 == named.size() ? " and " : ", ") + named[i];
  if (!named.empty()) list = (named.size() == 1 ? "kind " : "kinds ") + list;
  if (lead.empty()) return list;
  return list.empty() ? lead : lead + " and " + list;
}

std::string TableKindNames() {
  return KindNames([](const Kind& k) { return k.table != nullptr || !k.table_columns.empty(); });
}

StabilityModel StabilityModelOf(const Scenario& s) {
  const Kind& k = KindOf(s);
  if (k.stability) return k.stability;
  if (!s.root.contains("kind") && s.root.contains("blade")) return RotorStabilityReport;
  return nullptr;
}

}  // namespace rths::scenario
