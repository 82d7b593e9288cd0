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
#include "rths/compensation/lehigh_inverse_compensation.h"
#include "rths/control/semi_active.h"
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

namespace {

// Top-level keys: rate, duration, the semi-active chain and the inverse model (its file is checked
// whichever chain runs: the defaults name shipped files).
void ReadRunKeys(TableReader& r, RailHilSetup& c) {
  const Scenario& s = c.scenario;
  r.String("name", "");
  r.String("description", "");
  r.String("kind", "rail_hil", {"rail_hil"});
  c.rate_hz = r.Number("rate_hz", 1000.0, 100.0, 100000.0);
  c.duration_s = r.Number("duration_s", 30.0, 1e-2, 36000.0);
  c.settle_s = r.Number("settle_s", 2.0, 0.0, 36000.0);
  if (c.settle_s >= c.duration_s)
    throw ConfigError::At(s.path, "settle_s", fmt::format("{}", c.settle_s),
                          fmt::format("must be below duration_s ({})", c.duration_s));
  c.control = r.String("control", "skyhook", {"skyhook", "clipped_optimal", "passive_off", "passive_on"});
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
}

// Specimen: [damper], default the BMM; the top-level temperature_C is its fluid temperature.
void ReadSpecimen(TableReader& r, RailHilSetup& c) {
  Scenario& s = c.scenario;
  auto* t = s.root["damper"].as_table();
  if (!t) {
    if (s.root.contains("damper")) throw ConfigError::At(s.path, "damper", "(not a table)", "must be a table");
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

// [track] and [vehicle] (with the interface's scales).
void ReadTrackAndVehicle(TableReader& r, RailHilSetup& c) {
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
  // The ×6 of seed 003 Sec. 4.2 and the stroke scale are the loop's interface scales
  // (hybrid/loop_parts.h, InterfaceScaling), not the vehicle's: the keys keep their place in
  // [vehicle] (users' files name force_scale so).
  c.scaling.force = ve.Number("force_scale", 6.0, 0.0, 1e6);
  c.scaling.displacement = ve.Number("stroke_scale", 1.0, 1e-6, 1e6);
  ve.CheckUnknown();
  c.vehicle.Validate(c.scenario.path, "vehicle");
}

// [skyhook] and [clipped_optimal]: the parameters of both chains are checked whichever runs.
void ReadControllers(TableReader& r, RailHilSetup& c) {
  auto sk = r.Sub("skyhook");
  c.skyhook.c_sky = sk.Number("c_sky_N_s_per_m", 7e4, 0.0, 1e9);
  c.skyhook.highpass_hz = sk.Number("highpass_hz", 0.05, 1e-6, 1e3);
  c.skyhook.highpass_order = static_cast<int>(sk.Integer("highpass_order", 2, 1, 2));
  c.skyhook.max_force = sk.Number("max_force_N", 0.0, 0.0, 1e9);
  sk.CheckUnknown();
  c.skyhook.Validate(c.scenario.path, "skyhook");

  auto co = r.Sub("clipped_optimal");
  const std::string file = co.String("design", "../data/compositions/rail_mr200kn_lehigh.toml");
  c.max_current_A = co.Number("max_current_A", 2.5, 1e-6, 100.0);
  co.CheckUnknown();
  if (c.control != "clipped_optimal") return;
  c.clipped_design_file = Resolve(c.scenario, file);
  if (!fs::exists(c.clipped_design_file))
    throw ConfigError::At(c.scenario.path, "clipped_optimal.design", fmt::format("\"{}\"", file),
                          fmt::format("design file not found (looked for {})", c.clipped_design_file));
  toml::table design;
  try {
    design = toml::parse_file(c.clipped_design_file);
  } catch (const toml::parse_error& e) {
    throw ConfigError::At(c.scenario.path, "clipped_optimal.design", fmt::format("\"{}\"", file),
                          fmt::format("not a TOML file: {}", e.description()));
  }
  // The [lqg] table of the design file (scripts/compositions/rail_mr200kn_scales.py writes it);
  // the vehicle, the force scale and the period are this test's.
  TableReader lq(design["lqg"].as_table(), c.clipped_design_file, "lqg");
  c.lqg.accel_weight = lq.RequiredNumber("accel_weight", 1e-300, 1e300);
  c.lqg.force_weight = lq.RequiredNumber("force_weight", 1e-300, 1e300);
  c.lqg.accelerometer_noise = lq.RequiredNumber("accelerometer_noise_m_s2", 1e-300, 1e300);
  c.lqg.stroke_noise = lq.RequiredNumber("stroke_noise_m", 1e-300, 1e300);
}

// [servo]: the transfer system between the vehicle's stroke and the specimen.
void ReadServo(TableReader& r, RailHilSetup& c) {
  auto sv = r.Sub("servo");
  c.servo_model = sv.String("model", "first_order_delay", {"first_order_delay", "lehigh", "none"});
  c.servo_tau_s = sv.Number("tau_ms", 5.0, 1e-3, 1e4) * 1e-3;
  c.servo_delay_s = sv.Number("delay_ms", 2.0, 0.0, 1e4) * 1e-3;
  if (c.servo_model == "lehigh") {
    for (const char* k : {"tau_ms", "delay_ms"})
      if (sv.Has(k))
        sv.Fail(k, "is set by the Lehigh actuator (seed 002 Eq. 17-18, actuators::LehighActuatorParams)");
    const auto lp = actuators::LehighActuatorParams();
    c.servo_tau_s = lp.tau;
    c.servo_delay_s = lp.delay;
  }
  c.compensation = sv.String("compensation", "none", {"none", "lehigh_inverse"});
  c.alpha_delay_s = sv.Number("alpha_delay_ms", 29.0 / 1.024, 1e-3, 1e4) * 1e-3;
  if (c.servo_model == "none") c.compensation = "none";  // direct coupling: command = target
  sv.CheckUnknown();
}

// [sensors], [current_controller] and [coil] (the skyhook chain's current loop).
void ReadSensorsAndCurrentLoop(TableReader& r, RailHilSetup& c) {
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
  c.current_controller.Validate(c.scenario.path, "current_controller");
  auto co = r.Sub("coil");
  c.coil.resistance = co.Number("resistance_ohm", c.coil.resistance, 1e-6, 1e6);
  c.coil.inductance = co.Number("inductance_H", c.coil.inductance, 1e-9, 1e3);
  co.CheckUnknown();
}

// Failsafe, damper side: no limits unless the scenario gives the rig's (the seed gives none);
// the tracking and oscillation watches with their defaults. The track's band: the top of the
// sweep, or the FRA alignment's low-pass.
void ReadRailFailsafe(TableReader& r, RailHilSetup& c) {
  auto fsr = r.Sub("failsafe");
  auto& fc = c.failsafe;
  fc.stroke_m = fsr.Number("stroke_mm", kInf, 1e-3, kInf) * units::kMm;
  fc.velocity_mps = fsr.Number("velocity_mm_s", kInf, 1e-3, kInf) * units::kMm;
  fc.force_N = fsr.Number("force_kN", kInf, 1e-6, kInf) * units::kKN;
  fc.response_floor_m = kInf;  // no structural response is watched here
  ReadFailsafeGrowthKeys(fsr, fc, /*with_response=*/false);
  const double band = c.track_input == "sweep" ? std::max(c.sweep_f0_hz, c.sweep_f1_hz) : c.fra.lowpass_hz;
  ReadFailsafeWatchKeys(fsr, fc, band, c.rate_hz, fc.force_N);
  fsr.CheckUnknown();
}

}  // namespace

RailHilSetup ReadRailHil(const Scenario& scen) {
  RailHilSetup c;
  c.scenario = scen;
  TableReader r(&c.scenario.root, c.scenario.path, "");
  ReadRunKeys(r, c);
  ReadSpecimen(r, c);
  ReadTrackAndVehicle(r, c);
  ReadControllers(r, c);
  ReadServo(r, c);
  ReadSensorsAndCurrentLoop(r, c);
  ReadRailFailsafe(r, c);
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

// The rail test's names of the loop's interface channels (docs/scenarios.md, its signals.h5
// lists). The skyhook chain records its current loop's i_coil; with a controller chain the
// specimen's own current driver is the lab's coil current.
hybrid::LoopChannels RailChannels(bool skyhook) {
  hybrid::LoopChannels ch;
  ch.target = {"d_target", "damper stroke target y_c - y_f"};
  ch.command = {};
  ch.measured = {"d", "damper stroke achieved by the servo motor"};
  ch.velocity = {"d_dot", "damper stroke rate achieved by the servo motor"};
  ch.force_true = {"f_specimen", "true specimen rod force"};
  ch.force_measured = {"f_measured", "load-cell rod force (damper side, before the x6)"};
  ch.coil_current = skyhook ? hybrid::ChannelName{} : hybrid::ChannelName{"i_coil", "specimen coil current (its own current driver)"};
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
  // The fuzzy PI current loop drives a specimen without a driver of its own (the BMM); the 200 kN
  // tanh damper has its own (dampers/current_driver.h) and takes the current command as it is.
  if (c.specimen_model != "mr_tanh")
    ch.current_loop = std::make_unique<control::CurrentLoop>(c.current_controller, c.coil, dt);
  ch.scaling = c.scaling;
  b.skyhook = ch.skyhook.get();
  b.inverse = ch.inverse.get();
  return std::make_unique<hybrid::SkyhookChain>(std::move(ch));
}

// The sensors a controller chain reads (y = [a_c, d]), as a part around the rail substructure.
// The vehicle's step holds the force of t_k (zero-order hold), so after Predict its acceleration
// is the one at t_{k+1} under the OLD force; the loop then measures the new rod force F_{k+1},
// which acts on the carbody from t_{k+1} on and is the force in the controller's y. An
// accelerometer on the carbody reads the acceleration under the force acting at that instant,
//   a_c(t_{k+1}+) = (−k_s d_{k+1} − s F_{k+1}) / m_c = carbody_acceleration() − s ΔF / m_c,
// which is the measurement model of control/rail_clipped_optimal.h (a_c with the F of y). This
// part computes it after Correct (RailVehicleLateral::Accelerations with the corrected force)
// and adds the accelerometer's noise; every other method is the rail substructure's, so the
// recorded a_c channel and the skyhook chain's accelerometer (seed 003) are unchanged.
class ForceConsistentRailSensors final : public hybrid::Substructure {
 public:
  ForceConsistentRailSensors(std::unique_ptr<hybrid::RailSubstructure> rail, double noise_m_s2, std::uint64_t seed)
      : rail_(std::move(rail)), accelerometer_(actuators::SensorParams{noise_m_s2, 0, 0.0, seed}) {}
  void DeclareChannels(Recording& rec) override {
    rail_->DeclareChannels(rec);
    ch_ = rec.Add("a_c_sensed", "m/s^2", "carbody acceleration the controller reads: under the force of t_k+ (its y), with the accelerometer's noise");
  }
  void Reset() override {
    rail_->Reset();
    accelerometer_.Reset();
    a_sensed_ = accelerometer_.Measure(0.0);  // at rest
  }
  Tick excitation_steps() const noexcept override { return rail_->excitation_steps(); }
  void Predict(Tick k) noexcept override { rail_->Predict(k); }
  Motion target() const noexcept override { return rail_->target(); }
  void Correct(Tick k, double force) noexcept override {
    rail_->Correct(k, force);
    const auto& v = rail_->vehicle();
    // The carbody row of M⁻¹(B u − C v − K y) does not involve y_r.
    a_sensed_ = accelerometer_.Measure(v.Accelerations(v.state().y, v.state().v, 0.0, -force)(0));
  }
  int n_sensed() const noexcept override { return rail_->n_sensed(); }
  void Sense(std::span<double> y) const noexcept override {
    rail_->Sense(y);
    y[0] = a_sensed_;
  }
  double response() const noexcept override { return rail_->response(); }
  bool healthy() const noexcept override { return rail_->healthy(); }
  void Record(Recording& rec, Tick k) const noexcept override {
    rail_->Record(rec, k);
    rec.Set(ch_, a_sensed_);
  }

 private:
  std::unique_ptr<hybrid::RailSubstructure> rail_;
  actuators::DisplacementSensor accelerometer_;
  double a_sensed_ = 0.0;
  int ch_ = -1;
};

// The transfer system of [servo]: seed 003's emulated servo motor, the Lehigh actuator of seed 002
// (the building's constructors: actuators::LehighActuatorParams, LehighInverseCompensation), or
// none (direct coupling).
void MakeTransferSystem(const RailHilSetup& c, double dt, hybrid::TestParts& p) {
  if (c.servo_model == "none") return;
  actuators::FirstOrderDelayActuator::Params sp;
  if (c.servo_model == "lehigh") {
    sp = actuators::LehighActuatorParams();
  } else {
    sp.tau = c.servo_tau_s;
    sp.delay = c.servo_delay_s;
  }
  p.actuator = std::make_unique<actuators::FirstOrderDelayActuator>(sp, dt);
  if (c.compensation == "lehigh_inverse")
    p.compensator = std::make_unique<compensation::LehighInverseCompensation>(
        std::max(1.0, compensation::LehighInverseCompensation::AlphaAtRate(c.rate_hz, c.alpha_delay_s)));
}

// The controller of a ControllerChain: the rail clipped-optimal LQG (its weights from the design
// file, the vehicle, the interface's force scale and the period this test's) or a passive current.
std::unique_ptr<control::Controller> MakeRailController(const RailHilSetup& c, double dt) {
  if (c.control == "passive_off") return std::make_unique<control::PassiveController>("passive_off", 0.0);
  if (c.control == "passive_on") return std::make_unique<control::PassiveController>("passive_on", c.max_current_A);
  control::RailLqgSpec spec = c.lqg;
  spec.vehicle = c.vehicle;
  spec.force_scale = c.scaling.force;
  spec.dt = dt;
  return control::MakeRailClippedOptimal(spec, c.max_current_A);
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
  auto rail = std::make_unique<hybrid::RailSubstructure>(std::make_unique<structures::RailVehicleLateral>(vehicle, dt),
                                                         MakeTrack(*this, dt, steps));
  MakeTransferSystem(*this, dt, p);
  p.failsafe = failsafe;
  p.scaling = scaling;
  std::string model;
  p.damper = BuildDamper(scenario, TableReader(scenario.root["damper"].as_table(), scenario.path, "damper"), &model,
                         &p.damper_substeps);
  actuators::LoadCellParams lc;
  lc.sensor.noise_sigma = load_cell_noise_N;
  lc.sensor.seed = noise_seed;
  p.load_cell = std::make_unique<hybrid::ForceSensorOf<actuators::LoadCell>>(actuators::LoadCell(lc));
  if (control == "skyhook") {
    p.substructure = std::move(rail);
    p.semi_active = MakeSkyhookChain(*this, dt, b);
  } else {
    // A controller on y = [a_c, d, F_m]: its accelerometer reads a_c with the force in y.
    p.substructure = std::make_unique<ForceConsistentRailSensors>(std::move(rail), accelerometer_noise_m_s2,
                                                                  noise_seed + 1);
    auto controller = MakeRailController(*this, dt);
    b.controller = controller.get();
    p.semi_active = std::make_unique<hybrid::ControllerChain>(std::move(controller), p.substructure->n_sensed());
  }
  p.time = time;
  p.steps = steps;
  p.safe_ramp_s = 0.0;  // the rail test stops at a trip (the servo holds on its own)
  p.channels = RailChannels(control == "skyhook");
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

FeasibleTracking TrackFeasible(const RailHilSetup& c, const Recording& rec, std::span<const double> fd, std::size_t i0,
                               double i_high) {
  FeasibleTracking r;
  auto fm = rec.data(rec.Find("f_measured")), vd = rec.data(rec.Find("d_dot"));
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

namespace {

// A recorded channel, or none (the chains record different channels).
std::span<const double> Channel(const Recording& rec, const char* name) {
  const auto c = rec.Find(name);
  return c < 0 ? std::span<const double>{} : rec.data(c);
}

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// The live view's controls: the operator stop and the skyhook gain `c_sky`, or a controller's
// `current_scale` and live gains (control/controller.h).
void DeclareRailLive(const RailHilSetup& c, hybrid::HybridTest& test, RailHilSetup::Built& built,
                     runtime::ParameterRegistry& params) {
  if (built.skyhook)
    built.skyhook->BindGain(params.Add("c_sky", "N s/m",
                                       "skyhook gain C_sky of Eq. (20): desired force = C_sky x carbody velocity estimate",
                                       c.skyhook.c_sky, 0.0, std::max(10.0 * c.skyhook.c_sky, 1e5)));
  if (!built.controller) return;
  test.SetCurrentScale(params.Add("current_scale", "1",
                                  "multiplier on the controller's current command (1: as designed; 0: passive-off)",
                                  1.0, 0.0, 2.0));
  for (const control::LiveGain& g : built.controller->live_gains())
    built.controller->BindGain(g.name, params.Add(g.name, g.unit, g.description, g.design, g.min, g.max));
}

// summary.json `composition` (only for a test with a part seed 003 does not have): the chain,
// the interface's scales, the transfer system, and the interface's tracking — the achieved
// stroke d against its target d_target (damper side), as Eq. (21) does for the force.
nlohmann::json CompositionJson(const RailHilSetup& c, const Recording& rec, std::size_t i0) {
  const auto d = Channel(rec, "d"), dt = Channel(rec, "d_target");
  const auto st = hybrid::TrackingIndex(d, dt, i0);
  double peak_err = 0;
  for (std::size_t i = i0; i < std::min(d.size(), dt.size()); ++i) peak_err = std::max(peak_err, std::abs(d[i] - dt[i]));
  nlohmann::json j = {{"control", c.control},
                      {"stroke_scale", c.scaling.displacement},
                      {"force_scale", c.scaling.force},
                      {"servo", c.servo_model},
                      {"compensation", c.compensation},
                      {"stroke_tracking",
                       {{"kappa", Num(st.kappa)}, {"rmse_mm", Num(st.rmse * 1e3)}, {"peak_error_mm", peak_err * 1e3},
                        {"target_rms_mm", Num(Rms(dt, i0) * 1e3)}}},
                      {"peaks", {{"damper_force_kN", PeakAbs(Channel(rec, "f_specimen")) * 1e-3},
                                 {"stroke_mm", PeakAbs(d) * 1e3}}}};
  if (c.compensation == "lehigh_inverse") j["alpha_delay_ms"] = c.alpha_delay_s * 1e3;
  if (c.control == "clipped_optimal") j["design_file"] = c.clipped_design_file;
  if (c.control != "skyhook") j["max_current_A"] = c.control == "passive_off" ? 0.0 : c.max_current_A;
  return j;
}

// summary.json `tracking`, `carbody` and `peaks` (the desired force is the skyhook chain's
// f_desired or the controller's f_des, damper side).
void RailResultJson(const RailHilSetup& c, const Recording& rec, std::size_t i0, double i_high, nlohmann::json& j) {
  auto ch = [&](const char* n) { return Channel(rec, n); };
  const auto fd = c.control == "skyhook" ? ch("f_desired") : ch("f_des");
  const auto tk = hybrid::TrackingIndex(ch("f_measured"), fd, i0);
  const auto vk = hybrid::TrackingIndex(ch("v_c"), ch("v_c_hat"), i0);
  // Table 5 is the seed's test: its skyhook chain on the BMM specimen.
  const double seed_kappa =
      c.control == "skyhook" && c.specimen_model == "bmm" ? SeedKappa(c.inverse, c.temperature_C) : std::nan("");
  const FeasibleTracking ft = TrackFeasible(c, rec, fd, i0, i_high);
  j["tracking"] = {{"kappa", Num(tk.kappa)}, {"rmse_N", Num(tk.rmse)}, {"window_start_s", c.settle_s},
                   {"samples", tk.samples}, {"seed_003_kappa", Num(seed_kappa)},
                   {"kappa_feasible", Num(ft.kappa_feasible)}, {"feasible_fraction", Num(ft.feasible_fraction)},
                   {"dissipative_fraction", Num(ft.dissipative_fraction)},
                   {"r2", Num(ft.r2)}, {"feasible_current_A", {0.0, ft.i_high}},
                   {"desired_force_rms_N", Num(Rms(fd, i0))},
                   {"measured_force_rms_N", Num(Rms(ch("f_measured"), i0))}};
  j["carbody"] = {{"velocity_rms_m_s", Num(Rms(ch("v_c"), i0))},
                  {"velocity_estimate_rms_m_s", Num(Rms(ch("v_c_hat"), i0))},
                  {"velocity_estimate_r2", Num(vk.kappa)},
                  {"acceleration_rms_m_s2", Num(Rms(ch("a_c"), i0))}};
  j["peaks"] = {{"desired_force_N", PeakAbs(fd)}, {"measured_force_N", PeakAbs(ch("f_measured"))},
                {"current_command_A", PeakAbs(ch("i_cmd"))}, {"current_A", PeakAbs(ch("i_coil"))},
                {"stroke_mm", PeakAbs(ch("d")) * 1e3}, {"carbody_disp_mm", PeakAbs(ch("y_c")) * 1e3}};
  if (c.composed()) j["composition"] = CompositionJson(c, rec, i0);
}

}  // namespace

RunResult RunRailHil(const Scenario& s, const RunOptions& o) {
  const RailHilSetup c = ReadRailHil(s);
  auto t0 = std::chrono::steady_clock::now();
  RailHilSetup::Built built = c.MakeParts();
  const auto steps = static_cast<std::uint64_t>(built.parts.steps);
  // The feasible band's top current: the inverse model's highest, or the controller's i_max.
  const double i_high = built.inverse ? built.inverse->i_max() : c.max_current_A;
  hybrid::HybridTest test(std::move(built.parts));
  runtime::ParameterRegistry params;
  if (o.live) DeclareRailLive(c, test, built, params);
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
  const auto i0 = static_cast<std::size_t>(std::llround(c.settle_s * c.rate_hz));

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
  RailResultJson(c, rec, i0, i_high, j);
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
