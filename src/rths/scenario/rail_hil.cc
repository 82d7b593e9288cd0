#include "rths/scenario/rail_hil.h"

#include "rths/scenario/failsafe_keys.h"
#include "rths/dampers/force_envelope.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>

#include "rths/actuators/first_order_delay_actuator.h"
#include "rths/core/error.h"
#include "rths/core/units.h"
#include "rths/excitation/track_irregularity.h"
#include "rths/inverse/model_file.h"
#include "rths/runtime/parameters.h"
#include "rths/runtime/signal_files.h"
#include "rths/scenario/build.h"
#include "rths/scenario/modes.h"
#include "rths/scenario/table_reader.h"

namespace rths::scenario {
namespace fs = std::filesystem;
namespace {

std::string Resolve(const Scenario& s, const std::string& name) {
  fs::path p(name);
  if (p.is_absolute()) return p.string();
  return (fs::path(s.dir) / p).lexically_normal().string();
}

double Rms(std::span<const double> x, std::size_t i0) {
  if (x.size() <= i0) return std::nan("");
  double s = 0;
  for (std::size_t i = i0; i < x.size(); ++i) s += x[i] * x[i];
  return std::sqrt(s / static_cast<double>(x.size() - i0));
}

double PeakAbs(std::span<const double> x) {
  double m = 0;
  for (double v : x) m = std::max(m, std::abs(v));
  return m;
}

// Seed 003 Table 5 (κ at 45, 31, 20 °C).
double SeedKappa(const std::string& inverse, double t) {
  const std::map<int, double> lookup{{45, 0.786}, {31, 0.751}, {20, 0.709}};
  const std::map<int, double> tf{{45, 0.861}, {31, 0.856}, {20, 0.857}};
  const auto& m = inverse == "lookup" ? lookup : tf;
  auto it = m.find(static_cast<int>(std::lround(t)));
  return it != m.end() && std::abs(t - it->first) < 1e-9 ? it->second : std::nan("");
}

}  // namespace

bool IsRailHil(const Scenario& s) {
  auto k = s.root["kind"].value<std::string>();
  return k && *k == "rail_hil";
}

RailHilSetup ReadRailHil(const Scenario& scen) {
  RailHilSetup c;
  c.scenario = scen;
  Scenario& s = c.scenario;
  TableReader r(&s.root, s.path, "");
  r.String("name", "");
  r.String("description", "");
  r.String("kind", "rail_hil", {"rail_hil"});
  c.rate_hz = r.Number("rate_hz", 1000.0, 100.0, 100000.0);
  c.duration_s = r.Number("duration_s", 30.0, 1e-2, 36000.0);
  c.settle_s = r.Number("settle_s", 2.0, 0.0, 36000.0);
  if (c.settle_s >= c.duration_s)
    throw ConfigError::At(s.path, "settle_s", fmt::format("{}", c.settle_s),
                          fmt::format("must be below duration_s ({})", c.duration_s));
  c.inverse = r.String("inverse", "tf_bpnn", {"lookup", "tf_bpnn"});
  const std::string lookup_file = r.String("lookup_model", "../data/inverse/lookup_table_bmm_45C.json");
  const std::string tf_file = r.String("tf_bpnn_model", "../data/inverse/tf_bpnn_bmm_45C.json");
  const std::string key = c.inverse == "lookup" ? "lookup_model" : "tf_bpnn_model";
  const std::string& file = c.inverse == "lookup" ? lookup_file : tf_file;
  c.inverse_file = Resolve(s, file);
  if (!fs::exists(c.inverse_file))
    throw ConfigError::At(s.path, key, fmt::format("\"{}\"", file),
                          fmt::format("model file not found (looked for {})", c.inverse_file));
  c.temperature_C = r.Number("temperature_C", 45.0, -40.0, 120.0);

  // Specimen: [damper], default the BMM; the top-level temperature_C is its fluid temperature.
  {
    auto* t = s.root["damper"].as_table();
    if (!t) {
      if (s.root.contains("damper"))
        throw ConfigError::At(s.path, "damper", "(not a table)", "must be a table");
      s.root.insert("damper", toml::table{});
      t = s.root["damper"].as_table();
    }
    if (!t->contains("model")) t->insert("model", "bmm");
    const auto model = (*t)["model"].value<std::string>();
    if (t->contains("temperature_C"))
      throw ConfigError::At(s.path, "damper.temperature_C", "(set)",
                            "use the top-level temperature_C of a rail_hil scenario");
    if (model && *model == "bmm") {
      t->insert_or_assign("temperature_C", c.temperature_C);
    } else if (r.Has("temperature_C")) {
      throw ConfigError::At(s.path, "temperature_C", fmt::format("{}", c.temperature_C),
                            fmt::format("only the bmm specimen has a temperature (damper.model = \"{}\")",
                                        model.value_or("?")));
    }
    BuildDamper(s, TableReader(t, s.path, "damper"), &c.specimen_model, &c.specimen_substeps);
    c.specimen_parameters =
        (*t)["parameters"].value<std::string>().value_or(c.specimen_model == "bmm" ? "seed003_documented" : "");
    r.Accept("damper");
  }

  auto tr = r.Sub("track");
  c.track_input = tr.String("input", "sweep", {"sweep", "fra"});
  c.sweep_f0_hz = tr.Number("f0_hz", 1.5, 0.0, 1000.0);
  c.sweep_f1_hz = tr.Number("f1_hz", 2.0, 0.0, 1000.0);
  c.sweep_amplitude_m = tr.Number("amplitude_mm", 4.0, 0.0, 1000.0) * 1e-3;
  c.fra.seed = static_cast<std::uint64_t>(tr.Integer("seed", 1, 0, std::int64_t{1} << 53));
  c.fra.lowpass_hz = tr.Number("lowpass_hz", 15.0, 0.0, 1e4);
  tr.CheckUnknown();

  auto ve = r.Sub("vehicle");
  c.vehicle = structures::Seed003RailVehicle();
  c.vehicle.speed = ve.Number("speed_km_h", 150.0, 1e-3, 1000.0) / 3.6;
  // The ×6 of seed 003 Sec. 4.2 is the loop's interface scale (hybrid/loop_parts.h, InterfaceScaling), not the
  // vehicle's: the key keeps its place in [vehicle] (users' files name it so).
  c.scaling.force = ve.Number("force_scale", 6.0, 0.0, 1e6);
  ve.CheckUnknown();
  c.vehicle.Validate(s.path, "vehicle");

  auto sk = r.Sub("skyhook");
  c.skyhook.c_sky = sk.Number("c_sky_N_s_per_m", 7e4, 0.0, 1e9);
  c.skyhook.highpass_hz = sk.Number("highpass_hz", 0.05, 1e-6, 1e3);
  c.skyhook.highpass_order = static_cast<int>(sk.Integer("highpass_order", 2, 1, 2));
  c.skyhook.max_force = sk.Number("max_force_N", 0.0, 0.0, 1e9);
  sk.CheckUnknown();
  c.skyhook.Validate(s.path, "skyhook");

  auto sv = r.Sub("servo");
  c.servo_model = sv.String("model", "first_order_delay", {"first_order_delay", "none"});
  c.servo_tau_s = sv.Number("tau_ms", 5.0, 1e-3, 1e4) * 1e-3;
  c.servo_delay_s = sv.Number("delay_ms", 2.0, 0.0, 1e4) * 1e-3;
  sv.CheckUnknown();

  auto se = r.Sub("sensors");
  c.load_cell_noise_N = se.Number("load_cell_noise_N", 1.0, 0.0, 1e6);
  c.accelerometer_noise_m_s2 = se.Number("accelerometer_noise_m_s2", 0.005, 0.0, 1e3);
  c.noise_seed = static_cast<std::uint64_t>(se.Integer("seed", 1, 0, std::int64_t{1} << 53));
  se.CheckUnknown();

  auto cc = r.Sub("current_controller");
  c.current_controller.supply_voltage = cc.Number("supply_V", c.current_controller.supply_voltage, 1e-3, 1e4);
  c.current_controller.min_duty = cc.Number("min_duty", c.current_controller.min_duty, -1.0, 0.0);
  // The time unit of the seed's I and ΔI (control/fuzzy_pi_current.h): 1 s reads them per second
  // (no overshoot), 1e-3 per millisecond (the Fig. 9 overshoot, docs/validation.md).
  c.current_controller.integral_time_unit =
      cc.Number("integral_time_unit_s", c.current_controller.integral_time_unit, 1e-6, 1.0);
  cc.CheckUnknown();
  c.current_controller.Validate(s.path, "current_controller");
  auto co = r.Sub("coil");
  c.coil.resistance = co.Number("resistance_ohm", c.coil.resistance, 1e-6, 1e6);
  c.coil.inductance = co.Number("inductance_H", c.coil.inductance, 1e-9, 1e3);
  co.CheckUnknown();
  // Failsafe, damper side: no limits unless the scenario gives the rig's (the seed gives none);
  // the tracking and oscillation watches with their defaults. The track's band: the top of the
  // sweep, or the FRA alignment's low-pass.
  auto fsr = r.Sub("failsafe");
  auto& fc = c.failsafe;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  fc.stroke_m = fsr.Number("stroke_mm", kInf, 1e-3, kInf) * units::kMm;
  fc.velocity_mps = fsr.Number("velocity_mm_s", kInf, 1e-3, kInf) * units::kMm;
  fc.force_N = fsr.Number("force_kN", kInf, 1e-6, kInf) * units::kKN;
  fc.response_floor_m = kInf;  // no structural response is watched here
  ReadFailsafeGrowthKeys(fsr, fc, /*with_response=*/false);
  const double band = c.track_input == "sweep" ? std::max(c.sweep_f0_hz, c.sweep_f1_hz) : c.fra.lowpass_hz;
  ReadFailsafeWatchKeys(fsr, fc, band, c.rate_hz, fc.force_N);
  fsr.CheckUnknown();
  r.CheckUnknown();
  // Everything that can fail is checked here: the inverse model file and the loop parts.
  (void)c.MakeParts();
  return c;
}

namespace {

// y_r at t_n = n dt, n = 0..steps: the linear sweep of seed 003 or the FRA alignment.
std::vector<double> MakeTrack(const RailHilSetup& c, double dt, Tick steps) {
  std::vector<double> track(static_cast<std::size_t>(steps) + 1);
  if (c.track_input == "sweep") {
    const double T = c.duration_s;
    for (std::size_t i = 0; i < track.size(); ++i) {
      const double t = dt * static_cast<double>(i);
      track[i] = c.sweep_amplitude_m *
                 std::sin(2 * std::numbers::pi * (c.sweep_f0_hz * t + 0.5 * (c.sweep_f1_hz - c.sweep_f0_hz) * t * t / T));
    }
  } else {
    auto spec = c.fra;
    spec.dt = dt;
    spec.duration = c.duration_s;
    spec.speed = c.vehicle.speed;
    auto tr = excitation::SynthesizeAlignment(spec);
    for (std::size_t i = 0; i < track.size(); ++i) track[i] = i < tr.y_r.size() ? tr.y_r[i] : 0.0;
  }
  return track;
}

// The rail test's names of the loop's interface channels (docs/scenarios.md, its signals.h5 lists).
hybrid::LoopChannels RailChannels() {
  hybrid::LoopChannels ch;
  ch.target = {"d_target", "damper stroke target y_c - y_f"};
  ch.command = {};
  ch.measured = {"d", "damper stroke achieved by the servo motor"};
  ch.velocity = {"d_dot", "damper stroke rate achieved by the servo motor"};
  ch.force_true = {"f_specimen", "true specimen rod force"};
  ch.force_measured = {"f_measured", "load-cell rod force (damper side, before the x6)"};
  ch.coil_current = {};
  ch.safe_ramp = {};
  return ch;
}

// Accelerometer → skyhook → inverse model → fuzzy PI current loop (seed 003 Fig. 12).
std::unique_ptr<hybrid::SkyhookChain> MakeSkyhookChain(const RailHilSetup& c, double dt, RailHilSetup::Built& b) {
  hybrid::SkyhookChainParts ch;
  actuators::SensorParams acc;
  acc.noise_sigma = c.accelerometer_noise_m_s2;
  acc.seed = c.noise_seed + 1;
  ch.accelerometer = std::make_unique<actuators::DisplacementSensor>(acc);
  ch.skyhook = std::make_unique<control::Skyhook>(c.skyhook, dt);
  ch.inverse = inverse::LoadInverseModel(c.inverse_file, dt);
  if (ch.inverse->name() != c.inverse)
    throw ConfigError::At(c.scenario.path, c.inverse == "lookup" ? "lookup_model" : "tf_bpnn_model",
                          fmt::format("\"{}\"", c.inverse_file),
                          fmt::format("holds a {} model, not {}", ch.inverse->name(), c.inverse));
  ch.current_loop = std::make_unique<control::CurrentLoop>(c.current_controller, c.coil, dt);
  ch.scaling = c.scaling;
  b.skyhook = ch.skyhook.get();
  b.inverse = ch.inverse.get();
  return std::make_unique<hybrid::SkyhookChain>(std::move(ch));
}

}  // namespace

// `rths lab` for this kind: the servo motor, the specimen and the load cell (the skyhook chain
// stays on the model side).
LabRig RailHilLabRig(const Scenario& s) { return PartsLabRig(ReadRailHil(s).MakeParts().parts); }

RailHilSetup::Built RailHilSetup::MakeParts() const {
  const TimeBase time(rate_hz);
  const double dt = 1.0 / rate_hz;
  const auto steps = static_cast<Tick>(std::llround(duration_s * rate_hz));
  Built b;
  hybrid::TestParts& p = b.parts;
  p.substructure = std::make_unique<hybrid::RailSubstructure>(std::make_unique<structures::RailVehicleLateral>(vehicle, dt),
                                                              MakeTrack(*this, dt, steps));
  if (servo_model == "first_order_delay") {
    actuators::FirstOrderDelayActuator::Params sp;
    sp.tau = servo_tau_s;
    sp.delay = servo_delay_s;
    p.actuator = std::make_unique<actuators::FirstOrderDelayActuator>(sp, dt);
  }
  p.failsafe = failsafe;
  p.scaling = scaling;
  std::string model;
  p.damper = BuildDamper(scenario, TableReader(scenario.root["damper"].as_table(), scenario.path, "damper"), &model,
                         &p.damper_substeps);
  actuators::LoadCellParams lc;
  lc.sensor.noise_sigma = load_cell_noise_N;
  lc.sensor.seed = noise_seed;
  p.load_cell = std::make_unique<hybrid::ForceSensorOf<actuators::LoadCell>>(actuators::LoadCell(lc));
  p.semi_active = MakeSkyhookChain(*this, dt, b);
  p.time = time;
  p.steps = steps;
  p.safe_ramp_s = 0.0;  // the rail test stops at a trip (the servo holds on its own)
  p.channels = RailChannels();
  return b;
}

namespace {

// Table 5 beyond Eq. (21) (issue 12 item 2), over the samples from i0 on, damper side:
//   feasible band: what the specimen can give at the measured stroke rate ḋ between 0 A and the
//     inverse model's highest current — the quasi-static envelope of a fresh specimen at the
//     test's temperature (dampers/force_envelope.h, 21 rates over ±max|ḋ|);
//   kappa_feasible = Eq. (21) with F_d clipped to that band (what an exact inverse could reach:
//     isolates the inverse model from the damper's limits);
//   feasible_fraction = share of samples whose F_d lies in the band (the off-state friction and
//     yield force is its floor: a desired force below it is not reachable either);
//   dissipative_fraction = share with F_d of the sign of ḋ (or zero): the quadrant condition of
//     semi-active control alone, without the damper's force levels;
//   r2 = 1 − Σ(F_m − F_d)² / Σ(F_d − mean F_d)², the standard R² of F_m as a prediction of F_d
//     (Eq. 21 normalizes by the variance of F_m instead).
struct FeasibleTracking {
  double kappa_feasible = std::nan(""), feasible_fraction = std::nan(""), dissipative_fraction = std::nan("");
  double r2 = std::nan(""), i_high = 1.0;
};

FeasibleTracking TrackFeasible(const RailHilSetup& c, const Recording& rec, std::size_t i0, double i_high) {
  FeasibleTracking r;
  auto fm = rec.data(rec.Find("f_measured")), fd = rec.data(rec.Find("f_desired")), vd = rec.data(rec.Find("d_dot"));
  const std::size_t n = std::min({fm.size(), fd.size(), vd.size()});
  if (n < i0 + 2) return r;
  double v_max = 1e-3;
  for (std::size_t i = i0; i < n; ++i) v_max = std::max(v_max, std::abs(vd[i]));
  std::string model;
  int substeps = 1;
  auto specimen = BuildDamper(c.scenario, TableReader(c.scenario.root["damper"].as_table(), c.scenario.path, "damper"),
                              &model, &substeps);
  r.i_high = i_high;
  const auto env = dampers::MakeForceEnvelope(*specimen, 1.05 * v_max, 21, 0.0, r.i_high, 1e-4, 0.1);
  std::vector<double> clipped(fd.begin(), fd.end());
  std::size_t inside = 0, dissipative = 0;
  for (std::size_t i = i0; i < n; ++i) {
    const auto [lo, hi] = env.At(vd[i]);
    clipped[i] = std::clamp(fd[i], lo, hi);
    if (clipped[i] == fd[i]) ++inside;
    if (fd[i] * vd[i] >= 0) ++dissipative;
  }
  r.dissipative_fraction = static_cast<double>(dissipative) / static_cast<double>(n - i0);
  r.kappa_feasible = hybrid::TrackingIndex(fm, clipped, i0).kappa;
  r.feasible_fraction = static_cast<double>(inside) / static_cast<double>(n - i0);
  double mean = 0, se = 0, sv = 0;
  for (std::size_t i = i0; i < n; ++i) mean += fd[i];
  mean /= static_cast<double>(n - i0);
  for (std::size_t i = i0; i < n; ++i) {
    se += (fm[i] - fd[i]) * (fm[i] - fd[i]);
    sv += (fd[i] - mean) * (fd[i] - mean);
  }
  r.r2 = sv > 0 ? 1.0 - se / sv : std::nan("");
  return r;
}

}  // namespace

RunResult RunRailHil(const Scenario& s, const RunOptions& o) {
  const RailHilSetup c = ReadRailHil(s);
  auto t0 = std::chrono::steady_clock::now();
  RailHilSetup::Built built = c.MakeParts();
  const auto steps = static_cast<std::uint64_t>(built.parts.steps);
  const inverse::InverseModel* inverse = built.inverse;
  // The live view's controls: the operator stop and the skyhook gain `c_sky`.
  runtime::ParameterRegistry params;
  if (o.live)
    built.skyhook->BindGain(params.Add("c_sky", "N s/m",
                                       "skyhook gain C_sky of Eq. (20): desired force = C_sky x carbody velocity estimate",
                                       c.skyhook.c_sky, 0.0, std::max(10.0 * c.skyhook.c_sky, 1e5)));
  hybrid::HybridTest test(std::move(built.parts));
  test.WatchStopFlag(o.stop_flag);
  RemoteLab* remote = ConnectLab(test, o, c.rate_hz);  // --mode lab: the servo and specimen in `rths lab`
  // Virtual (as fast as possible) or realtime (paced by the clock, journal, live view).
  StepLoop loop(o, s, c.rate_hz, test.recording(), o.live ? LiveHooksFor(test, &params) : LiveHooks{});
  loop.Run([&] { return test.Step(); }, [&](const char* why) { test.RequestStop(why); },
                                           test.capacity(), steps);
  if (remote) remote->Close();
  const hybrid::StopInfo stop = test.stop();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Recording& rec = test.recording();
  auto ch = [&](const char* n) { return rec.data(rec.Find(n)); };
  const auto i0 = static_cast<std::size_t>(std::llround(c.settle_s * c.rate_hz));
  const auto tk = hybrid::TrackingIndex(ch("f_measured"), ch("f_desired"), i0);
  const auto vk = hybrid::TrackingIndex(ch("v_c"), ch("v_c_hat"), i0);

  RunResult res;
  res.summary = SummaryHeader(s, "rail_hil", o.mode);
  nlohmann::json& j = res.summary;
  j["rate_hz"] = c.rate_hz;
  j["duration_s"] = c.duration_s;
  j["inverse"] = c.inverse;
  j["inverse_model_file"] = c.inverse_file;
  j["temperature_C"] = c.temperature_C;
  j["test"] = {{"specimen", c.specimen_model}, {"specimen_parameters", c.specimen_parameters},
               {"specimen_substeps", c.specimen_substeps},
               {"servo", c.servo_model}, {"servo_tau_ms", c.servo_tau_s * 1e3}, {"servo_delay_ms", c.servo_delay_s * 1e3},
               {"force_scale", c.scaling.force}, {"speed_km_h", c.vehicle.speed * 3.6},
               {"c_sky_N_s_per_m", c.skyhook.c_sky}};
  j["track"] = c.track_input == "sweep"
                   ? nlohmann::json{{"input", "sweep"}, {"f0_hz", c.sweep_f0_hz}, {"f1_hz", c.sweep_f1_hz},
                                    {"amplitude_mm", c.sweep_amplitude_m * 1e3}}
                   : nlohmann::json{{"input", "fra"}, {"seed", c.fra.seed}, {"lowpass_hz", c.fra.lowpass_hz}};
  j["stop"] = {{"reason", std::string(stop.reason)}, {"time_s", stop.time_s}};
  j["failsafe"] = FailsafeSummary(test.parts().failsafe, test.failsafe_watch());
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  const double seed_kappa = SeedKappa(c.inverse, c.temperature_C);
  const FeasibleTracking ft = TrackFeasible(c, rec, i0, inverse->i_max());
  j["tracking"] = {{"kappa", num(tk.kappa)}, {"rmse_N", num(tk.rmse)}, {"window_start_s", c.settle_s},
                   {"samples", tk.samples}, {"seed_003_kappa", num(seed_kappa)},
                   {"kappa_feasible", num(ft.kappa_feasible)}, {"feasible_fraction", num(ft.feasible_fraction)},
                   {"dissipative_fraction", num(ft.dissipative_fraction)},
                   {"r2", num(ft.r2)}, {"feasible_current_A", {0.0, ft.i_high}},
                   {"desired_force_rms_N", num(Rms(ch("f_desired"), i0))},
                   {"measured_force_rms_N", num(Rms(ch("f_measured"), i0))}};
  j["carbody"] = {{"velocity_rms_m_s", num(Rms(ch("v_c"), i0))},
                  {"velocity_estimate_rms_m_s", num(Rms(ch("v_c_hat"), i0))},
                  {"velocity_estimate_r2", num(vk.kappa)},
                  {"acceleration_rms_m_s2", num(Rms(ch("a_c"), i0))}};
  j["peaks"] = {{"desired_force_N", PeakAbs(ch("f_desired"))}, {"measured_force_N", PeakAbs(ch("f_measured"))},
                {"current_command_A", PeakAbs(ch("i_cmd"))}, {"current_A", PeakAbs(ch("i_coil"))},
                {"stroke_mm", PeakAbs(ch("d")) * 1e3}, {"carbody_disp_mm", PeakAbs(ch("y_c")) * 1e3}};
  j["timing"] = {{"wall_s", wall}, {"steps_per_s", wall > 0 ? static_cast<double>(rec.size()) / wall : 0.0}};
  if (remote) j["lab"] = LabJson(remote->client().stats(), o.lab);
  res.exit_code = stop.reason == "completed" ? 0 : 3;

  runtime::SignalFileInfo sfi{s.name, c.rate_hz,
                              {{"kind", "rail_hil"}, {"mode", o.mode}, {"stop_reason", std::string(stop.reason)},
                               {"scenario_file", s.path}}};
  loop.Report(j, sfi);
  WriteRunFiles(o, rec, sfi, res);
  loop.FinishJournal(std::string(stop.reason), o.write_signals && !o.out_dir.empty());
  return res;
}

TableResult RunRailHilTable(const std::string& path, const std::vector<Vary>& varies,
                            const std::vector<std::string>& common, const TableOptions& o) {
  const std::vector<Variant> variants = CrossProduct(varies);
  std::vector<Scenario> scenarios;
  for (const auto& var : variants) {  // validate all before running any
    scenarios.push_back(LoadVariant(path, common, var));
    ReadRailHil(scenarios.back());
  }
  TableResult res;
  nlohmann::json rows = nlohmann::json::array();
  res.csv = "";
  for (const auto& v : varies) res.csv += v.key + ",";
  res.csv += "inverse,temperature_C,kappa,rmse_N,seed_003_kappa,velocity_rms_m_s,acceleration_rms_m_s2,stop_reason,"
             "kappa_feasible,feasible_fraction,r2\n";
  res.text = fmt::format("{:<40}{:>8}{:>10}{:>12}{:>14}{:>16}{:>16}{:>12}{:>8}\n", "variant", "T [C]", "kappa", "RMSE [N]",
                         "seed kappa", "v_c rms [mm/s]", "kappa_feasible", "feasible %", "r2");
  for (std::size_t i = 0; i < variants.size(); ++i) {
    const std::string label = VariantLabel(variants[i]);
    if (o.stop_flag && o.stop_flag->load()) {
      res.exit_code = 3;
      break;
    }
    RunOptions ro;
    ro.out_dir = o.out_dir.empty() ? "" : (fs::path(o.out_dir) / label).string();
    ro.write_signals = o.write_signals;
    ro.stop_flag = o.stop_flag;
    if (o.progress) ro.progress = [&, label](double f) { o.progress(label, f); };
    RunResult r = RunRailHil(scenarios[i], ro);
    if (r.exit_code != 0) res.exit_code = 3;
    const auto& sj = r.summary;
    auto d = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : std::nan(""); };
    nlohmann::json row = {{"label", label}, {"inverse", sj["inverse"]}, {"temperature_C", sj["temperature_C"]},
                          {"tracking", sj["tracking"]}, {"carbody", sj["carbody"]}, {"stop", sj["stop"]}};
    row["variant"] = nlohmann::json::object();
    for (const auto& [k, val] : variants[i]) row["variant"][k] = Unquote(val);
    rows.push_back(row);
    const auto& t = sj["tracking"];
    res.text += fmt::format("{:<40}{:>8.1f}{:>10.3f}{:>12.1f}{:>14}{:>16.3f}{:>16.3f}{:>12.1f}{:>8.3f}{}\n", label,
                            sj["temperature_C"].get<double>(), d(t["kappa"]), d(t["rmse_N"]),
                            t["seed_003_kappa"].is_number() ? fmt::format("{:.3f}", d(t["seed_003_kappa"])) : "--",
                            d(sj["carbody"]["velocity_rms_m_s"]) * 1e3, d(t["kappa_feasible"]),
                            100.0 * d(t["feasible_fraction"]), d(t["r2"]),
                            sj["stop"]["reason"] == "completed" ? "" : " !");
    for (const auto& [k, val] : variants[i]) res.csv += Unquote(val) + ",";
    res.csv += fmt::format("{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{},{:.6g},{:.6g},{:.6g}\n",
                           sj["inverse"].get<std::string>(), sj["temperature_C"].get<double>(), d(t["kappa"]),
                           d(t["rmse_N"]), d(t["seed_003_kappa"]), d(sj["carbody"]["velocity_rms_m_s"]),
                           d(sj["carbody"]["acceleration_rms_m_s2"]), sj["stop"]["reason"].get<std::string>(),
                           d(t["kappa_feasible"]), d(t["feasible_fraction"]), d(t["r2"]));
  }
  res.json = {{"scenario", path}, {"kind", "rail_hil"}, {"rows", rows}};
  if (!o.out_dir.empty()) {
    fs::create_directories(o.out_dir);
    for (const auto& [name, text] : {std::pair<std::string, std::string>{"table.json", res.json.dump(2) + "\n"},
                                     {"table.csv", res.csv}, {"table.txt", res.text}}) {
      std::ofstream f(fs::path(o.out_dir) / name);
      f << text;
      f.close();
      if (!f) throw std::runtime_error(((fs::path(o.out_dir) / name).string()) + ": error writing the table");
    }
  }
  return res;
}

}  // namespace rths::scenario
