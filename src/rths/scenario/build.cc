#include "rths/scenario/build.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <optional>

#include "rths/actuators/first_order_delay_actuator.h"
#include "rths/actuators/limits.h"
#include "rths/actuators/rig_actuator.h"
#include "rths/actuators/sensors.h"
#include "rths/actuators/servo_hydraulic_actuator.h"
#include "rths/compensation/adaptive_time_series.h"
#include "rths/compensation/first_order_inverse.h"
#include "rths/compensation/lehigh_inverse_compensation.h"
#include "rths/compensation/model_based_ff_fb.h"
#include "rths/compensation/no_compensation.h"
#include "rths/compensation/polynomial_extrapolation.h"
#include "rths/control/make_controller.h"
#include "rths/core/error.h"
#include "rths/core/units.h"
#include "rths/dampers/bmm_damper.h"
#include "rths/dampers/hyperbolic_tangent.h"
#include "rths/dampers/hydraulic_damper.h"
#include "rths/dampers/linear_viscous.h"
#include "rths/dampers/piecewise_linear_relief.h"
#include "rths/dampers/spencer_bouc_wen.h"
#include "rths/excitation/ground_acceleration.h"
#include "rths/analysis/spectrum.h"
#include "rths/scenario/failsafe_keys.h"
#include "rths/excitation/record_reader.h"
#include "rths/excitation/resample.h"
#include "rths/excitation/synthetic.h"
#include "rths/matlab/records.h"
#include "rths/integrators/structural_integrator.h"
#include "rths/scenario/damper_params.h"
#include "rths/scenario/rig_config.h"
#include "rths/scenario/table_reader.h"

