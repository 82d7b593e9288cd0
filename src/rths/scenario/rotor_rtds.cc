#include "rths/scenario/rotor_rtds.h"

#include "rths/scenario/failsafe_keys.h"
#include "rths/scenario/modes.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>
#include <limits>

#include "rths/actuators/first_order_delay_actuator.h"
#include "rths/analysis/delay.h"
#include "rths/analysis/metrics.h"
#include "rths/analysis/phase_delay.h"
#include "rths/analysis/spectrum.h"
#include "rths/compensation/first_order_inverse.h"
#include "rths/core/error.h"
#include "rths/core/units.h"
#include "rths/identification/first_order_model.h"
#include "rths/runtime/signal_files.h"
#include "rths/scenario/build.h"
#include "rths/scenario/rig_config.h"
#include "rths/scenario/rotor_stability.h"
#include "rths/scenario/table_reader.h"

namespace rths::scenario {
namespace {
// k Ω/2π of the highest harmonic k with a non-zero coefficient in the rotor forcing table (at
// least 1/rev: the cyclic pitch).
double HighestForcingHarmonicHz(const structures::RotorBladeParams& b) {
  int k_max = 1;
  for (int k = 0; k < b.rf_cos.cols(); ++k)
    if (b.rf_cos.col(k).cwiseAbs().maxCoeff() > 0 || (k < b.rf_sin.cols() && b.rf_sin.col(k).cwiseAbs().maxCoeff() > 0))
      k_max = std::max(k_max, k);
  return k_max * b.rotor_speed / (2.0 * M_PI);
}
}  // namespace

namespace {

namespace fs = std::filesystem;
using units::kKN;
using units::kMm;

constexpr double kLeadFrequencyHz = 3.5;  // the rotor frequency, seed 000 Sec. 4

// The command of an inner compensator delayed by d = (m + f) dt (m whole steps, 0 <= f < 1),
// linearly interpolated between the held samples: c_out,k = (1 − f) c_{k−m} + f c_{k−m−1}. A
// preallocated ring buffer; the scan's "extra delay" of the transfer system.
class DelayedCommand final : public compensation::Compensator {
 public:
  DelayedCommand(std::unique_ptr<compensation::Compensator> inner, double delay_s, double dt)
      : inner_(std::move(inner)) {
    const double steps = delay_s / dt;
    m_ = static_cast<int>(std::floor(steps));
    f_ = steps - m_;
    buf_.assign(static_cast<std::size_t>(m_ + 2), 0.0);
  }
  std::string_view name() const override { return "delayed"; }
  void Reset() override {
    if (inner_) inner_->Reset();
    std::fill(buf_.begin(), buf_.end(), 0.0);
    head_ = 0;
  }
  double Command(const Motion& t, double measured, double current) noexcept override {
    const double c = inner_ ? inner_->Command(t, measured, current) : t.x;
    const std::size_t n = buf_.size();
    head_ = (head_ + 1) % n;
    buf_[head_] = c;
    const double cm = buf_[(head_ + n - static_cast<std::size_t>(m_)) % n];
    const double cm1 = buf_[(head_ + n - static_cast<std::size_t>(m_) - 1) % n];
    return (1.0 - f_) * cm + f_ * cm1;
  }

