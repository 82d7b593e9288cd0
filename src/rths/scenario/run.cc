#include "rths/scenario/run.h"

#include "rths/scenario/failsafe_keys.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>

#include "rths/analysis/metrics.h"
#include "rths/core/error.h"
#include "rths/analysis/tracking.h"
#include "rths/core/units.h"
#include "rths/runtime/signal_files.h"
#include "rths/scenario/characterization.h"
#include "rths/scenario/modes.h"
#include "rths/scenario/rail_hil.h"
#include "rths/scenario/rotor_rtds.h"
#include "rths/scenario/rotor_steady_state.h"
#include "rths/scenario/table_reader.h"

namespace rths::scenario {
namespace {

std::span<const double> Channel(const Recording& rec, const std::string& name) {
  int c = rec.Find(name);
  if (c < 0) return {};
  return rec.data(c);
}

// Peak |value| of a recorded channel (analysis::PeakAbs; a recording has at least one sample).
double PeakOf(const Recording& rec, const std::string& name) { return analysis::PeakAbs(Channel(rec, name)); }

}  // namespace

nlohmann::json Peaks(const Recording& rec, int floors, bool has_damper) {
  nlohmann::json p;
  std::vector<double> drift, acc, disp;
  for (int i = 1; i <= floors; ++i) {
    drift.push_back(PeakOf(rec, fmt::format("drift{}", i)) / units::kMm);
    acc.push_back(PeakOf(rec, fmt::format("aabs{}", i)) / units::kStandardGravity);
    disp.push_back(PeakOf(rec, fmt::format("x{}", i)) / units::kMm);
  }
  p["drift_mm"] = drift;
  p["abs_accel_g"] = acc;
  p["floor_disp_mm"] = disp;
  p["damper_force_kN"] = has_damper ? PeakOf(rec, "fm") / units::kKN : 0.0;
  p["damper_stroke_mm"] = has_damper ? PeakOf(rec, "xm") / units::kMm : 0.0;
  p["damper_velocity_mm_s"] = has_damper ? PeakOf(rec, "vm") / units::kMm : 0.0;
  p["current_A"] = has_damper ? PeakOf(rec, "i_coil") : 0.0;
  return p;
}

nlohmann::json Tracking(const Recording& rec, const Recording* reference, bool floor1_interface,
                        double displacement_scale, double dt) {
  std::optional<analysis::FloorResponses> floors;
  if (reference && floor1_interface) {
    const std::size_t n = std::min(rec.size(), reference->size());
    floors = analysis::FloorResponses{
        {Channel(rec, "x2").first(n), Channel(rec, "x3").first(n)},
        {Channel(*reference, "x1").first(n), Channel(*reference, "x2").first(n), Channel(*reference, "x3").first(n)}};
  }
  auto crit = analysis::ComputeBenchmark(Channel(rec, "xd"), Channel(rec, "xm"), dt, displacement_scale, floors);
  nlohmann::json t;
  for (const auto& [k, v] : crit.NamedValues()) t[std::string(k)] = v;
  t["J1_at_bound"] = crit.interface.j1_at_bound;
  t["J1_refined_ms"] = crit.interface.j1_refined_ms;
  t["J1_refined_at_bound"] = crit.interface.j1_refined_at_bound;
  return t;
}

RunResult RunScenario(const Scenario& s, const RunOptions& o) {
  if (std::find(RunModes().begin(), RunModes().end(), o.mode) == RunModes().end())
    throw ConfigError(fmt::format("unknown mode \"{}\" (allowed: virtual, realtime, lab)", o.mode));
  if (o.mode == "lab" && !IsHybridKind(s))
    throw ConfigError::At(s.path, "kind", fmt::format("\"{}\"", s.root["kind"].value_or(std::string())),
                          "--mode lab runs hybrid-test scenarios (the building benchmark and others without a kind); this kind runs in virtual or realtime mode");
  if (o.mode == "realtime" && !IsHybridKind(s) && !IsRotorRtds(s) && !IsRailHil(s))
    throw ConfigError::At(s.path, "kind", fmt::format("\"{}\"", s.root["kind"].value_or(std::string())),
                          "--mode realtime runs hybrid-test scenarios and kinds rotor_rtds and rail_hil; this kind runs in virtual mode");
  if (IsCharacterization(s)) return RunCharacterization(s, o);
  if (IsRotorRtds(s)) return RunRotorRtds(s, o);
  if (IsRailHil(s)) return RunRailHil(s, o);
  if (IsRotorSteadyState(s)) return RunRotorSteadyState(s, o);
  return RunScenario(s, BuildTest(s), o);
}

RunResult RunScenario(const Scenario& s, BuiltTest built, const RunOptions& o) {
  namespace fs = std::filesystem;
  const TestInfo info = built.info;
  const hybrid::BuildingSubstructure* building = built.building;
  control::Controller* controller = built.controller;
  const int floors = building->structure().n();
  const bool has_damper = built.parts.damper != nullptr;
  const bool has_ts = built.parts.actuator != nullptr;
  const auto steps = built.parts.steps;
  hybrid::HybridTest test(std::move(built.parts));
  test.WatchStopFlag(o.stop_flag);
  RemoteLab* remote = ConnectLab(test, o, info.rate_hz);

  // The live view's controls: the operator stop and, with a controller, `current_scale` and the
  // controller's live gains (control/controller.h: each declared with its design value as the
  // initial value and bound, so the controller reads it once per Update).
  runtime::ParameterRegistry params;
  if (o.live) {
    if (control::Controller* c = controller) {
      test.SetCurrentScale(params.Add("current_scale", "1",
                                      "multiplier on the controller's current command (1: as designed; 0: passive-off)",
                                      1.0, 0.0, 2.0));
      for (const control::LiveGain& g : c->live_gains())
        c->BindGain(g.name, params.Add(g.name, g.unit, g.description, g.design, g.min, g.max));
    }
  }

  auto t0 = std::chrono::steady_clock::now();
  StepLoop loop(o, s, info.rate_hz, test.recording(), o.live ? LiveHooksFor(test, &params) : LiveHooks{});
  loop.Run([&] { return test.Step(); }, [&](const char* why) { test.RequestTrip(why); },
                                     test.capacity(), static_cast<std::uint64_t>(steps));
  if (remote) remote->Close();
  hybrid::StopInfo stop = test.stop();
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  RunResult r;
  r.summary = SummaryHeader(s, "", o.mode);
  nlohmann::json& j = r.summary;
  j["control"] = info.control;
  j["setup"] = info.setup;
  j["rate_hz"] = info.rate_hz;
  j["duration_s"] = info.duration_s;
  j["steps"] = steps;
  j["test"] = {{"integrator", info.integrator},
               {"damper", info.damper},
               {"actuator", info.actuator},
               {"compensation", info.compensation},
               {"damper_substeps", test.parts().damper_substeps},
               {"interface_scaling",
                {{"displacement", test.parts().scaling.displacement}, {"force", test.parts().scaling.force}}}};
  j["excitation"] = {{"source", info.excitation_source},
                     {"file", info.excitation_file},
                     {"description", info.excitation_description},
                     {"pga_g", info.excitation_pga_g},
                     {"record_dt_s", info.excitation_dt_s},
                     {"resample", info.resample}};
  j["stop"] = {{"reason", std::string(stop.reason)}, {"time_s", stop.time_s}, {"safe_ramp_s", stop.safe_ramp_s}};
  j["failsafe"] = FailsafeSummary(test.parts().failsafe, test.failsafe_watch());
  if (stop.reason.starts_with("failsafe:")) {
    const Recording& rec = test.recording();
    j["instability"] = InstabilitySummary(rec.data(rec.Find("xd")), rec.data(rec.Find("xm")), test.parts().time.dt(),
                                          static_cast<std::size_t>(stop.tick));
  }
  // Peaks and tracking criteria describe the test up to its stop; the samples of a safe ramp
  // after a trip (recorded, safe_ramp = 1) are not part of them.
  std::optional<Recording> head;
  if (stop.safe_ramp_s > 0) head = test.recording().Head(static_cast<std::size_t>(stop.tick) + 1);
  const Recording& judged = head ? *head : test.recording();
  j["peaks"] = Peaks(judged, floors, has_damper);

  if (has_ts) {
    std::unique_ptr<hybrid::HybridTest> ref;
    // A run the operator or a signal cut short gets no reference run: the user wants out.
    if (o.reference && stop.reason != "signal" && stop.reason != "operator") {
      Scenario rs = s;
      ApplyOverride(rs.root, "setup=\"sim\"", s.path);
      BuiltTest rb = BuildTest(rs);
      ref = std::make_unique<hybrid::HybridTest>(std::move(rb.parts));
      ref->WatchStopFlag(o.stop_flag);
      ref->Run();
      if (ref->stop().reason == "signal") ref.reset();  // interrupted: no J4–J9
    }
    // A test stopped within its first steps has too short a record for the criteria (J1 needs
    // 51 samples, J1_refined 50 ms); that is reported, never turned into a bad-input error.
    try {
      // J4..J9 need the seed-002 layout: three floors, the interface displacement −Gᵀx = x1.
      const structures::LinearMdof& st = building->structure();
      bool floor1_interface = floors == 3;
      for (int i = 0; floor1_interface && i < floors; ++i)
        floor1_interface = st.InterfaceDisplacement(Eigen::VectorXd::Unit(floors, i)) == (i == 0 ? 1.0 : 0.0);
      j["tracking"] = Tracking(judged, ref ? &ref->recording() : nullptr, floor1_interface,
                               test.parts().scaling.displacement, test.parts().time.dt());
    } catch (const ConfigError& e) {
      j["tracking"] = {{"note", std::string("tracking criteria not computed: ") + e.what()}};
    }
    if (ref) j["tracking"]["reference_stop"] = std::string(ref->stop().reason);
  }
  j["timing"] = {{"wall_s", wall},
                 {"steps_per_s", wall > 0 ? static_cast<double>(test.tick()) / wall : 0.0},
                 {"wall_per_simulated_s", stop.time_s > 0 ? wall / stop.time_s : 0.0}};
  j["recording"] = {{"samples", test.recording().size()}, {"overflows", test.recording().overflows()}};
  if (remote) j["lab"] = LabJson(remote->client().stats(), o.lab);
  r.exit_code = stop.reason == "completed" ? 0 : 3;

  runtime::SignalFileInfo sfi{s.name, info.rate_hz,
                              {{"control", info.control}, {"setup", info.setup}, {"mode", o.mode},
                               {"stop_reason", std::string(stop.reason)}, {"scenario_file", s.path}}};
  loop.Report(j, sfi);
  WriteRunFiles(o, test.recording(), sfi, r);
  loop.FinishJournal(std::string(stop.reason), o.write_signals && !o.out_dir.empty());
  return r;
}

const std::vector<std::string>& RunModes() {
  static const std::vector<std::string> m{"virtual", "realtime", "lab"};
  return m;
}

bool IsHybridKind(const Scenario& s) {
  return !IsCharacterization(s) && !IsRotorRtds(s) && !IsRailHil(s) && !IsRotorSteadyState(s);
}

nlohmann::json LiveParametersJson(const runtime::ParameterRegistry& params) {
  nlohmann::json out = nlohmann::json::object();
  auto num = [](double v) { return std::isnan(v) ? nlohmann::json() : nlohmann::json(v); };
  for (const nlohmann::json& p : params.ToJson()) {
    const std::string name = p["name"].get<std::string>();
    const double initial = params.Find(name)->initial;
    const double final_value = params.Get(name);
    const bool changed = std::isnan(initial) != std::isnan(final_value) ||
                         (!std::isnan(initial) && initial != final_value);
    out[name] = {{"unit", p["unit"]}, {"min", p["min"]}, {"max", p["max"]}, {"initial", num(initial)},
                 {"final", num(final_value)}, {"changed", changed}, {"sets", p["sets"]}};
  }
  return out;
}

nlohmann::json SummaryHeader(const Scenario& s, std::string_view kind, std::string_view mode) {
  nlohmann::json j;
  j["rths_version"] = RTHS_VERSION;
  j["scenario"] = s.name;
  j["scenario_file"] = s.path;
  j["overrides"] = s.overrides;
  j["mode"] = std::string(mode);
  if (!kind.empty()) j["kind"] = std::string(kind);
  return j;
}

namespace fs = std::filesystem;

void WriteRunFiles(const RunOptions& o, const Recording& rec, const runtime::SignalFileInfo& info,
                   RunResult& r) {
  if (o.recording) o.recording(rec, info);
  if (o.out_dir.empty()) return;
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot create the output directory: {}", o.out_dir, ec.message()));
  if (o.write_signals) {
    std::string h5 = (fs::path(o.out_dir) / "signals.h5").string();
    runtime::WriteSignalsHdf5(h5, rec, info);
    r.files.push_back(h5);
  }
  if (o.csv) {
    std::string csv = (fs::path(o.out_dir) / "signals.csv").string();
    runtime::WriteSignalsCsv(csv, rec);
    r.files.push_back(csv);
  }
  std::string sj = (fs::path(o.out_dir) / "summary.json").string();
  std::ofstream f(sj);
  f << r.summary.dump(2) << "\n";
  f.close();
  if (!f) throw std::runtime_error(fmt::format("{}: error writing the summary", sj));
  r.files.insert(r.files.begin(), sj);
}

namespace {

// "live parameters changed: NAME initial -> final ..." for the summary text ("" when none).
std::string LiveParametersChanged(const nlohmann::json& j) {
  if (!j.contains("live_parameters")) return "";
  std::string changed;
  for (const auto& [k, v] : j["live_parameters"].items()) {
    if (!v.value("changed", false)) continue;
    auto txt = [](const nlohmann::json& x) { return x.is_number() ? fmt::format("{:g}", x.get<double>()) : std::string("null"); };
    changed += fmt::format(" {} {} -> {}", k, txt(v["initial"]), txt(v["final"]));
  }
  return changed.empty() ? "" : "live parameters changed:" + changed + "\n";
}

}  // namespace

std::string FormatSummary(const nlohmann::json& j) {
  std::string out;
  if (j.value("kind", "hybrid") == "rotor_steady_state") return FormatRotorSteadyStateSummary(j);
  if (j.value("kind", "hybrid") == "characterization") {
    const auto& mo = j["motion"];
    if (mo.value("type", "") == "record") {  // a displacement record (matlab/mat_file.h)
      out += fmt::format("{}: damper {} alone, displacement record {} ({}, {} samples, {:.3f} s, max |x| {:.3f} mm), {:.3f} A\n",
                         j["scenario"].get<std::string>(), j["test"]["damper"].get<std::string>(),
                         mo["record"].get<std::string>(), mo["variable"].get<std::string>(),
                         mo["samples"].get<std::size_t>(), mo["record_duration_s"].get<double>(),
                         mo["max_abs_displacement_m"].get<double>() * 1e3, mo["current_A"].get<double>());
    } else if (mo.contains("type")) {  // top-level motion layout (seed 003)
      const bool tri = mo["type"] == "triangular";
      out += fmt::format("{}: damper {} alone, {} {}, {:.3f} mm, {:.3f} A, {} cycles\n",
                         j["scenario"].get<std::string>(), j["test"]["damper"].get<std::string>(),
                         tri ? fmt::format("{:.4f} m/s", mo["velocity_m_s"].get<double>())
                             : fmt::format("{} Hz", mo["frequency_hz"].get<double>()),
                         tri ? "triangular" : "sine", mo["amplitude_m"].get<double>() * 1e3,
                         mo["current_A"].get<double>(), mo["cycles"].get<int>());
    } else {
      out += fmt::format("{}: damper {} alone, {} Hz sine, {:.1f} mm/s peak velocity ({:.3f} mm), {} cycles\n",
                         j["scenario"].get<std::string>(), j["test"]["damper"].get<std::string>(),
                         mo["frequency_hz"].get<double>(), mo["velocity_amplitude_mm_s"].get<double>(),
                         mo["amplitude_mm"].get<double>(), mo["cycles"].get<int>());
    }
    out += fmt::format("stop: {} at {:.3f} s\n", j["stop"]["reason"].get<std::string>(), j["stop"]["time_s"].get<double>());
    out += fmt::format("peak damper force [kN]    {:>8.2f}\n", j["peaks"]["damper_force_kN"].get<double>());
    if (j.contains("damper") && j["damper"].contains("steady_force_N")) {
      const auto& d = j["damper"];
      out += fmt::format("steady force [N]          {:>8.1f}   (v > 0: {:.1f}, v < 0: {:.1f}){}\n",
                         d["steady_force_N"].get<double>(), d["steady_force_up_N"].get<double>(),
                         d["steady_force_down_N"].get<double>(),
                         d.contains("temperature_C") ? fmt::format("  at {:.1f} °C", d["temperature_C"].get<double>()) : "");
    }
    if (j.contains("equivalent_damping_N_s_per_m"))
      out += fmt::format("energy per cycle [J]      {:>8.1f}   equivalent damping [kN*s/m] {:.2f}\n",
                         j["energy_per_cycle_J"].get<double>(), j["equivalent_damping_N_s_per_m"].get<double>() / 1e3);
    else if (j.contains("energy_per_cycle_J"))
      out += fmt::format("energy per cycle [J]      {:>8.1f}\n", j["energy_per_cycle_J"].get<double>());
    return out;
  }
  if (j.value("kind", "hybrid") == "rail_hil") {
    auto d = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : std::nan(""); };
    const auto& t = j["tracking"];
    const auto& c = j["carbody"];
    out += fmt::format("{}: rail-vehicle HIL, specimen {} at {:.1f} °C, inverse {}, {} Hz, {:.2f} s\n",
                       j["scenario"].get<std::string>(), j["test"]["specimen"].get<std::string>(),
                       j["temperature_C"].get<double>(), j["inverse"].get<std::string>(), j["rate_hz"].get<double>(),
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
  if (j.value("kind", "hybrid") == "rotor_rtds") {
    out += fmt::format("{}: rotor RTDS, specimen {}, numerical damper {}, actuator {}, {} Hz, {:.2f} s\n",
                       j["scenario"].get<std::string>(), j["test"]["specimen"].get<std::string>(),
                       j["test"]["numerical_damper"].get<std::string>(), j["test"]["actuator"].get<std::string>(),
                       j["rate_hz"].get<double>(), j["duration_s"].get<double>());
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
                           sp["critical_delay_s"].get<double>() * 1e3,
                           sp.value("limiting_slope", std::string("?")),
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
    out += fmt::format("stop: {} at {:.3f} s\n", j["stop"]["reason"].get<std::string>(), j["stop"]["time_s"].get<double>());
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
    if (j.contains("scan")) {
      const auto& sc = j["scan"];
      out += "compensator scan (Eq. 20):\n";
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
    }
    out += fmt::format("compute: {:.3f} s wall\n", j["timing"]["wall_s"].get<double>());
    return out;
  }
  auto arr = [](const nlohmann::json& a, int digits) {
    std::string s;
    for (const auto& v : a) s += fmt::format("  {:>8.{}f}", v.get<double>(), digits);
    return s;
  };
  out += fmt::format("{}: control={} setup={} rate={} Hz duration={:.2f} s\n",
                     j["scenario"].get<std::string>(), j["control"].get<std::string>(),
                     j["setup"].get<std::string>(), j["rate_hz"].get<double>(),
                     j["duration_s"].get<double>());
  const auto& e = j["excitation"];
  out += fmt::format("excitation: {} (PGA {:.3f} g)\n", e["description"].get<std::string>(), e["pga_g"].get<double>());
  out += fmt::format("stop: {} at {:.3f} s\n", j["stop"]["reason"].get<std::string>(), j["stop"]["time_s"].get<double>());
  const auto& p = j["peaks"];
  out += fmt::format("peak drift [mm]         {}\n", arr(p["drift_mm"], 1));
  out += fmt::format("peak abs accel [g]      {}\n", arr(p["abs_accel_g"], 3));
  out += fmt::format("peak damper force [kN]    {:>8.1f}\n", p["damper_force_kN"].get<double>());
  if (j.contains("tracking")) {
    const auto& t = j["tracking"];
    out += "tracking:";
    for (const auto& [k, v] : t.items())
      if (v.is_number()) out += fmt::format(" {}={:.2f}", k, v.get<double>());
    out += "\n";
  }
  out += LiveParametersChanged(j);
  const auto& tm = j["timing"];
  out += fmt::format("compute: {:.3f} s wall, {:.0f} steps/s\n", tm["wall_s"].get<double>(), tm["steps_per_s"].get<double>());
  return out;
}

}  // namespace rths::scenario
