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

// --- kind = "rail_hil" (scenario/rail_hil.h, seed 003 Sec. 4) ----------------------------------

std::string FormatRailHilSummary(const nlohmann::json& j) {
  auto d = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : std::nan(""); };
  const auto& t = j["tracking"];
  const auto& c = j["carbody"];
  // Seed 003's test names its BMM's temperature and the inverse model; a composition (another
  // specimen, controller or transfer system) names its parts instead.
  std::string parts;
  if (const auto& k = j.value("composition", nlohmann::json::object()); k.contains("control"))
    parts = fmt::format("{} control, servo {}, stroke scale {:.4g}, force scale {:.4g}", k["control"].get<std::string>(),
                        k.value("servo", std::string("none")), k.value("stroke_scale", 1.0), k.value("force_scale", 0.0));
  else
    parts = fmt::format("at {:.1f} °C, inverse {}", j["temperature_C"].get<double>(), j["inverse"].get<std::string>());
  std::string out = fmt::format("{}: rail-vehicle HIL, specimen {} {}, {} Hz, {:.2f} s\n", j["scenario"].get<std::string>(),
                                j["test"]["specimen"].get<std::string>(), parts, j["rate_hz"].get<double>(),
                                j["duration_s"].get<double>());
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
       .table_columns = CharacterizationColumns(),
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