namespace rths::scenario {
namespace {

namespace fs = std::filesystem;
using units::kKN;
using units::kMm;

std::vector<std::string> IntegratorNames() {
  return {"rk4", "exact_zoh", "exact_foh", "newmark", "cr", "kr_alpha"};
}

// Resolves a file key relative to the scenario's directory (absolute paths as they are).
std::string ResolveRelative(const Scenario& s, const std::string& name) {
  fs::path p(name);
  if (p.is_absolute()) return p.string();
  return (fs::path(s.dir) / p).lexically_normal().string();
}

// --- excitation --------------------------------------------------------------------------------

// [excitation.synthetic]: the Kanai–Tajimi (Clough–Penzien) synthetic ground motion's keys.
excitation::SyntheticSpec ReadSyntheticSpec(TableReader syn) {
  excitation::SyntheticSpec spec;
  spec.seed = static_cast<std::uint64_t>(syn.Integer("seed", 1940, 0, std::numeric_limits<std::int64_t>::max()));
  spec.duration = syn.Number("duration_s", 40.0, 1.0, 3600.0);
  spec.dt = syn.Number("dt_s", 0.005, 1e-5, 0.1);
  spec.pga = syn.Number("pga_g", 0.35, 1e-4, 10.0) * units::kStandardGravity;
  spec.omega_g = syn.Number("omega_g", spec.omega_g, 0.1, 1000.0);
  spec.zeta_g = syn.Number("zeta_g", spec.zeta_g, 0.01, 5.0);
  spec.high_pass = syn.Bool("high_pass", spec.high_pass);
  spec.omega_f = syn.Number("omega_f", spec.omega_f, 0.01, 1000.0);
  spec.zeta_f = syn.Number("zeta_f", spec.zeta_f, 0.01, 5.0);
  std::string env = syn.String("envelope", "trapezoidal_exponential", {"trapezoidal_exponential", "saragoni_hart", "constant"});
  spec.envelope.shape = env == "saragoni_hart" ? excitation::EnvelopeShape::kSaragoniHart
                        : env == "constant"    ? excitation::EnvelopeShape::kConstant
                                               : excitation::EnvelopeShape::kTrapezoidalExponential;
  spec.envelope.rise_time = syn.Number("rise_time_s", spec.envelope.rise_time, 0.0, 3600.0);
  spec.envelope.plateau_end = syn.Number("plateau_end_s", spec.envelope.plateau_end, 0.0, 3600.0);
  spec.envelope.decay_rate = syn.Number("decay_rate", spec.envelope.decay_rate, 0.0, 100.0);
  syn.CheckUnknown();
  return spec;
}

// The record keys of [excitation] (record, format, units, dt or dt_s, and for format = "mat" the
// variables).
struct RecordKeys {
  std::optional<std::string> record, variable, time_variable;
  std::string format, units;
  std::optional<double> dt;
};
RecordKeys ReadRecordKeys(TableReader& ex) {
  RecordKeys k;
  k.record = ex.OptionalString("record");
  k.format = ex.String("format", "auto", {"auto", "two_column", "one_column", "at2", "mat"});
  k.units = ex.String("units", "g", {"g", "m/s2"});
  k.dt = ex.OptionalNumber("dt", 1e-6, 10.0);
  // dt_s: the same as dt (the unit in the name, as elsewhere); not both.
  if (auto dt_s = ex.OptionalNumber("dt_s", 1e-6, 10.0)) {
    if (k.dt) ex.Fail("dt_s", "give dt or dt_s, not both");
    k.dt = dt_s;
  }
  // format = "mat": the variables of a MATLAB .mat file (matlab/records.h).
  k.variable = ex.OptionalString("variable");
  k.time_variable = ex.OptionalString("time_variable");
  if (k.format != "mat") {
    if (k.variable) ex.Fail("variable", "is for format = \"mat\" only");
    if (k.time_variable) ex.Fail("time_variable", "is for format = \"mat\" only");
  }
  return k;
}

// The recorded ground motion: the file found (scenario directory, data/ground_motions,
// RTHS_DATA_PATH, current directory), read in its format and units, scaled.
excitation::GroundMotion LoadRecord(const Scenario& s, const RecordKeys& k, double scale, TestInfo& info) {
  if (!k.record) {
    throw ConfigError::At(
        s.path, "excitation.record", "",
        "is required when excitation.source = \"record\" (a file found in the scenario's "
        "directory, the repository's data/ground_motions, RTHS_DATA_PATH or the "
        "current directory)");
  }
  excitation::RecordSpec rs;
  try {
    rs.path = excitation::FindDataFile(*k.record, s.dir).string();
  } catch (const ConfigError& e) {
    std::string m = e.what();
    auto pos = m.find("data file not found");
    throw ConfigError::At(s.path, "excitation.record", fmt::format("\"{}\"", *k.record),
                          pos == std::string::npos ? m : m.substr(pos));
  }
  rs.units = excitation::ParseAccelUnits(k.units, s.path + ": excitation.units");
  rs.dt = k.dt.value_or(0.0);
  rs.scale = scale;
  rs.scenario_dir = s.dir;
  excitation::GroundMotion gm;
  if (k.format == "mat") {
    matlab::MatGroundMotionSpec ms;
    ms.path = rs.path;
    ms.variable = k.variable.value_or("ag");
    ms.time_variable = k.time_variable.value_or("");
    ms.dt = rs.dt;
    ms.units = rs.units;
    ms.scale = scale;
    gm = matlab::ReadGroundMotionMat(ms);
  } else {
    rs.format = excitation::ParseRecordFormat(k.format, s.path + ": excitation.format");
    gm = excitation::ReadGroundMotion(rs);
  }
  info.excitation_file = rs.path;
  info.excitation_description = fmt::format("{} ({} samples, dt {} s), resampled by {}", rs.path,
                                            gm.accel.size(), gm.dt, info.resample);
  return gm;
}

excitation::GroundMotion ReadExcitation(const Scenario& s, TableReader ex, TestInfo& info) {
  info.excitation_source = ex.String("source", "record", {"record", "synthetic"});
  info.resample = ex.String("resample", "cubic", {"cubic", "cubic_natural", "linear"});
  const double scale = ex.Number("scale", 1.0, -1e3, 1e3);
  if (scale == 0.0) ex.Fail("scale", "must not be 0");
  const excitation::SyntheticSpec spec = ReadSyntheticSpec(ex.Sub("synthetic"));
  const RecordKeys keys = ReadRecordKeys(ex);
  ex.CheckUnknown();

  excitation::GroundMotion gm;
  if (info.excitation_source == "synthetic") {
    excitation::ValidateSyntheticSpec(spec);
    gm = excitation::GenerateSynthetic(spec);
    for (double& a : gm.accel) a *= scale;
    gm.pga *= std::abs(scale);
    info.excitation_description = fmt::format(
        "synthetic Kanai-Tajimi ground motion (seed {}, omega_g {} rad/s, zeta_g {}, {} s, PGA {:.3f} g)",
        spec.seed, spec.omega_g, spec.zeta_g, spec.duration, gm.pga / units::kStandardGravity);
  } else {
    gm = LoadRecord(s, keys, scale, info);
  }
  info.excitation_pga_g = gm.pga / units::kStandardGravity;
  info.excitation_dt_s = gm.dt;
  return gm;
}

// --- damper ------------------------------------------------------------------------------------

// The BMM's documented parameter set (damper.parameters of a model = "bmm" damper).
constexpr const char* kBmmDocumented = "seed003_documented";

// Every documented [damper] key (docs/scenarios.md), whichever model reads it.
constexpr const char* kDamperKeys[] = {"model", "parameters", "substeps", "c_N_s_per_m", "k_N_per_m",
                                       "c1_N_s_per_m", "c2_N_s_per_m", "critical_velocity_m_s",
                                       "fluid_stiffness_N_per_m", "temperature_C", "field_time_constant_s"};

}  // namespace

std::unique_ptr<dampers::Damper> BuildDamper(const Scenario& s, TableReader d, std::string* model_name,
                                             int* substeps) {
  // A damper table may keep the settings of models not in use (like the lab tables); they are
  // still checked for type and range.
  for (const char* k : kDamperKeys) d.Accept(k);
  d.OptionalString("parameters");
  d.OptionalNumber("c_N_s_per_m", 0, 1e12);
  d.OptionalNumber("k_N_per_m", 0, 1e12);
  d.OptionalNumber("c1_N_s_per_m", 1e-6, 1e12);
  d.OptionalNumber("c2_N_s_per_m", 1e-6, 1e12);
  d.OptionalNumber("critical_velocity_m_s", 1e-9, 100.0);
  d.OptionalNumber("fluid_stiffness_N_per_m", 1e-6, 1e15);
  d.OptionalNumber("temperature_C", -60.0, 200.0);
  d.OptionalNumber("field_time_constant_s", 0.0, 10.0);
  *model_name = d.String("model", "mr_tanh",
                         {"mr_tanh", "bmm", "spencer_bouc_wen", "linear_viscous", "hydraulic_baseline",
                          "hydraulic_refined", "hydraulic_semi_active", "piecewise_linear_relief"});
  *substeps = static_cast<int>(d.Integer("substeps", 1, 1, 1024));
  std::unique_ptr<dampers::Damper> out;
  if (*model_name == "mr_tanh") {
    auto file = d.OptionalString("parameters");
    dampers::MrTanhParams p;
    if (!file) {
      throw ConfigError::At(s.path, "damper.parameters", "",
                            "is required for model \"mr_tanh\": a parameter file such as "
                            "\"../data/dampers/mr200kn_tanh.toml\" (relative to the scenario)");
    }
    std::string path = ResolveRelative(s, *file);
    if (!fs::exists(path)) {
      throw ConfigError::At(s.path, "damper.parameters", fmt::format("\"{}\"", *file),
                            fmt::format("parameter file not found (looked for {})", path));
    }
    p = ReadMrTanhParams(path);
    out = std::make_unique<dampers::HyperbolicTangentDamper>(p);
  } else if (*model_name == "bmm") {
    // Seed 003 bi-plastic Bingham–Maxwell model (dampers/bmm_damper.h), command = coil current (A).
    // damper.parameters: "seed003_documented" (default: Table 1 + the identified averages) or a
    // BMM parameter file (relative to the scenario), e.g. the Fig. 9-calibrated set
    // "../data/dampers/bmm_seed003_fig9.toml".
    dampers::BmmParams bp = dampers::Seed003BmmParams();
    const auto file = d.OptionalString("parameters");
    if (file && *file != kBmmDocumented) {
      const std::string path = ResolveRelative(s, *file);
      if (!fs::exists(path)) {
        throw ConfigError::At(s.path, "damper.parameters", fmt::format("\"{}\"", *file),
                              fmt::format("BMM parameter file not found (looked for {})", path),
                              fmt::format("\"{}\" or a BMM parameter file such as "
                                          "\"../data/dampers/bmm_seed003_fig9.toml\" (relative to the scenario)",
                                          kBmmDocumented));
      }
      bp = ReadBmmParams(path);
    }
    bp.temperature_C = d.Number("temperature_C", bp.temperature_C, -60.0, 200.0);
    bp.field_time_constant = d.Number("field_time_constant_s", bp.field_time_constant, 0.0, 10.0);
    bp.Validate(s.path, "damper");
    out = std::make_unique<dampers::BmmDamper>(bp);
  } else if (*model_name == "spencer_bouc_wen") {
    auto p = dampers::Spencer1997Params();
    p.Validate(s.path);
    out = std::make_unique<dampers::SpencerBoucWenDamper>(p);
  } else if (*model_name == "hydraulic_baseline" || *model_name == "hydraulic_refined" ||
             *model_name == "hydraulic_semi_active") {
    // Seed 001 Sec. III.C with the documented representative lag-damper set (dampers/hydraulic_damper.cc).
    const dampers::LagDamperSpec spec = dampers::RepresentativeLagDamper();
    dampers::HydraulicDamperParams hp = *model_name == "hydraulic_baseline" ? dampers::MakeBaselineHydraulic(spec)
                                        : *model_name == "hydraulic_refined" ? dampers::MakeRefinedHydraulic(spec)
                                                                            : dampers::MakeSemiActiveHydraulic(spec);
    hp.Validate(s.path, "damper");
    out = std::make_unique<dampers::HydraulicDamper>(hp, *model_name);
  } else if (*model_name == "piecewise_linear_relief") {
    dampers::PiecewiseLinearReliefParams pp;
    pp.c1 = d.Number("c1_N_s_per_m", pp.c1, 1e-6, 1e12);
    pp.c2 = d.Number("c2_N_s_per_m", pp.c2, 1e-6, 1e12);
    pp.critical_velocity = d.Number("critical_velocity_m_s", pp.critical_velocity, 1e-9, 100.0);
    pp.fluid_stiffness = d.Number("fluid_stiffness_N_per_m", pp.fluid_stiffness, 1e-6, 1e15);
    out = std::make_unique<dampers::PiecewiseLinearRelief>(pp);
  } else {
    dampers::LinearViscousParams p;
    p.c = d.Number("c_N_s_per_m", 1e6, 0, 1e12);
    p.k = d.Number("k_N_per_m", 0, 0, 1e12);
    out = std::make_unique<dampers::LinearViscous>(p);
  }
  d.CheckUnknown();
  return out;
}

namespace {

// Equivalent viscous damping of a damper held at `current` under a sine of amplitude x_amp and
// frequency f: c_eq = W / (π ω X²) with W the energy dissipated over the second cycle (what a
// lab identifies before designing the Illinois compensator at that current).
double EquivalentDamping(dampers::Damper& d, double current, double x_amp, double f, double dt) {
  d.Reset();
  const double w = 2 * M_PI * f;
  const int n = static_cast<int>(std::lround(1.0 / (f * dt)));
  const double h = 1.0 / (f * n);
  Motion m0{0, x_amp * w};
  double work = 0, f_prev = 0;
  for (int k = 1; k <= 2 * n; ++k) {
    double t = k * h;
    Motion m1{x_amp * std::sin(w * t), x_amp * w * std::cos(w * t)};
    for (int j = 1; j <= 8; ++j) d.Advance(h / 8, Lerp(m0, m1, (j - 1) / 8.0), Lerp(m0, m1, j / 8.0), current);
    if (k > n) work += 0.5 * (f_prev + d.force()) * (m1.x - m0.x);
    f_prev = d.force();
    m0 = m1;
  }
  d.Reset();
  return std::max(0.0, work / (M_PI * w * x_amp * x_amp));
}

}  // namespace

const std::vector<std::string>& ControlNames() {
  static const std::vector<std::string> v = {"uncontrolled",   "passive_off",   "passive_on",
                                             "clipped_optimal_bang_bang", "clipped_optimal_force_tracking",
                                             "odbd_bang_bang", "odbd_force_tracking"};
  return v;
}

namespace {

const std::vector<std::string>& ActuatorNames() {
  static const std::vector<std::string> v = {"servo_hydraulic", "first_order_delay", "delay_constant", "rig"};
  return v;
}

const std::vector<std::string>& CompensationNames() {
  static const std::vector<std::string> v = {"none", "lehigh_inverse", "polynomial", "ats", "model_based_ff_fb",
                                             "first_order_inverse"};
  return v;
}

// [lab.NAME.servo_hydraulic]: the servo-hydraulic actuator's parameters (servo_hydraulic_actuator.h).
// With `required` (the actuator in use) every physical parameter must be given; otherwise the
// keys present are checked for type and range only.
actuators::ServoHydraulicParams ReadServoHydraulic(TableReader t, bool required) {
  actuators::ServoHydraulicParams p;
  auto num = [&](const char* key, double& field, double min, double max) {
    field = required ? t.RequiredNumber(key, min, max) : t.Number(key, field, min, max);
  };
  num("kp_per_m", p.kp, 1e-9, 1e9);
  p.ki = t.Number("ki_per_m_s", 0.0, 0.0, 1e9);
  p.kd = t.Number("kd_s_per_m", 0.0, 0.0, 1e9);
  num("valve_tau_s", p.tau_v, 1e-6, 10.0);
  num("flow_gain_m3_s", p.kq, 1e-9, 1e3);
  num("flow_pressure_m3_s_Pa", p.kc, 0.0, 1e-3);
  num("area_m2", p.area, 1e-7, 1e2);
  num("oil_volume_m3", p.volume, 1e-9, 1e2);
  num("bulk_modulus_Pa", p.beta, 1e3, 1e12);
  num("moving_mass_kg", p.mass, 1e-6, 1e7);
  num("piston_damping_N_s_per_m", p.damping, 0.0, 1e12);
  num("specimen_damping_N_s_per_m", p.specimen_damping0, 0.0, 1e12);
  num("specimen_damping_per_A_N_s_per_m", p.specimen_damping_per_amp, -1e12, 1e12);
  p.estimate_tangent = t.Bool("estimate_tangent", false);
  p.tangent_margin = t.Number("tangent_margin", p.tangent_margin, 1e-6, 1e6);
  p.tangent_max = t.Number("tangent_max_N_s_per_m", p.tangent_max, 1e-6, 1e15);
  p.max_substep = t.Number("max_substep_s", p.max_substep, 1e-9, 1.0);
  t.CheckUnknown();
  return p;
}

// The transfer system's operating limits and load cell of a lab table (all required when it is
// in use; checked for type and range otherwise).
struct LabLimits {
  double stroke = 0, velocity = 0, force = 0, load_cell = 0;  // m, m/s, N, N
};

LabLimits ReadLabLimits(TableReader& t, bool required) {
  auto num = [&](const char* key, double unit) {
    return (required ? t.RequiredNumber(key, 1e-6, 1e9) : t.Number(key, 1.0, 1e-6, 1e9)) * unit;
  };
  LabLimits l;
  l.stroke = num("stroke_mm", kMm);
  l.velocity = num("velocity_mm_s", kMm);
  l.force = num("force_kN", kKN);
  l.load_cell = num("load_cell_kN", kKN);
  return l;
}

// [lab.<name>.sensors]: the LVDT and the load cell. ADC ranges reach 10 % past the limits, so
// that the failsafe sees a limit crossing before the converter saturates (a clipped reading can
// never exceed the limit).
void ReadSensors(TableReader sen, double stroke, double load_cell, hybrid::TestParts& p) {
  actuators::SensorParams lvdt;
  lvdt.noise_sigma = sen.Number("lvdt_noise_mm", 0.005, 0.0, 100.0) * kMm;
  lvdt.adc_bits = static_cast<int>(sen.Integer("lvdt_bits", 16, 0, 32));
  lvdt.adc_range = sen.Number("lvdt_range_mm", 1.1 * stroke / kMm, 1e-3, 1e5) * kMm;
  lvdt.seed = static_cast<std::uint64_t>(sen.Integer("seed", 2, 0, std::numeric_limits<std::int64_t>::max()));
  actuators::LoadCellParams lc;
  lc.sensor.noise_sigma = sen.Number("load_cell_noise_kN", 0.1, 0.0, 1e4) * kKN;
  lc.sensor.adc_bits = static_cast<int>(sen.Integer("load_cell_bits", 16, 0, 32));
  lc.sensor.adc_range = sen.Number("load_cell_range_kN", 1.1 * load_cell / kKN, 1e-3, 1e6) * kKN;
  lc.sensor.seed = lvdt.seed + 1;
  sen.CheckUnknown();
  p.lvdt = std::make_unique<actuators::DisplacementSensor>(lvdt);
  p.load_cell = std::make_unique<hybrid::ForceSensorOf<actuators::LoadCell>>(actuators::LoadCell(lc));
}

// [lab.NAME.rig] and [lab.NAME.identification], gain_1_s, pole_1_s: checked for type and range
// (a lab table whose actuator is not the rig, or that is not in use).
void CheckRigKeys(TableReader& t) {
  if (t.Has("rig")) {
    auto rig = t.Sub("rig");
    ReadRigParams(rig, 0.07, 50e3, 0.5);
    rig.CheckUnknown();
  }
  if (t.Has("identification")) {
    auto id = t.Sub("identification");
    ReadRigSweep(id, 1e9);
    id.CheckUnknown();
  }
  t.OptionalNumber("gain_1_s", 1e-6, 1e7);
  t.OptionalNumber("pole_1_s", 1e-6, 1e7);
}

// Checks every documented key of a lab table whose transfer system is not built (the setup's
// own table with no damper, the other labs' tables): a lab table may keep the settings of parts
// it does not use at the moment, and they are still checked for type and range.
void CheckLabTable(TableReader& t) {
  t.String("integrator", "cr", IntegratorNames());
  t.String("actuator", "", ActuatorNames());
  t.String("compensation", "", CompensationNames());
  for (const char* k : {"tau_s", "delay_s", "alpha_delay_s"}) t.OptionalNumber(k, 0.0, 10.0);
  t.OptionalNumber("lead_s", 0.0, 1.0);
  t.Integer("order", 3, 1, 3);
  t.OptionalNumber("lowpass_hz", 0.0, 1e4);
  t.OptionalNumber("feedback_gain", 0.0, 100.0);
  t.OptionalNumber("blend_time_s", 0.0, 10.0);
  t.NumberArray("design_currents_A");
  t.OptionalNumber("design_amplitude_mm", 1e-3, 1e3);
  t.OptionalNumber("design_frequency_hz", 0.01, 100.0);
  ReadLabLimits(t, false);
  if (t.Has("servo_hydraulic")) ReadServoHydraulic(t.Sub("servo_hydraulic"), false);
  CheckRigKeys(t);
  if (t.Has("sensors")) {
    auto sen = t.Sub("sensors");
    for (const char* k : {"lvdt_noise_mm", "lvdt_range_mm", "load_cell_noise_kN", "load_cell_range_kN"})
      sen.OptionalNumber(k, 0.0, 1e6);
    sen.Integer("lvdt_bits", 16, 0, 32);
    sen.Integer("load_cell_bits", 16, 0, 32);
    sen.Integer("seed", 2, 0, std::numeric_limits<std::int64_t>::max());
    sen.CheckUnknown();
  }
  t.CheckUnknown();
}

// The actuator of a lab table; `shp` receives the servo-hydraulic parameters when it is one.
std::unique_ptr<actuators::Actuator> BuildActuator(TableReader& lab, const std::string& act, double dt, double rate_hz,
                                                   actuators::ServoHydraulicParams* shp) {
  if (act == "servo_hydraulic") {
    *shp = ReadServoHydraulic(lab.Sub("servo_hydraulic"), true);
    return std::make_unique<actuators::ServoHydraulicActuator>(*shp);
  }
  if (lab.Has("servo_hydraulic")) ReadServoHydraulic(lab.Sub("servo_hydraulic"), false);
  if (act == "first_order_delay") {
    actuators::FirstOrderDelayActuator::Params fp;
    fp.tau = lab.RequiredNumber("tau_s", 1e-6, 10.0);
    fp.delay = lab.RequiredNumber("delay_s", 0.0, 10.0);
    return std::make_unique<actuators::FirstOrderDelayActuator>(fp, dt);
  }
  const double alpha = lab.Number("alpha_delay_s", 29.0 / 1024.0, 1e-6, 10.0) * rate_hz;
  return std::make_unique<actuators::DelayConstantActuator>(std::max(1.0, alpha));
}

// The delay compensator of a lab table (model_based_ff_fb identifies its models on the
// servo-hydraulic actuator `shp` loaded by the damper at each design current).
std::unique_ptr<compensation::Compensator> BuildCompensator(TableReader& lab, const std::string& comp,
                                                            const std::string& act,
                                                            const actuators::ServoHydraulicParams& shp,
                                                            dampers::Damper& damper, double dt, double rate_hz) {
  if (comp == "none") return std::make_unique<compensation::NoCompensation>();
  if (comp == "lehigh_inverse") {
    const double alpha = lab.Number("alpha_delay_s", 29.0 / 1024.0, 1e-6, 10.0) * rate_hz;
    return std::make_unique<compensation::LehighInverseCompensation>(std::max(1.0, alpha));
  }
  if (comp == "polynomial")
    return std::make_unique<compensation::PolynomialExtrapolation>(
        dt, lab.Number("lead_s", 29.0 / 1024.0, 0.0, 1.0), static_cast<int>(lab.Integer("order", 3, 1, 3)));
  if (comp == "ats")
    return std::make_unique<compensation::AdaptiveTimeSeries>(dt, compensation::AdaptiveTimeSeries::Params{});
  if (act != "servo_hydraulic")
    lab.Fail("compensation", "model_based_ff_fb needs actuator = \"servo_hydraulic\" (its models are identified on it)");
  compensation::ModelBasedFfFb::Params mp;
  mp.lowpass_hz = lab.Number("lowpass_hz", mp.lowpass_hz, 0.0, 1e4);
  mp.feedback_gain = lab.Number("feedback_gain", mp.feedback_gain, 0.0, 100.0);
  mp.blend_time = lab.Number("blend_time_s", mp.blend_time, 0.0, 10.0);
  auto currents = lab.NumberArray("design_currents_A");
  if (currents.empty()) currents = {0.0, 2.5};
  const double amp = lab.Number("design_amplitude_mm", 5.0, 1e-3, 1e3) * kMm;
  const double freq = lab.Number("design_frequency_hz", 1.0, 0.01, 100.0);
  for (double i : currents) {
    double c = EquivalentDamping(damper, i, amp, freq, dt);
    mp.design.push_back({i, compensation::IdentifyServoHydraulicModel(shp, c, dt)});
  }
  return std::make_unique<compensation::ModelBasedFfFb>(dt, mp);
}

// What the lab side gives the failsafe: the stroke and velocity limits (the damper's and the
// actuator's) and the force limit (load-cell capacity, at most the actuator's force).
struct LabOutcome {
  actuators::Limits lim = actuators::kMrDamper200kNLimits;
  double force_capacity = 445e3;  // direct coupling: the 445 kN (100 kip) load cell of seed 002's Illinois rig
};

// actuator = "rig": seed 000's Instron rig (actuators/rig_actuator.h) with the keys of
// [lab.NAME.rig] (scenario/rig_config.h), rated at the lab table's force_kN and velocity_mm_s with
// its end stops at ±stroke_mm; it co-simulates the specimen unless rig.cosimulate_specimen = false.
void BuildRig(TableReader& lab, const LabLimits& ll, hybrid::TestParts& p, double dt) {
  auto rig = lab.Sub("rig");
  const RigConfig rc = ReadRigParams(rig, ll.stroke, ll.force, ll.velocity);
  rig.CheckUnknown();
  rc.params.Validate(lab.file(), lab.Path("rig"));
  p.actuator = actuators::MakeRigActuator(rc.params, dt);
  p.specimen_in_actuator = rc.cosimulate;
}

// compensation = "first_order_inverse": seed 000 Step 3's feed-forward inverse (s + p)/g of the
// first-order model G_n(s) = g/(s + p) (Eq. 17), given (gain_1_s and pole_1_s) or identified by
// the Step 2 sine sweep ([lab.NAME.identification]) on the lab's actuator loaded by the specimen,
// read by the lab's LVDT (scenario/rig_config.h, the rotor test's machinery). Before the test:
// the parts are reset when the test starts.
std::unique_ptr<compensation::Compensator> BuildFirstOrderInverse(TableReader& lab, hybrid::TestParts& p,
                                                                  TestInfo& info) {
  const auto gain = lab.OptionalNumber("gain_1_s", 1e-6, 1e7);
  const auto pole = lab.OptionalNumber("pole_1_s", 1e-6, 1e7);
  auto idt = lab.Sub("identification");
  const RigSweep sweep = ReadRigSweep(idt, info.rate_hz);
  idt.CheckUnknown();
  if (gain.has_value() != pole.has_value())
    lab.Fail(gain ? "gain_1_s" : "pole_1_s", "give both gain_1_s and pole_1_s, or neither (the identification gives them)");
  identification::FirstOrderModel m;
  if (gain) {
    m = {*gain, *pole};
  } else {
    if (sweep.skip) idt.Fail("skip", "true needs gain_1_s and pole_1_s in the lab table");
    const auto fit = IdentifyOnRig(sweep, *p.actuator, p.damper.get(), p.lvdt.get(), info.rate_hz, lab.file(),
                                   lab.Path("identification"));
    m = fit.model;
    info.identification_r_squared = fit.r_squared;
    info.identified = true;
  }
  info.compensator_gain_1_s = m.gain;
  info.compensator_pole_1_s = m.pole;
  return std::make_unique<compensation::FirstOrderInverse>(m);
}

// The transfer system of the lab table `lab` (actuator, compensator, sensors) into p.
LabOutcome BuildTransferSystem(TableReader& lab, TestInfo& info, hybrid::TestParts& p, double dt) {
  LabOutcome out;
  const std::string act = lab.String("actuator", "", ActuatorNames());
  if (act.empty()) lab.Fail("actuator", "is required: the lab's transfer-system model", "servo_hydraulic, first_order_delay, delay_constant, rig");
  const std::string comp = lab.String("compensation", "", CompensationNames());
  if (comp.empty()) lab.Fail("compensation", "is required: the lab's delay compensation", "none, lehigh_inverse, polynomial, ats, model_based_ff_fb, first_order_inverse");
  const LabLimits ll = ReadLabLimits(lab, true);
  actuators::ServoHydraulicParams shp;
  if (act == "rig") {
    BuildRig(lab, ll, p, dt);
  } else {
    p.actuator = BuildActuator(lab, act, dt, info.rate_hz, &shp);
  }
  info.actuator = act;
  out.lim.stroke = std::min(out.lim.stroke, ll.stroke);
  out.lim.velocity = std::min(out.lim.velocity, ll.velocity);
  out.force_capacity = std::min(ll.load_cell, ll.force);
  ReadSensors(lab.Sub("sensors"), out.lim.stroke, ll.load_cell, p);
  if (comp == "first_order_inverse") {
    p.compensator = BuildFirstOrderInverse(lab, p, info);
  } else {
    p.compensator = BuildCompensator(lab, comp, act, shp, *p.damper, dt, info.rate_hz);
  }
  info.compensation = comp;
  return out;
}

// The [lab.NAME] table that `setup` names: "sim" is direct coupling (its table is optional);
// any other setup must have one (the error names the tables found).
void RequireSetupTable(TableReader& r, const std::string& setup) {
  auto lab_all = r.Sub("lab");
  if (setup == "sim" || lab_all.Has(setup)) return;
  std::string found = "sim";
  for (const auto& k : lab_all.Keys())
    if (k != "sim") found += ", " + k;
  r.Fail("setup", fmt::format("names no [lab.{}] table (the setups of a file are \"sim\" and its [lab.NAME] tables)", setup),
         found);
}

// The [lab] tables: builds the setup's transfer system when there is a damper to drive, and
// checks every key of every lab table (settings of parts not in use included).
LabOutcome ReadLab(TableReader& r, TestInfo& info, hybrid::TestParts& p, double dt) {
  auto lab_all = r.Sub("lab");
  for (const auto& name : lab_all.Keys()) {
    auto t = lab_all.Sub(name);
    if (name != info.setup) CheckLabTable(t);
  }
  auto lab = lab_all.Sub(info.setup);
  LabOutcome out;
  if (info.setup != "sim" && p.damper) out = BuildTransferSystem(lab, info, p, dt);
  CheckLabTable(lab);
  lab_all.CheckUnknown();
  return out;
}

// The building's pieces while they are read; BuildTest makes them the substructure and the
// semi-active chain at the end.
struct BuildingPieces {
  std::unique_ptr<structures::LinearMdof> structure;
  std::unique_ptr<integrators::StructuralIntegrator> integrator;
  std::vector<double> ground_accel;  // m/s^2 at t_k, k = 0..steps
  std::unique_ptr<control::Controller> controller;
};

// [structure]: the numerical substructure and its integrator (the lab's, when its table sets one).
void ReadStructure(TableReader st, BuildingPieces& p, TestInfo& info, const std::string& lab_integrator,
                   const std::string& file, double dt) {
  std::string preset = st.String("preset", "benchmark_3dof", {"benchmark_3dof", "custom"});
  structures::LinearMdofParams sp;
  if (preset == "benchmark_3dof") {
    sp = structures::BenchmarkBuilding3Dof();
  } else {
    std::string u = st.String("units", "si", {"si", "kN_mm_s"});
    const double f = u == "si" ? 1.0 : units::kKNperMm;
    sp.M = st.Matrix("M") * f;
    sp.C = st.Matrix("C") * f;
    sp.K = st.Matrix("K") * f;
    auto g = st.NumberArray("G"), l = st.NumberArray("L");
    sp.G = Eigen::Map<Eigen::VectorXd>(g.data(), static_cast<Eigen::Index>(g.size()));
    sp.L = Eigen::Map<Eigen::VectorXd>(l.data(), static_cast<Eigen::Index>(l.size()));
    sp.name = "custom";
    if (sp.M.size() == 0) st.Fail("M", "is required for preset = \"custom\"");
  }
  sp.Validate(file + ": structure");
  p.structure = std::make_unique<structures::LinearMdof>(sp);
  const std::string structure_integrator = st.String("integrator", "cr", IntegratorNames());
  info.integrator = lab_integrator.empty() ? structure_integrator : lab_integrator;
  integrators::StructuralIntegratorOptions iopt;
  iopt.rho_inf = st.Number("rho_inf", iopt.rho_inf, 0.0, 1.0);
  st.CheckUnknown();
  p.integrator = integrators::MakeStructuralIntegrator(info.integrator, p.structure->M(), p.structure->C(),
                                                       p.structure->K(), dt, iopt);
}

// [controller]: the design inputs of the semi-active controllers.
control::ControllerDesignInputs ReadControllerDesign(TableReader ctl, const BuildingPieces& p,
                                                     const hybrid::InterfaceScaling& scaling, double dt) {
  control::ControllerDesignInputs ci;
  ci.building.m = p.structure->M();
  ci.building.c = p.structure->C();
  ci.building.k = p.structure->K();
  ci.building.g = p.structure->G();
  ci.building.l = p.structure->L();
  ci.building.force_scale = scaling.force;
  ci.dt = dt;
  ci.output_weight = ctl.Number("output_weight", ci.output_weight, 1e-12, 1e12);
  ci.bang_bang_force_weight = ctl.Number("r_bang_bang_paper", control::kBangBangForceWeightPaper, 1e-30, 1e12) * control::kPaperForceWeightToSi;
  ci.force_tracking_force_weight = ctl.Number("r_force_tracking_paper", control::kForceTrackingForceWeightPaper, 1e-30, 1e12) * control::kPaperForceWeightToSi;
  ci.noise_ratio = ctl.Number("kalman_noise_ratio", ci.noise_ratio, 1e-9, 1e12);
  ci.passive_on_current = ctl.Number("passive_on_current_A", ci.passive_on_current, 0.0, 100.0);
  ci.clipped_max_current = ctl.Number("clipped_max_current_A", ci.clipped_max_current, 0.0, 100.0);
  const double engage = ctl.Number("odbd_min_engage_s", ci.odbd_bang_bang.min_engage_time, 0.0, 10.0);
  ci.odbd_bang_bang.min_engage_time = engage;
  const double thr = ctl.Number("odbd_force_threshold_kN", ci.odbd_bang_bang.force_threshold / kKN, 0.0, 1e4) * kKN;
  ci.odbd_bang_bang.force_threshold = thr;
  ci.odbd_force_tracking.force_threshold = thr;
  ci.odbd_force_tracking.proportional_gain =
      ctl.Number("odbd_proportional_gain_A_per_kN", ci.odbd_force_tracking.proportional_gain * kKN, 0.0, 1e3) / kKN;
  ctl.CheckUnknown();
  return ci;
}

// [failsafe]: the limits that stop the test, by default the lab's.
void ReadFailsafe(TableReader fsr, const LabOutcome& lab, const TestInfo& info, const std::vector<double>& ground_accel,
                  hybrid::TestParts& p, double dt) {
  auto& fc = p.failsafe;
  const auto& lim = lab.lim;
  fc.stroke_m = fsr.Number("stroke_mm", lim.stroke / kMm, 1e-6, 1e6) * kMm;
  fc.velocity_mps = fsr.Number("velocity_mm_s", std::isfinite(lim.velocity) ? lim.velocity / kMm : 1e9, 1e-6, 1e9) * kMm;
  // Force: the load cell's capacity, and for the 200 kN MR damper also its rating ("about
  // 225 kN", seed 002) with a 25 % margin — forces beyond that mean the loop has gone wrong (a
  // compensator-driven limit cycle chatters at ± its full force without growing).
  double force_default = lab.force_capacity;
  if (info.damper == "mr_tanh") force_default = std::min(force_default, 1.25 * actuators::kMrDamper200kNLimits.force);
  fc.force_N = fsr.Number("force_kN", force_default / kKN, 1e-6, 1e9) * kKN;
  fc.response_m = fsr.Number("response_mm", 2000.0, 1e-3, 1e9) * kMm;
  ReadFailsafeGrowthKeys(fsr, fc);
  p.safe_ramp_s = fsr.Number("safe_ramp_s", p.safe_ramp_s, 0.0, 60.0);
  if (fsr.Has("envelope_force_kN") != fsr.Has("envelope_velocity_mm_s"))
    fsr.Fail(fsr.Has("envelope_force_kN") ? "envelope_velocity_mm_s" : "envelope_force_kN",
             "the capacity envelope needs both envelope_force_kN and envelope_velocity_mm_s");
  fc.envelope_force_N = fsr.Number("envelope_force_kN", std::numeric_limits<double>::infinity(), 1e-6, 1e9) * kKN;
  fc.envelope_velocity_mps = fsr.Number("envelope_velocity_mm_s", std::numeric_limits<double>::infinity(), 1e-6, 1e9) * kMm;
  fc.envelope_limit = fsr.Number("envelope_limit", fc.envelope_limit, 1e-3, 10.0);
  // Tracking and oscillation: the band edge from the ground motion actually applied (the
  // frequency below which 99 % of its power lies).
  double ag_max = 0.0;
  for (double a : ground_accel) ag_max = std::max(ag_max, std::abs(a));
  ReadFailsafeWatchKeys(fsr, fc, ag_max > 0 ? analysis::PowerBandwidth(ground_accel, dt, 0.99) : 0.0, info.rate_hz,
                        force_default);
  fsr.CheckUnknown();
}

// The time base and the ground acceleration at every tick.
void ReadTimeAndExcitation(const Scenario& s, TableReader& r, TestInfo& info, hybrid::TestParts& p,
                           std::vector<double>& ground_accel) {
  info.rate_hz = r.Number("rate_hz", 1024.0, 10.0, 100000.0);
  auto duration = r.OptionalNumber("duration_s", 1e-3, 36000.0);
  p.time = TimeBase(info.rate_hz);
  excitation::GroundMotion gm = ReadExcitation(s, r.Sub("excitation"), info);
  const double record_length = gm.times.back() - gm.times.front();
  info.duration_s = duration.value_or(record_length);
  p.steps = p.time.StepsIn(info.duration_s);
  if (p.steps < 1) r.Fail("duration_s", "gives no step at this rate");
  auto method = excitation::ParseResampleMethod(info.resample, s.path + ": excitation.resample");
  auto table = excitation::MakeGroundAccelerationTable(gm, p.time, method, info.duration_s);
  ground_accel.resize(static_cast<std::size_t>(p.steps + 1));
  for (Tick k = 0; k <= p.steps; ++k) ground_accel[static_cast<std::size_t>(k)] = table.At(k);
}

// Top-level [gamma] and [numerical_damper]: seed 000's γ-compensator (Step 4) as the force blend
// (hybrid/gamma_blend.h), F_fb = (1 − γ) F_num + γ F_m with the parallel numerical damper driven
// by the target interface motion (specimen side). Neither table: no blend (F_fb = F_m). Both
// are needed together; with no specimen (control = "uncontrolled") they are checked, not built.
void ReadBlend(const Scenario& s, TableReader& r, hybrid::TestParts& p, BuiltTest& b, double dt) {
  const bool has_gamma = r.Has("gamma"), has_num = r.Has("numerical_damper");
  if (!has_gamma && !has_num) return;
  if (has_gamma != has_num)
    r.Fail(has_gamma ? "numerical_damper" : "gamma",
           has_gamma ? "is required with [gamma]: the γ blend's parallel numerical damper (every model of [damper])"
                     : "is required with [numerical_damper]: the γ-ramp (start_s, ramp_s) of the blend");
  const hybrid::GammaRamp ramp = ReadGammaRamp(r.Sub("gamma"), hybrid::GammaRamp{});
  std::string model;
  int substeps = 1;
  auto numerical = BuildDamper(s, r.Sub("numerical_damper"), &model, &substeps);
  if (!p.damper) return;
  auto blend = std::make_unique<hybrid::GammaBlend>(std::move(numerical), substeps, ramp, dt);
  b.blend = blend.get();
  p.blend = std::move(blend);
  b.info.numerical_damper = model;
  b.info.gamma_start_s = ramp.start_s;
  b.info.gamma_ramp_s = ramp.ramp_s;
}

}  // namespace

BuiltTest BuildTest(const Scenario& s) {
  BuiltTest b;
  TestInfo& info = b.info;
  hybrid::TestParts& p = b.parts;
  BuildingPieces bld;
  TableReader r(&s.root, s.path, "");
  r.String("name", "");
  r.String("description", "");
  r.String("kind", "hybrid", {"hybrid", "characterization"});
  info.control = r.String("control", "passive_on", ControlNames());
  info.setup = r.String("setup", "sim");
  if (info.setup.empty()) r.Fail("setup", "must name a lab: \"sim\" or one of the [lab.NAME] tables");
  ReadTimeAndExcitation(s, r, info, p, bld.ground_accel);
  const double dt = p.time.dt();

  // The lab's integrator overrides the structure's (the structure is built first: the controllers
  // and the transfer system's design need it).
  RequireSetupTable(r, info.setup);
  const std::string lab_integrator = r.Sub("lab").Sub(info.setup).String("integrator", "", IntegratorNames());
  ReadStructure(r.Sub("structure"), bld, info, lab_integrator, s.path, dt);

  // Interface scaling.
  auto itf = r.Sub("interface");
  p.scaling.displacement = itf.Number("displacement_scale", 0.2, 1e-6, 1e6);
  p.scaling.force = itf.Number("force_scale", 0.5, 1e-6, 1e6);
  itf.CheckUnknown();

  // Damper and controller.
  auto dm = r.Sub("damper");
  const control::ControllerDesignInputs ci = ReadControllerDesign(r.Sub("controller"), bld, p.scaling, dt);
  if (info.control != "uncontrolled") {
    p.damper = BuildDamper(s, dm, &info.damper, &p.damper_substeps);
    bld.controller = control::MakeController(info.control, ci);
  } else {
    for (const char* k : kDamperKeys) dm.Accept(k);
    dm.CheckUnknown();
  }
  ReadBlend(s, r, p, b, dt);

  // Transfer system (the [lab.NAME] of the setup) and failsafe.
  const LabOutcome lab = ReadLab(r, info, p, dt);
  ReadFailsafe(r.Sub("failsafe"), lab, info, bld.ground_accel, p, dt);
  r.CheckUnknown();

  // The parts of the one loop: the building as the substructure, the controller as the
  // semi-active chain.
  const int floors = bld.structure->n();
  b.controller = bld.controller.get();
  if (bld.controller) p.semi_active = std::make_unique<hybrid::ControllerChain>(std::move(bld.controller), floors + 1);
  auto building = std::make_unique<hybrid::BuildingSubstructure>(std::move(bld.structure), std::move(bld.integrator),
                                                                 std::move(bld.ground_accel));
  b.building = building.get();
  p.substructure = std::move(building);
  return b;
}

}  // namespace rths::scenario
