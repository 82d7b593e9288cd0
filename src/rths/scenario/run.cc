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
#include "rths/scenario/kinds.h"
#include "rths/scenario/modes.h"
#include "rths/scenario/rig_config.h"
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
  const Kind& kind = KindOf(s);
  if (!RunsIn(kind, o.mode)) {
    std::string modes;
    for (std::size_t i = 0; i < kind.modes.size(); ++i)
      modes += (i == 0 ? "" : i + 1 == kind.modes.size() ? " or " : ", ") + kind.modes[i];
    const std::string runs = DescribeKinds([&](const Kind& k) { return RunsIn(k, o.mode); });
    throw ConfigError::At(s.path, "kind", fmt::format("\"{}\"", s.root["kind"].value_or(std::string())),
                          fmt::format("--mode {} runs {}; this kind runs in {} mode", o.mode, runs, modes));
  }
  return kind.run(s, o);
}

namespace {

// The live view's controls: the operator stop and, with a controller, `current_scale` and the
// controller's live gains (control/controller.h: each declared with its design value as the
// initial value and bound, so the controller reads it once per Update).
void DeclareLiveParameters(hybrid::HybridTest& test, control::Controller* c, runtime::ParameterRegistry& params) {
  if (!c) return;
  test.SetCurrentScale(params.Add("current_scale", "1",
                                  "multiplier on the controller's current command (1: as designed; 0: passive-off)",
                                  1.0, 0.0, 2.0));
  for (const control::LiveGain& g : c->live_gains())
    c->BindGain(g.name, params.Add(g.name, g.unit, g.description, g.design, g.min, g.max));
}

// summary.json `test` and `excitation`.
void TestAndExcitationJson(const TestInfo& info, const hybrid::HybridTest& test, nlohmann::json& j) {
  j["test"] = {{"integrator", info.integrator},
               {"damper", info.damper},
               {"actuator", info.actuator},
               {"compensation", info.compensation},
               {"damper_substeps", test.parts().damper_substeps},
               {"interface_scaling",
                {{"displacement", test.parts().scaling.displacement}, {"force", test.parts().scaling.force}}}};
  // The seed-000 parts a building test may take: the first-order inverse's model and the γ blend.
  if (info.compensation == "first_order_inverse")
    j["test"]["compensator_model"] = {
        {"gain_1_s", info.compensator_gain_1_s},
        {"pole_1_s", info.compensator_pole_1_s},
        {"identified", info.identified},
        {"r_squared", info.identified ? nlohmann::json(info.identification_r_squared) : nlohmann::json(nullptr)}};
  if (!info.numerical_damper.empty())
    j["gamma"] = {{"numerical_damper", info.numerical_damper},
                  {"start_s", info.gamma_start_s},
                  {"ramp_s", info.gamma_ramp_s},
                  {"full_s", info.gamma_start_s + info.gamma_ramp_s}};
  j["excitation"] = {{"source", info.excitation_source},
                     {"file", info.excitation_file},
                     {"description", info.excitation_description},
                     {"pga_g", info.excitation_pga_g},
                     {"record_dt_s", info.excitation_dt_s},
                     {"resample", info.resample}};
}

// summary.json `tracking` of a test with a transfer system: J1..J3, and J4..J9 against the
// reference run with setup = "sim" (o.reference, not after a signal or an operator stop).
nlohmann::json HybridTracking(const Scenario& s, const RunOptions& o, const hybrid::HybridTest& test,
                              const structures::LinearMdof& st, const Recording& judged, const hybrid::StopInfo& stop) {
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
  nlohmann::json t;
  // A test stopped within its first steps has too short a record for the criteria (J1 needs
  // 51 samples, J1_refined 50 ms); that is reported, never turned into a bad-input error.
  try {
    // J4..J9 need the seed-002 layout: three floors, the interface displacement −Gᵀx = x1.
    const int floors = st.n();
    bool floor1_interface = floors == 3;
    for (int i = 0; floor1_interface && i < floors; ++i)
      floor1_interface = st.InterfaceDisplacement(Eigen::VectorXd::Unit(floors, i)) == (i == 0 ? 1.0 : 0.0);
    t = Tracking(judged, ref ? &ref->recording() : nullptr, floor1_interface, test.parts().scaling.displacement,
                 test.parts().time.dt());
  } catch (const ConfigError& e) {
    t = {{"note", std::string("tracking criteria not computed: ") + e.what()}};
  }
  if (ref) t["reference_stop"] = std::string(ref->stop().reason);
  return t;
}

}  // namespace

RunResult RunScenario(const Scenario& s, BuiltTest built, const RunOptions& o) {
  const TestInfo info = built.info;
  const hybrid::BuildingSubstructure* building = built.building;
  control::Controller* controller = built.controller;
  hybrid::GammaBlend* blend = built.blend;
  const int floors = building->structure().n();
  const bool has_damper = built.parts.damper != nullptr;
  const bool has_ts = built.parts.actuator != nullptr;
  const auto steps = built.parts.steps;
  hybrid::HybridTest test(std::move(built.parts));
  test.WatchStopFlag(o.stop_flag);
  RemoteLab* remote = ConnectLab(test, o, info.rate_hz);
  runtime::ParameterRegistry params;
  if (o.live) DeclareLiveParameters(test, controller, params);
  if (o.live && blend) DeclareLiveGamma(*blend, params);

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
  TestAndExcitationJson(info, test, j);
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
  if (has_ts) j["tracking"] = HybridTracking(s, o, test, building->structure(), judged, stop);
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
  runtime::RemoveOldRunFile(sj);
  std::ofstream f(sj);
  f << r.summary.dump(2) << "\n";
  f.close();
  if (!f) throw std::runtime_error(fmt::format("{}: error writing the summary", sj));
  r.files.insert(r.files.begin(), sj);
}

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

std::string FormatSummary(const nlohmann::json& j) {
  const Kind* kind = FindKind(j.value("kind", "hybrid"));
  return (kind ? *kind : Kinds().back()).format_summary(j);
}

std::string FormatHybridSummary(const nlohmann::json& j) {
  std::string out;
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