 private:
  std::unique_ptr<compensation::Compensator> inner_;
  std::vector<double> buf_;
  std::size_t head_ = 0;
  int m_ = 0;
  double f_ = 0.0;
};

// A copy of the scenario whose damper table has a model (the rtds defaults differ from BuildTest's).
void DefaultModel(Scenario& s, const char* table, const char* model) {
  auto* t = s.root[table].as_table();
  if (!t) {
    if (s.root.contains(table)) return;  // not a table: BuildDamper's reader reports it
    s.root.insert(table, toml::table{});
    t = s.root[table].as_table();
  }
  if (!t->contains("model")) t->insert("model", model);
}

// One TableReader per damper table so that errors name the right table.
std::unique_ptr<dampers::Damper> MakeDamper(const Scenario& s, const char* table, std::string* model,
                                            int* substeps) {
  return BuildDamper(s, TableReader(s.root[table].as_table(), s.path, table), model, substeps);
}

// The span of a channel from sample i0 on.
std::span<const double> Tail(const Recording& rec, const char* name, std::size_t i0) {
  auto d = rec.data(rec.Find(name));
  return i0 < d.size() ? d.subspan(i0) : std::span<const double>{};
}

double Rms(std::span<const double> a, std::span<const double> b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return a.empty() ? 0.0 : std::sqrt(s / a.size());
}

double MaxAbsDiff(std::span<const double> a, std::span<const double> b) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

// First sample of the tracking window: γ = 1 if reached, else the γ-ramp start, else 0.
std::size_t TrackingStart(const hybrid::HybridTest& t, const hybrid::GammaRamp& gamma) {
  const auto& rec = t.recording();
  const double full = gamma.full_s();
  const double dt = t.parts().time.dt();
  const double stop = rec.size() ? rec.data(rec.Find("t")).back() : 0.0;
  double t0 = full <= stop ? full : 0.0;
  return static_cast<std::size_t>(std::llround(t0 / dt));
}

double RunAndRmsError(hybrid::HybridTest& test, const hybrid::GammaRamp& gamma, const std::atomic<const char*>* flag) {
  test.WatchStopFlag(flag);
  test.Run();
  const std::size_t i0 = TrackingStart(test, gamma);
  return Rms(Tail(test.recording(), "z", i0), Tail(test.recording(), "x", i0));
}

}  // namespace

bool IsRotorRtds(const Scenario& s) {
  auto k = s.root["kind"].value<std::string>();
  return k && *k == "rotor_rtds";
}

double CompensatorLead(double a, double b, double f_hz) {
  return -analysis::PhaseDelay({{1.0, a}, {b}}, 2 * M_PI * f_hz);
}

double ResidualDelayAt(double a, double b, const FirstOrderTs& nominal, double w, double extra_delay_s) {
  if (!(w > 0.0) || !std::isfinite(w)) return std::nan("");
  return analysis::ResidualDelay({{1.0, a}, {b}}, {{nominal.gain}, {1.0, nominal.pole}}, w, extra_delay_s);
}

namespace {

// The Dynacell's auto-tuning on a specimen-free run: a 20 Hz, ±2 mm sine of the piston (32 m/s²
// peak against the accelerometer noise) for 1 s; least squares (inertia_compensation.h).
double AutoTunedKlc(const actuators::InertiaCompensationParams& L, double rate_hz) {
  actuators::InertiaCompensatedLoadCell cell(L);
  std::vector<double> acc(static_cast<std::size_t>(rate_hz));
  const double w = 2 * M_PI * 20.0;
  for (std::size_t k = 0; k < acc.size(); ++k) acc[k] = -2e-3 * w * w * std::sin(w * k / rate_hz);
  return cell.AutoTune(acc);
}

// [load_cell] (with the auto-tuned k_lc unless given) and [lvdt].
void ReadInstrumentKeys(TableReader& r, RotorRtdsSetup& c) {
  const Scenario& s = c.scenario;
  auto lc = r.Sub("load_cell");
  auto& L = c.load_cell;
  L.compensate = lc.Bool("inertia_compensation", true);
  // The yoke is the rig's (the first_order_delay stand-in has no mass: the key sets it there).
  L.yoke_mass = lc.Number("yoke_mass_kg", c.actuator_model == "rig" ? c.rig.yoke_mass_kg : 6.0, 0.0, 1e4);
  if (c.actuator_model == "rig" && lc.Has("yoke_mass_kg") && L.yoke_mass != c.rig.yoke_mass_kg)
    lc.Fail("yoke_mass_kg", fmt::format("differs from actuator.yoke_mass_kg = {} (the rig's yoke is the one weighed)", c.rig.yoke_mass_kg));
  auto klc = lc.OptionalNumber("k_lc_kg", 0.0, 1e4);
  c.load_cell_autotune = !klc.has_value();
  L.k_lc = klc.value_or(L.yoke_mass);
  L.force_sensor.noise_sigma = lc.Number("noise_kN", 0.02, 0.0, 1e4) * kKN;
  L.force_sensor.adc_bits = static_cast<int>(lc.Integer("bits", 16, 0, 32));
  L.force_sensor.adc_range = lc.Number("range_kN", 100.0, 1e-3, 1e6) * kKN;  // the ±100 kN Dynacell
  L.force_sensor.seed = static_cast<std::uint64_t>(lc.Integer("seed", 3, 0, std::numeric_limits<std::int64_t>::max()));
  L.accelerometer.noise_sigma = lc.Number("accelerometer_noise_m_s2", 0.05, 0.0, 1e4);
  L.accelerometer.seed = L.force_sensor.seed + 1;
  L.Validate(s.path, "load_cell");
  lc.CheckUnknown();
  if (c.load_cell_autotune) L.k_lc = AutoTunedKlc(L, c.rate_hz);
  c.load_cell_k_lc = L.k_lc;
  auto lv = r.Sub("lvdt");
  c.lvdt.noise_sigma = lv.Number("noise_mm", 0.005, 0.0, 1e3) * kMm;
  c.lvdt.adc_bits = static_cast<int>(lv.Integer("bits", 16, 0, 32));
  c.lvdt.adc_range = lv.Number("range_mm", 1.1 * c.stroke_m / kMm, 1e-3, 1e5) * kMm;
  c.lvdt.seed = static_cast<std::uint64_t>(lv.Integer("seed", 2, 0, std::numeric_limits<std::int64_t>::max()));
  lv.CheckUnknown();
}

// [envelope] (the rig's utilization) and [failsafe] (the trips).
void ReadLimitKeys(TableReader& r, RotorRtdsSetup& c) {
  auto env = r.Sub("envelope");
  c.envelope.force_N = env.Number("force_kN", c.force_N / kKN, 1e-3, 1e6) * kKN;
  c.envelope.velocity_mps = env.Number("velocity_mm_s", c.velocity_mps / kMm, 1e-3, 1e6) * kMm;
  c.envelope.limit = env.Number("limit", 0.75, 1e-3, 10.0);
  env.CheckUnknown();

  auto fsr = r.Sub("failsafe");
  auto& fc = c.failsafe;
  fc.stroke_m = fsr.Number("stroke_mm", c.stroke_m / kMm, 1e-3, 1e6) * kMm;
  fc.velocity_mps = fsr.Number("velocity_mm_s", 1.2 * c.velocity_mps / kMm, 1e-3, 1e9) * kMm;
  fc.force_N = fsr.Number("force_kN", c.force_N / kKN, 1e-3, 1e9) * kKN;
  fc.response_m = fsr.Number("response_mm", 60.0, 1e-3, 1e9) * kMm;
  // The rotor's growth-watch defaults (docs/scenarios.md): 0.3 s windows, ×1.3 for 4 windows,
  // floors 1 mm on z − x and 40 mm on |z|.
  fc.window_s = 0.3;
  fc.growth_factor = 1.3;
  fc.growth_windows = 4;
  fc.error_floor_m = 1.0 * kMm;
  fc.response_floor_m = 40.0 * kMm;
  ReadFailsafeGrowthKeys(fsr, fc);
  // Tracking and oscillation: the excitation is the periodic rotor forcing RF_i(ψ) (and the
  // 1/rev cyclic pitch); its highest frequency is that of its highest non-zero harmonic.
  ReadFailsafeWatchKeys(fsr, fc, HighestForcingHarmonicHz(c.blade.params), c.rate_hz, c.force_N);
  fsr.CheckUnknown();
}

// [scan]: the Eq. (20) compensator scan.
void ReadScanKeys(TableReader& r, RotorRtdsSetup& c) {
  auto sc = r.Sub("scan");
  c.scan_enabled = sc.Bool("enabled", false);
  c.scan_poles = sc.NumberArray("pole_1_s");
  for (std::size_t i = 0; i < c.scan_poles.size(); ++i)
    if (!(c.scan_poles[i] > 0) || !std::isfinite(c.scan_poles[i]))
      sc.Fail("pole_1_s", fmt::format("entry {} = {} must be a finite positive pole (1/s)", i, c.scan_poles[i]));
  auto delays = sc.NumberArray("extra_delay_ms");
  for (std::size_t i = 0; i < delays.size(); ++i) {
    if (!(delays[i] >= 0) || delays[i] > 1e4)
      sc.Fail("extra_delay_ms", fmt::format("entry {} = {} must be in [0, 10000] ms", i, delays[i]));
    c.scan_extra_delays.push_back(delays[i] * 1e-3);
  }
  c.scan_duration_s = sc.OptionalNumber("duration_s", 1e-3, 36000.0);
  sc.CheckUnknown();
  if (c.scan_enabled && c.actuator_model == "none")
    sc.Fail("enabled", "the compensator scan needs a transfer system (actuator.model != \"none\")");
}

}  // namespace

RotorRtdsSetup ReadRotorRtds(const Scenario& scen) {
  RotorRtdsSetup c;
  c.scenario = scen;
  Scenario& s = c.scenario;
  DefaultModel(s, "damper", "hydraulic_baseline");
  DefaultModel(s, "numerical_damper", "piecewise_linear_relief");
  TableReader r(&s.root, s.path, "");
  r.String("name", "");
  r.String("description", "");
  r.String("kind", "rotor_rtds", {"rotor_rtds"});
  c.rate_hz = r.Number("rate_hz", 1000.0, 100.0, 100000.0);
  c.duration_s = r.Number("duration_s", 20.0, 1e-3, 36000.0);
  c.blade = ReadBladeConfig(s, r.Sub("blade"));
  MakeDamper(s, "damper", &c.specimen_model, &c.specimen_substeps);
  MakeDamper(s, "numerical_damper", &c.numerical_model, &c.numerical_substeps);
  r.Accept("damper");
  r.Accept("numerical_damper");
  r.Accept("stability");  // read by the stability prediction (scenario/rotor_stability.h)

  auto act = r.Sub("actuator");
  c.actuator_model = act.String("model", "rig", {"rig", "first_order_delay", "none"});
  c.stroke_m = act.Number("stroke_mm", 70.0, 1e-3, 1e5) * kMm;
  c.force_N = act.Number("force_kN", 50.0, 1e-3, 1e6) * kKN;
  c.velocity_mps = act.Number("velocity_mm_s", 500.0, 1e-3, 1e6) * kMm;
  // model = "first_order_delay": G(s) = e^{-s d}/(τ s + 1).
  c.actuator_tau_s = act.Number("tau_ms", 1e3 / 169.3, 1e-3, 1e4) * 1e-3;
  c.actuator_delay_s = act.Number("delay_ms", 0.0, 0.0, 1e4) * 1e-3;
  // model = "rig": the Instron rig (actuators/rig_actuator.h), keys in the units of their names;
  // the rating (force_kN, velocity_mm_s) sets the piston area and valve flow.
  const RigConfig rig = ReadRigParams(act, c.stroke_m, c.force_N, c.velocity_mps);  // scenario/rig_config.h
  c.rig = rig.params;
  c.rig_cosimulate = rig.cosimulate;
  if (c.actuator_model == "rig") c.rig.Validate(s.path, "actuator");
  act.CheckUnknown();

  auto id = r.Sub("identification");
  const RigSweep sweep = ReadRigSweep(id, c.rate_hz);  // scenario/rig_config.h
  c.identification_skip = sweep.skip;
  c.sweep_f0_hz = sweep.f0_hz;
  c.sweep_f1_hz = sweep.f1_hz;
  c.sweep_duration_s = sweep.duration_s;
  c.sweep_amplitude_m = sweep.amplitude_m;
  // The crossing dwell (MeasureCrossing): small-signal, since an instability grows from small
  // motion: ±0.1 mm, 20× the LVDT noise (0.005 mm), so that the DFT's phase noise over the
  // measured cycles, σ √(2/N) / A, is 0.003 rad (0.014 ms at 31 Hz, N = 646 samples); 10 cycles
  // to settle (at 31 Hz, 0.32 s: 20 time constants of a 64 /s rig) and 20 measured.
  c.crossing_check = id.Bool("crossing_check", true);
  c.crossing_amplitude_m = id.Number("crossing_amplitude_mm", 0.1, 1e-3, 1e3) * kMm;
  c.crossing_settle_cycles = static_cast<int>(id.Integer("crossing_settle_cycles", 10, 1, 100000));
  c.crossing_cycles = static_cast<int>(id.Integer("crossing_cycles", 20, 1, 100000));
  id.CheckUnknown();

  auto comp = r.Sub("compensation");
  c.compensation_model = comp.String("model", "first_order_inverse", {"first_order_inverse", "none"});
  c.comp_gain = comp.OptionalNumber("gain_1_s", 1e-6, 1e7);
  c.comp_pole = comp.OptionalNumber("pole_1_s", 1e-6, 1e7);
  if (c.comp_gain && !c.comp_pole)
    comp.Fail("gain_1_s", "needs pole_1_s (give the pole alone to keep the identified gain/pole ratio)");
  // A pure delay added to the command of the test itself (the scan has its own list): how a
  // user probes the loop's delay margin, as seed 000's reduced-compensation runs do.
  c.comp_extra_delay_s = comp.Number("extra_delay_ms", 0.0, 0.0, 1e4) * 1e-3;
  comp.CheckUnknown();
  if (c.actuator_model == "none") c.identification_skip = true;  // nothing to identify
  if (c.compensation_model == "first_order_inverse" && c.identification_skip && !(c.comp_gain && c.comp_pole) &&
      c.actuator_model != "none")
    comp.Fail("pole_1_s", "identification.skip = true needs both gain_1_s and pole_1_s");

  c.gamma = ReadGammaRamp(r.Sub("gamma"), hybrid::GammaRamp{3.0, 5.0});  // scenario/rig_config.h

  ReadInstrumentKeys(r, c);
  ReadLimitKeys(r, c);
  ReadScanKeys(r, c);
  r.CheckUnknown();
  return c;
}

namespace {
// The rotor test's names of the loop's interface channels (docs/scenarios.md, its signals.h5 lists).
hybrid::LoopChannels RotorChannels() {
  hybrid::LoopChannels ch;
  ch.target = {"z", "target damper displacement L_D - L_D0 (numerical model)"};
  ch.target_velocity = {"z_dot", "target piston velocity V_d (numerical model)"};
  ch.command = {"command", "actuator command"};
  ch.measured = {"x", "measured actuator displacement (LVDT)"};
  ch.measured_true = {"x_true", "true actuator displacement"};
  ch.velocity = {"v", "actuator piston velocity (true)"};
  ch.force_true = {"F_specimen", "specimen force (true)"};
  ch.force_measured = {"F_meas", "measured specimen force (load cell, compensated)"};
  ch.coil_current = {};
  ch.force_fed_back = {"F_fb", "force fed back to the blade"};
  ch.safe_ramp = {};
  return ch;
}
}  // namespace

RotorRtdsSetup::Built RotorRtdsSetup::MakeParts(double a, double b, double extra_delay_s,
                                                std::optional<double> duration) const {
  Built out;
  hybrid::TestParts& p = out.parts;
  p.time = TimeBase(rate_hz);
  p.steps = p.time.StepsIn(duration.value_or(duration_s));
  if (p.steps < 1) throw ConfigError::At(scenario.path, "duration_s", fmt::format("{}", duration.value_or(duration_s)), "gives no step at this rate");
  auto rotor = std::make_unique<hybrid::RotorSubstructure>(std::make_unique<structures::RotorBlade>(blade.params),
                                                           blade.forcing, p.time);
  out.rotor = rotor.get();
  p.substructure = std::move(rotor);
  std::string model;
  p.damper = MakeDamper(scenario, "damper", &model, &p.damper_substeps);
  int numerical_substeps = 1;
  auto numerical = MakeDamper(scenario, "numerical_damper", &model, &numerical_substeps);
  auto blend = std::make_unique<hybrid::GammaBlend>(std::move(numerical), numerical_substeps, gamma, p.time.dt());
  out.blend = blend.get();
  p.blend = std::move(blend);
  if (actuator_model != "none") {
    if (actuator_model == "rig") {
      p.actuator = actuators::MakeRigActuator(rig, p.time.dt());
      p.specimen_in_actuator = rig_cosimulate;
    } else {
      p.actuator = std::make_unique<actuators::FirstOrderDelayActuator>(
          actuators::FirstOrderDelayActuator::Params{actuator_tau_s, actuator_delay_s}, p.time.dt());
    }
    std::unique_ptr<compensation::Compensator> comp;
    if (a > 0) comp = std::make_unique<compensation::FirstOrderInverse>(identification::FirstOrderModel{b, a});
    if (extra_delay_s > 0)
      comp = std::make_unique<DelayedCommand>(std::move(comp), extra_delay_s, p.time.dt());
    p.compensator = std::move(comp);
    p.lvdt = std::make_unique<actuators::DisplacementSensor>(lvdt);
    p.load_cell = std::make_unique<hybrid::ForceSensorOf<actuators::InertiaCompensatedLoadCell>>(
        actuators::InertiaCompensatedLoadCell(load_cell));
  }
  p.envelope = envelope;
  p.failsafe = failsafe;
  p.scaling = {1.0, 1.0};  // the full-size damper: the specimen is the blade's damper
  p.safe_ramp_s = 0.0;     // the rotor test stops at a trip
  p.channels = RotorChannels();
  return out;
}

// `rths lab` for this kind: the rig with its co-simulated specimen, the LVDT and the
// inertia-compensated load cell (the compensator stays on the model side).
LabRig RotorRtdsLabRig(const Scenario& s) { return PartsLabRig(ReadRotorRtds(s).MakeParts(0.0, 1.0).parts); }

IdentificationResult IdentifyRig(const RotorRtdsSetup& c) {
  IdentificationResult res;
  RigSweep sweep;
  sweep.f0_hz = res.f0_hz = c.sweep_f0_hz;
  sweep.f1_hz = res.f1_hz = c.sweep_f1_hz;
  sweep.duration_s = res.duration_s = c.sweep_duration_s;
  sweep.amplitude_m = res.amplitude_m = c.sweep_amplitude_m;
  // The emulated rig loaded by the specimen, LVDT noise: a fresh set of parts.
  hybrid::TestParts p = c.MakeParts(0.0, 1.0, 0.0, 1.0).parts;
  const auto fit = IdentifyOnRig(sweep, *p.actuator, p.damper.get(), p.lvdt.get(), c.rate_hz, c.scenario.path,
                                 "identification");
  res.model = {fit.model.gain, fit.model.pole};
  res.r_squared = fit.r_squared;
  res.rms_error_m = fit.rms_error_m;
  res.equation_error_model = {fit.equation_error_model.gain, fit.equation_error_model.pole};
  return res;
}

namespace {
// The dwell's target at t = j dt: A w(t) sin(ω t), w = (1 − cos(π t / t_r)) / 2 up to t_r.
Motion DwellTarget(double amplitude, double omega, double ramp_s, double t) {
  double w = 1.0, dw = 0.0, ddw = 0.0;
  if (t < ramp_s) {
    const double q = M_PI / ramp_s;
    w = 0.5 * (1.0 - std::cos(q * t));
    dw = 0.5 * q * std::sin(q * t);
    ddw = 0.5 * q * q * std::cos(q * t);
  }
  const double s = std::sin(omega * t), co = std::cos(omega * t);
  return {amplitude * w * s, amplitude * (dw * s + w * omega * co),
          amplitude * (ddw * s + 2.0 * dw * omega * co - w * omega * omega * s)};
}
}  // namespace

CrossingCheck MeasureCrossing(const RotorRtdsSetup& c, double a, double b, double extra_delay_s, double omega) {
  CrossingCheck r;
  if (!(omega > 0.0) || !std::isfinite(omega) || c.actuator_model == "none") return r;
  const TimeBase tb(c.rate_hz);
  const double dt = tb.dt(), period = 2.0 * M_PI / omega;
  const auto n_settle = static_cast<std::size_t>(std::llround(c.crossing_settle_cycles * period / dt));
  const auto n_meas = static_cast<std::size_t>(std::llround(c.crossing_cycles * period / dt));
  if (n_meas < 2) return r;
  const std::size_t n = n_settle + n_meas + 1;
  hybrid::TestParts p = c.MakeParts(a, b, extra_delay_s, (n + 1) * dt).parts;
  const double ramp_s = 0.5 * c.crossing_settle_cycles * period;
  auto target = [&](std::size_t j) { return DwellTarget(c.crossing_amplitude_m, omega, ramp_s, j * dt); };
  if (p.compensator) p.compensator->Reset();
  const auto x = identification::DriveTransferSystem(
      *p.actuator, p.damper.get(), p.lvdt.get(), n, dt,
      [&](std::size_t k, double xk) {
        const Motion t1 = target(k + 1);
        return p.compensator ? p.compensator->Command(t1, xk, 0.0) : t1.x;
      },
      "the crossing dwell");
  std::vector<double> z(n_meas);
  for (std::size_t j = 0; j < n_meas; ++j) z[j] = target(n_settle + 1 + j).x;
  const double f = omega / (2.0 * M_PI);
  const auto h = analysis::DftBin(std::span(x).subspan(n_settle + 1, n_meas), dt, f) / analysis::DftBin(z, dt, f);
  r.done = true;
  r.omega_rad_s = omega;
  r.frequency_hz = f;
  r.residual_delay_s = -std::arg(h) / omega;
  r.gain_ratio = std::abs(h);
  r.amplitude_m = c.crossing_amplitude_m;
  r.duration_s = (n - 1) * dt;
  r.settle_cycles = c.crossing_settle_cycles;
  r.cycles = c.crossing_cycles;
  return r;
}

CompensatorScan ScanCompensator(const RotorRtdsSetup& c, const FirstOrderTs& nominal,
                                const std::atomic<const char*>* flag, double crossing_rad_s) {
  CompensatorScan scan;
  scan.crossing_rad_s = crossing_rad_s > 0.0 && std::isfinite(crossing_rad_s) ? crossing_rad_s : 0.0;
  const double ratio = nominal.gain / nominal.pole;
  const double lead_nominal = CompensatorLead(nominal.pole, nominal.gain);
  std::vector<double> poles = c.scan_poles;
  if (poles.empty())  // from the identified pole upward, logarithmically to 20×
    for (int i = 0; i < 8; ++i) poles.push_back(nominal.pole * std::pow(20.0, i / 7.0));
  auto run = [&](double a, double extra) {
    ScanPoint pt;
    pt.a = a;
    pt.b = a * ratio;
    pt.extra_delay_s = extra;
    pt.lead_s = CompensatorLead(pt.a, pt.b);
    pt.residual_delay_s = lead_nominal - pt.lead_s + extra;
    pt.residual_delay_crossing_s = ResidualDelayAt(pt.a, pt.b, nominal, scan.crossing_rad_s, extra);
    hybrid::HybridTest test(c.MakeParts(pt.a, pt.b, extra, c.scan_duration_s).parts);
    pt.rms_error_m = RunAndRmsError(test, c.gamma, flag);
    pt.stop_reason = std::string(test.stop().reason);
    pt.stop_time_s = test.stop().time_s;
    scan.points.push_back(pt);
    if (scan.threshold < 0 && pt.stop_reason.rfind("failsafe:", 0) == 0)
      scan.threshold = static_cast<int>(scan.points.size()) - 1;
    return pt.stop_reason;
  };
  for (double a : poles) {
    if (run(a, 0.0) == "signal") return scan;
  }
  for (double d : c.scan_extra_delays) {
    if (run(poles.back(), d) == "signal") return scan;
  }
  return scan;
}

namespace {

nlohmann::json MsOrNull(double seconds) {
  return std::isfinite(seconds) ? nlohmann::json(seconds * 1e3) : nlohmann::json(nullptr);
}

// summary.json `scan`: the points, the threshold, the prediction beside it (docs/scenarios.md).
nlohmann::json ScanJson(const CompensatorScan& scan, double predicted_tau) {
  nlohmann::json pts = nlohmann::json::array();
  for (const auto& p : scan.points)
    pts.push_back({{"a_1_s", p.a}, {"b_1_s", p.b}, {"extra_delay_ms", p.extra_delay_s * 1e3},
                   {"lead_ms_at_3p5hz", p.lead_s * 1e3}, {"residual_delay_ms", p.residual_delay_s * 1e3},
                   {"residual_delay_ms_at_crossing", MsOrNull(p.residual_delay_crossing_s)},
                   {"stop_reason", p.stop_reason}, {"stop_time_s", p.stop_time_s},
                   {"rms_error_mm", p.rms_error_m / kMm}});
  nlohmann::json sj = {{"points", pts}, {"tripped", scan.threshold >= 0}};
  const bool crosses = scan.crossing_rad_s > 0.0;
  sj["crossing_frequency_rad_s"] = crosses ? nlohmann::json(scan.crossing_rad_s) : nlohmann::json(nullptr);
  sj["crossing_frequency_hz"] = crosses ? nlohmann::json(scan.crossing_rad_s / (2 * M_PI)) : nlohmann::json(nullptr);
  sj["residual_delay_at_crossing_source"] =
      crosses ? "computed (not measured from the signals): identified model x compensator, plus the extra delay, "
                "at the predicted crossing frequency"
              : "none: the prediction is stable for all delays";
  if (scan.threshold >= 0) {
    const auto& p = scan.points[static_cast<std::size_t>(scan.threshold)];
    sj["threshold"] = {{"a_1_s", p.a}, {"b_1_s", p.b}, {"extra_delay_ms", p.extra_delay_s * 1e3},
                       {"residual_delay_ms", p.residual_delay_s * 1e3},
                       {"residual_delay_ms_at_crossing", MsOrNull(p.residual_delay_crossing_s)},
                       {"stop_reason", p.stop_reason}, {"stop_time_s", p.stop_time_s}};
    if (scan.threshold > 0) {
      const auto& q = scan.points[static_cast<std::size_t>(scan.threshold - 1)];
      sj["last_stable_residual_delay_ms"] = q.residual_delay_s * 1e3;
      sj["last_stable_residual_delay_ms_at_crossing"] = MsOrNull(q.residual_delay_crossing_s);
    }
  }
  sj["predicted_critical_delay_ms"] = MsOrNull(predicted_tau);
  sj["seed_000"] = {{"experimental_critical_delay_ms", 1.8}, {"predicted_critical_delay_ms", 0.75}};
  return sj;
}

}  // namespace

namespace {

// summary.json `compensator.measured_*` and the console line of the crossing dwell; the warning
// when the measured residual delay (the added delay included) reaches the predicted τc.
void ReportCrossing(const CrossingCheck& cc, double predicted_tau, nlohmann::json& comp,
                    const std::function<void(const std::string&)>& note) {
  if (!cc.done) {
    comp["measured_residual_delay_ms_at_crossing"] = nullptr;
    comp["crossing_check"] = {{"done", false}, {"reason", "no predicted crossing: stable for all delays"}};
    return;
  }
  comp["measured_residual_delay_ms_at_crossing"] = cc.residual_delay_s * 1e3;
  comp["measured_crossing_frequency_hz"] = cc.frequency_hz;
  comp["measured_gain_ratio_at_crossing"] = cc.gain_ratio;
  comp["crossing_check"] = {{"done", true},
                            {"frequency_rad_s", cc.omega_rad_s},
                            {"amplitude_mm", cc.amplitude_m / kMm},
                            {"settle_cycles", cc.settle_cycles},
                            {"cycles", cc.cycles},
                            {"duration_s", cc.duration_s},
                            {"source", "measured: sine dwell of compensator (with the added delay) -> rig with its "
                                       "specimen -> LVDT, single-bin DFT of x against the target z"}};
  const double model = comp.contains("residual_delay_ms_at_crossing") && comp["residual_delay_ms_at_crossing"].is_number()
                           ? comp["residual_delay_ms_at_crossing"].get<double>()
                           : std::nan("");
  note(fmt::format("crossing check at {:.2f} Hz (+-{} mm): measured residual delay {:.3f} ms, gain {:.3f} "
                   "(model-based {:.3f} ms; predicted critical delay {:.3f} ms)",
                   cc.frequency_hz, cc.amplitude_m / kMm, cc.residual_delay_s * 1e3, cc.gain_ratio, model,
                   predicted_tau * 1e3));
  const bool unstable = std::isfinite(predicted_tau) && cc.residual_delay_s >= predicted_tau;
  comp["crossing_check"]["predicted_unstable"] = unstable;
  if (unstable) {
    const std::string w = fmt::format(
        "measured residual delay at the crossing {:.3f} ms >= predicted critical delay {:.3f} ms: the loop is "
        "predicted unstable before the test starts",
        cc.residual_delay_s * 1e3, predicted_tau * 1e3);
    comp["crossing_check"]["warning"] = w;
    note("WARNING: " + w);
  }
}

}  // namespace

namespace {

using Clock = std::chrono::steady_clock;
using Note = std::function<void(const std::string&)>;

double Since(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }

// The wall-clock time of each phase of a run (summary.json `timing`).
struct PhaseTimes {
  double identification = 0, prediction = 0, test = 0, scan = 0;
};

// The compensator (s + a)/b of the test (a = 0: none).
struct CompensatorChoice {
  double a = 0, b = 1;
};

// What the prediction gives the rest of the run: the critical delay (infinite: stable for all
// delays) and the crossing frequency ω_c (0 when there is none).
struct PredictionResult {
  nlohmann::json json;
  double critical_delay_s = kInf, crossing_rad_s = 0.0;
};

// (a) Transfer-system identification (seed 000 Step 2): summary.json `identification`; the
// identified model (zero when skipped).
FirstOrderTs IdentifyStep(const RotorRtdsSetup& c, nlohmann::json& j, const Note& note, PhaseTimes& t) {
  FirstOrderTs nominal;
  if (c.identification_skip) {
    j["identification"] = {{"skipped", true}};
    return nominal;
  }
  auto ta = Clock::now();
  const IdentificationResult id = IdentifyRig(c);
  t.identification = Since(ta);
  note(fmt::format("identified G_n(s) = {:.2f}/(s + {:.2f}), R^2 = {:.5f} ({:.0f} s sweep {}-{} Hz, +-{} mm)",
                   id.model.gain, id.model.pole, id.r_squared, id.duration_s, id.f0_hz, id.f1_hz, id.amplitude_m / kMm));
  nominal = id.model;
  j["identification"] = {{"skipped", false},
                         {"gain_1_s", id.model.gain},
                         {"pole_1_s", id.model.pole},
                         {"r_squared", id.r_squared},
                         {"rms_error_mm", id.rms_error_m / kMm},
                         {"equation_error_model", {{"gain_1_s", id.equation_error_model.gain}, {"pole_1_s", id.equation_error_model.pole}}},
                         {"sweep", {{"f0_hz", id.f0_hz}, {"f1_hz", id.f1_hz}, {"duration_s", id.duration_s},
                                    {"amplitude_mm", id.amplitude_m / kMm}}},
                         {"seed_000_eq17", {{"gain_1_s", 166.5}, {"pole_1_s", 169.3}}}};
  j["identification"]["phase_lead_ms_at_3p5hz_of_inverse"] = CompensatorLead(id.model.pole, id.model.gain) * 1e3;
  return nominal;
}

// The compensator: given (then it is the nominal model when the identification is skipped), given
// pole with the identified ratio (Eq. 20), or the nominal inverse; none without a transfer system.
CompensatorChoice ChooseCompensator(const RotorRtdsSetup& c, FirstOrderTs& nominal) {
  CompensatorChoice k;
  if (c.compensation_model != "first_order_inverse" || c.actuator_model == "none") return k;
  if (c.comp_gain && c.comp_pole) {
    k.a = *c.comp_pole;
    k.b = *c.comp_gain;
    if (c.identification_skip) nominal = {k.b, k.a};
  } else if (c.comp_pole) {
    k.a = *c.comp_pole;
    k.b = k.a * nominal.gain / nominal.pole;
  } else {
    k.a = nominal.pole;
    k.b = nominal.gain;
  }
  return k;
}

// summary.json `compensator`: the model, and its phase lead at 3.5 Hz against the nominal inverse.
nlohmann::json CompensatorJson(const RotorRtdsSetup& c, const CompensatorChoice& k, const FirstOrderTs& nominal) {
  nlohmann::json comp = {{"model", c.actuator_model == "none" ? "none (direct coupling)" : c.compensation_model}};
  if (k.a > 0) {
    const double lead = CompensatorLead(k.a, k.b), lead_nom = CompensatorLead(nominal.pole, nominal.gain);
    comp["gain_1_s"] = k.b;
    comp["pole_1_s"] = k.a;
    comp["phase_lead_ms_at_3p5hz"] = lead * 1e3;
    comp["nominal_phase_lead_ms_at_3p5hz"] = lead_nom * 1e3;
    comp["residual_delay_ms_vs_nominal"] = (lead_nom - lead) * 1e3;
  }
  return comp;
}

// (b) Predicted critical delay (seed 000 Sec. 4, scenario/rotor_stability.h), printed before the
// test starts; the quick prediction (no spectral verification unless stability.verify = true).
PredictionResult PredictStep(const Scenario& s, const CompensatorChoice& k, const FirstOrderTs& nominal,
                             const Note& note, PhaseTimes& t) {
  PredictionResult out;
  auto ta = Clock::now();
  const auto pr = PredictRotorStability(s, /*verify=*/false);
  t.prediction = Since(ta);
  out.json = RotorStabilityJson(pr);
  out.critical_delay_s = pr.critical_delay_s;
  if (std::isfinite(out.critical_delay_s)) out.crossing_rad_s = pr.crossing_frequency_rad_s;
  note(std::isfinite(out.critical_delay_s)
           ? fmt::format("predicted critical delay {:.2f} ms (slope {}, mode {}); compensator residual delay {:.2f} ms",
                         out.critical_delay_s * 1e3, pr.limiting_slope, pr.limiting_mode + 1,
                         k.a > 0 ? (CompensatorLead(nominal.pole, nominal.gain) - CompensatorLead(k.a, k.b)) * 1e3 : 0.0)
           : std::string("predicted: stable for all delays"));
  return out;
}

// summary.json `stability_prediction`, the model-based residual delay at the crossing and (b′)
// the crossing dwell (its time counts to the identification's).
void CrossingStep(const RotorRtdsSetup& c, const CompensatorChoice& k, const FirstOrderTs& nominal,
                  const PredictionResult& pr, nlohmann::json& j, const Note& note, PhaseTimes& t) {
  j["stability_prediction"] = pr.json;
  if (k.a > 0) {
    const double r = ResidualDelayAt(k.a, k.b, nominal, pr.crossing_rad_s, c.comp_extra_delay_s);
    j["compensator"]["residual_delay_ms_at_crossing"] = std::isfinite(r) ? nlohmann::json(r * 1e3) : nlohmann::json(nullptr);
  }
  if (c.crossing_check && c.actuator_model != "none") {
    auto ta = Clock::now();
    const CrossingCheck cc = MeasureCrossing(c, k.a, k.b, c.comp_extra_delay_s, pr.crossing_rad_s);
    t.identification += Since(ta);
    ReportCrossing(cc, pr.critical_delay_s, j["compensator"], note);
  }
}

// summary.json `steps`, `test` (what ran), `stop`, `failsafe`, `instability` (after a trip) and
// `gamma`.
void TestJson(const RotorRtdsSetup& c, const hybrid::HybridTest& test, const hybrid::RotorSubstructure& rotor,
              nlohmann::json& j) {
  const hybrid::StopInfo stop = test.stop();
  const auto& rec = test.recording();
  j["steps"] = test.parts().steps;
  j["test"] = {{"blade", c.blade.source},
               {"forcing", c.blade.forcing == structures::DamperForcing::kExact ? "exact" : "small_angle"},
               {"specimen", c.specimen_model},
               {"specimen_substeps", c.specimen_substeps},
               {"numerical_damper", c.numerical_model},
               {"numerical_substeps", c.numerical_substeps},
               {"actuator", c.actuator_model},
               {"specimen_cosimulated_by_rig", test.parts().specimen_in_actuator},
               {"load_cell", {{"inertia_compensation", c.load_cell.compensate}, {"yoke_mass_kg", c.load_cell.yoke_mass},
                              {"k_lc_kg", c.load_cell_k_lc}, {"k_lc_auto_tuned", c.load_cell_autotune}}},
               {"reference_length_mm", rotor.reference_length() / kMm}};
  j["stop"] = {{"reason", std::string(stop.reason)}, {"time_s", stop.time_s}};
  j["failsafe"] = FailsafeSummary(test.parts().failsafe, test.failsafe_watch());
  if (std::string_view(stop.reason).starts_with("failsafe:"))
    j["instability"] = InstabilitySummary(rec.data(rec.Find("z")), rec.data(rec.Find("x")), test.parts().time.dt(),
                                          static_cast<std::size_t>(stop.tick));
  j["gamma"] = {{"start_s", c.gamma.start_s}, {"ramp_s", c.gamma.ramp_s}, {"full_s", c.gamma.full_s()},
                {"reached_1", stop.time_s >= c.gamma.full_s()}};
}

// summary.json `envelope`: the rig's utilization over the whole run and over the tracking window
// (γ = 1 when reached: the seed's Fig. 9 data).
void EnvelopeJson(const RotorRtdsSetup& c, const hybrid::HybridTest& test, nlohmann::json& j) {
  const auto& es = test.envelope_stats();
  j["envelope"] = {{"force_kN", c.envelope.force_N / kKN},
                   {"velocity_mm_s", c.envelope.velocity_mps / kMm},
                   {"limit", c.envelope.limit},
                   {"max_utilization", es.max_utilization},
                   {"fraction_above_0p5", es.fraction_above_0p5()},
                   {"fraction_above_0p75", es.fraction_above_0p75()},
                   {"fraction_above_limit", es.fraction_above_limit()},
                   {"within_limit", es.max_utilization <= c.envelope.limit}};
  auto u = Tail(test.recording(), "utilization", TrackingStart(test, c.gamma));
  double mx = 0;
  std::size_t n5 = 0, n75 = 0, nl = 0;
  for (double e : u) {
    mx = std::max(mx, e);
    n5 += e > 0.5;
    n75 += e > 0.75;
    nl += e > c.envelope.limit;
  }
  const double n = u.empty() ? 1.0 : static_cast<double>(u.size());
  j["envelope"]["window"] = {{"start_s", static_cast<double>(TrackingStart(test, c.gamma)) * test.parts().time.dt()},
                             {"max_utilization", mx},
                             {"fraction_above_0p5", n5 / n},
                             {"fraction_above_0p75", n75 / n},
                             {"fraction_above_limit", nl / n},
                             {"within_limit", mx <= c.envelope.limit}};
}

// summary.json `tracking`: z − x over the γ = 1 part (or the whole run when γ = 1 was never
// reached), with the delay of x behind z when there is a transfer system.
void TrackingJson(const RotorRtdsSetup& c, const hybrid::HybridTest& test, nlohmann::json& j) {
  const hybrid::StopInfo stop = test.stop();
  const double dt = test.parts().time.dt();
  const std::size_t i0 = TrackingStart(test, c.gamma);
  auto z = Tail(test.recording(), "z", i0), x = Tail(test.recording(), "x", i0);
  nlohmann::json tr = {{"window_start_s", static_cast<double>(i0) * dt},
                       {"window_end_s", stop.time_s},
                       {"gamma_1_window", stop.time_s >= c.gamma.full_s()},
                       {"rms_error_mm", Rms(z, x) / kMm},
                       {"max_error_mm", MaxAbsDiff(z, x) / kMm}};
  if (c.actuator_model != "none") {
    try {
      auto d = analysis::EstimateDelay(z, x, dt, -0.05, 0.05);
      tr["delay_ms"] = d.lag_s * 1e3;
      tr["delay_correlation"] = d.correlation;
    } catch (const ConfigError& e) {
      tr["note"] = std::string("delay not estimated: ") + e.what();
    }
  }
  j["tracking"] = tr;
}

// summary.json `peaks` (the whole run) and `damper_force` (the tracking window).
void ForceJson(const RotorRtdsSetup& c, const hybrid::HybridTest& test, nlohmann::json& j) {
  const auto& rec = test.recording();
  const std::size_t i0 = TrackingStart(test, c.gamma);
  auto peak = [&](const char* name) { return analysis::PeakAbs(rec.data(rec.Find(name))); };
  j["peaks"] = {{"z_mm", peak("z") / kMm},          {"x_mm", peak("x") / kMm},
                {"z_dot_mm_s", peak("z_dot") / kMm}, {"v_mm_s", peak("v") / kMm},
                {"F_meas_kN", peak("F_meas") / kKN}, {"F_specimen_kN", peak("F_specimen") / kKN},
                {"F_num_kN", peak("F_num") / kKN},   {"F_fb_kN", peak("F_fb") / kKN}};
  auto fs_ = Tail(rec, "F_specimen", i0), fn = Tail(rec, "F_num", i0);
  auto rms = [](std::span<const double> v) {
    double q = 0;
    for (double e : v) q += e * e;
    return v.empty() ? 0.0 : std::sqrt(q / v.size());
  };
  j["damper_force"] = {{"window_start_s", static_cast<double>(i0) * test.parts().time.dt()},
                       {"specimen_rms_kN", rms(fs_) / kKN},
                       {"specimen_peak_kN", analysis::PeakAbs(fs_) / kKN},
                       {"numerical_rms_kN", rms(fn) / kKN},
                       {"numerical_peak_kN", analysis::PeakAbs(fn) / kKN},
                       {"specimen_minus_numerical_rms_kN", Rms(fs_, fn) / kKN}};
}

// scan.csv: one line per point of the Eq. (20) scan.
void WriteScanCsv(const std::string& out_dir, const CompensatorScan& scan, RunResult& res) {
  std::string csv = (fs::path(out_dir) / "scan.csv").string();
  std::ofstream f(csv);
  f << "a_1_s,b_1_s,extra_delay_ms,lead_ms_at_3p5hz,residual_delay_ms,residual_delay_ms_at_crossing,stop_reason,stop_time_s,"
       "rms_error_mm\n";
  for (const auto& p : scan.points)
    f << fmt::format("{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{},{},{:.6g},{:.6g}\n", p.a, p.b, p.extra_delay_s * 1e3,
                     p.lead_s * 1e3, p.residual_delay_s * 1e3,
                     std::isfinite(p.residual_delay_crossing_s) ? fmt::format("{:.6g}", p.residual_delay_crossing_s * 1e3) : "",
                     p.stop_reason, p.stop_time_s, p.rms_error_m / kMm);
  f.close();
  if (!f) throw std::runtime_error(fmt::format("{}: error writing the scan", csv));
  res.files.push_back(csv);
}

}  // namespace

RunResult RunRotorRtds(const Scenario& s, const RunOptions& o) {
  const RotorRtdsSetup c = ReadRotorRtds(s);
  auto t0 = Clock::now();
  RunResult res;
  res.summary = SummaryHeader(s, "rotor_rtds", o.mode);
  nlohmann::json& j = res.summary;
  j["rate_hz"] = c.rate_hz;
  j["duration_s"] = c.duration_s;
  const Note note = [&](const std::string& m) {
    if (o.message) o.message(m);
  };
  PhaseTimes t;
  // (a) identification, the compensator, (b) the prediction, (b′) the crossing dwell.
  FirstOrderTs nominal = IdentifyStep(c, j, note, t);
  const CompensatorChoice k = ChooseCompensator(c, nominal);
  j["compensator"] = CompensatorJson(c, k, nominal);
  const PredictionResult pr = PredictStep(s, k, nominal, note, t);
  CrossingStep(c, k, nominal, pr, j, note, t);

  // (c) The RTDS test.
  auto t_start = Clock::now();
  RotorRtdsSetup::Built built = c.MakeParts(k.a, k.b, c.comp_extra_delay_s);
  const hybrid::RotorSubstructure& rotor = *built.rotor;
  hybrid::GammaBlend& blend = *built.blend;
  hybrid::HybridTest test(std::move(built.parts));
  test.WatchStopFlag(o.stop_flag);
  // --mode lab: the rig with its co-simulated specimen, the LVDT and the load cell in `rths lab`
  // (the identification sweep and the crossing dwell above ran on the emulated rig in process).
  RemoteLab* remote = ConnectLab(test, o, c.rate_hz);
  // The live view's controls: the operator stop and `gamma` (null/NaN: follow the γ-ramp).
  runtime::ParameterRegistry params;
  if (o.live) DeclareLiveGamma(blend, params);
  // Virtual or realtime (the identification sweep and the prediction above run virtually).
  StepLoop loop(o, s, c.rate_hz, test.recording(), o.live ? LiveHooksFor(test, &params) : LiveHooks{});
  loop.Run([&] { return test.Step(); }, [&](const char* why) { test.RequestStop(why); },
           test.capacity(), static_cast<std::uint64_t>(test.parts().steps));
  if (remote) remote->Close();
  const hybrid::StopInfo stop = test.stop();
  t.test = Since(t_start);
  TestJson(c, test, rotor, j);
  EnvelopeJson(c, test, j);
  TrackingJson(c, test, j);
  ForceJson(c, test, j);

  // The Eq. (20) scan.
  CompensatorScan scan;
  if (c.scan_enabled && stop.reason != "signal") {
    auto ta = Clock::now();
    scan = ScanCompensator(c, nominal, o.stop_flag, pr.crossing_rad_s);
    t.scan = Since(ta);
    j["scan"] = ScanJson(scan, pr.critical_delay_s);
  }
  const double wall = Since(t0);
  j["timing"] = {{"wall_s", wall}, {"identification_s", t.identification}, {"prediction_s", t.prediction},
                 {"test_s", t.test}, {"scan_s", t.scan}};
  const auto& rec = test.recording();
  j["recording"] = {{"samples", rec.size()}, {"overflows", rec.overflows()}};
  if (remote) j["lab"] = LabJson(remote->client().stats(), o.lab);
  res.exit_code = stop.reason == "completed" ? 0 : 3;

  runtime::SignalFileInfo sfi{s.name, c.rate_hz, {{"kind", "rotor_rtds"}, {"mode", o.mode}, {"stop_reason", std::string(stop.reason)}, {"scenario_file", s.path}}};
  loop.Report(j, sfi);
  WriteRunFiles(o, rec, sfi, res);
  loop.FinishJournal(std::string(stop.reason), o.write_signals && !o.out_dir.empty());
  if (!o.out_dir.empty() && c.scan_enabled) WriteScanCsv(o.out_dir, scan, res);
  return res;
}

// --- the registry's entry (scenario/kinds.h) ---------------------------------------------------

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

namespace {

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

}  // namespace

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

}  // namespace rths::scenario
