#include "rths/scenario/characterization.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>

#include "rths/analysis/metrics.h"
#include "rths/core/error.h"
#include "rths/core/recording.h"
#include "rths/core/time.h"
#include "rths/core/units.h"
#include "rths/dampers/bmm_damper.h"
#include "rths/excitation/record_reader.h"
#include "rths/matlab/mat_file.h"
#include "rths/runtime/signal_files.h"
#include "rths/hybrid/hybrid_test.h"
#include "rths/hybrid/prescribed_motion.h"
#include "rths/runtime/parameters.h"
#include "rths/scenario/build.h"
#include "rths/scenario/modes.h"
#include "rths/scenario/table_reader.h"

namespace rths::scenario {

bool IsCharacterization(const Scenario& s) {
  auto k = s.root["kind"].value<std::string>();
  return k && *k == "characterization";
}

namespace {

// The prescribed motion, as read from the [motion] table (see the header).
struct CharMotion {
  bool si = false;          // given in m (amplitude_m, velocity_m_s) rather than in mm
  bool is_record = false;   // type = "record"
  bool triangular = false;  // type = "triangular"
  double f = 0.0, X = 0.0, command = 0.0, settle = 0.5;
  int cycles = 0, ramp = 0;
  std::optional<double> temperature;
  // type = "record": a displacement record (m) from a MATLAB .mat file (matlab/mat_file.h),
  // imposed by linear interpolation (velocity: the slope of each sample interval).
  std::vector<double> rec_t, rec_x;
  std::string rec_file, rec_var;
};

// The record's file, variables and sample times.
void ReadRecordMotion(const Scenario& s, TableReader& t, CharMotion& m) {
  auto file = t.OptionalString("record");
  if (!file) t.Fail("record", "is required for type = \"record\": a .mat file with the displacement (m)");
  try {
    m.rec_file = excitation::FindDataFile(*file, s.dir).string();
  } catch (const ConfigError& e) {
    std::string msg = e.what();
    auto pos = msg.find("data file not found");
    throw ConfigError::At(s.path, t.Path("record"), fmt::format("\"{}\"", *file), pos == std::string::npos ? msg : msg.substr(pos));
  }
  m.rec_var = t.String("variable", "x");
  const auto tvar = t.OptionalString("time_variable");
  const auto dt = t.OptionalNumber("dt_s", 1e-9, 10.0);
  if (tvar.has_value() == dt.has_value())
    t.Fail(dt ? "time_variable" : "dt_s", "give exactly one of dt_s and time_variable for type = \"record\"");
  matlab::MatFile mf(m.rec_file);
  m.rec_x = mf.Vector(m.rec_var, "variable, displacement in m", 2, "expected an N×1 displacement with dt_s or time_variable");
  if (tvar) {
    m.rec_t = mf.Vector(*tvar, "time_variable, s", 2);
    if (m.rec_t.size() != m.rec_x.size())
      mf.Fail(*tvar, "time_variable, s",
              fmt::format("has {} element(s) but '{}' has {}", m.rec_t.size(), m.rec_var, m.rec_x.size()));
    for (std::size_t k = 1; k < m.rec_t.size(); ++k)
      if (!(m.rec_t[k] > m.rec_t[k - 1]))
        mf.Fail(*tvar, "time_variable, s", fmt::format("is not strictly increasing at element {}", k + 1));
    const double t0 = m.rec_t.front();
    for (double& tt : m.rec_t) tt -= t0;
  } else {
    for (std::size_t k = 0; k < m.rec_x.size(); ++k) m.rec_t.push_back(static_cast<double>(k) * *dt);
  }
  for (double x : m.rec_x) m.X = std::max(m.X, std::abs(x));
  m.f = 1.0 / m.rec_t.back();
  m.cycles = 1;
}

// One quantity given in m or in mm (not both): in m, or nothing.
std::optional<double> MetresOrMm(TableReader& t, const char* m_key, const char* mm_key, double max_m, bool& si, bool& mm) {
  auto in_m = t.OptionalNumber(m_key, 1e-9, max_m);
  auto in_mm = t.OptionalNumber(mm_key, 1e-6, max_m * 1e3);
  if (in_m && in_mm) t.Fail(mm_key, fmt::format("is also given as {}; give it once", m_key));
  si = si || in_m.has_value();
  mm = mm || in_mm.has_value();
  if (in_mm) return *in_mm * units::kMm;
  return in_m;
}

// Sine and triangular: exactly two of frequency, amplitude and velocity (triangular: the
// constant speed, period 4X/v; sine: the peak velocity X ω), in one set of units.
void ReadPeriodicMotion(TableReader& t, CharMotion& m) {
  bool mm = false;
  const auto amp = MetresOrMm(t, "amplitude_m", "amplitude_mm", 10.0, m.si, mm);
  const auto vel = MetresOrMm(t, "velocity_m_s", "velocity_amplitude_mm_s", 100.0, m.si, mm);
  const auto freq = t.OptionalNumber("frequency_hz", 1e-4, 1e3);
  if (m.si && mm) t.Fail(t.Has("amplitude_mm") ? "amplitude_mm" : "velocity_amplitude_mm_s",
                         "give the motion in m (amplitude_m, velocity_m_s) or in mm (amplitude_mm, velocity_amplitude_mm_s), not both");
  if (amp.has_value() + vel.has_value() + freq.has_value() != 2)
    t.Fail(freq ? (amp ? "velocity_m_s" : "amplitude_m") : "frequency_hz",
           "give exactly two of frequency_hz, the amplitude (amplitude_m or amplitude_mm) and the velocity "
           "(velocity_m_s or velocity_amplitude_mm_s)");
  if (freq) m.f = *freq;
  else m.f = m.triangular ? *vel / (4.0 * *amp) : *vel / (2 * M_PI * *amp);
  if (amp) m.X = *amp;
  else m.X = m.triangular ? *vel / (4.0 * m.f) : *vel / (2 * M_PI * m.f);
  if (m.triangular && t.Has("ramp_cycles")) t.Fail("ramp_cycles", "is for type = \"sine\" only");
  if (!m.triangular) m.ramp = static_cast<int>(t.Integer("ramp_cycles", 2, 0, 1000));
  m.cycles = static_cast<int>(t.Integer("cycles", 6, 1, 100000));
  m.settle = t.Number("settle_fraction", 0.5, 0.0, 0.95);
}

// The keys a characterization motion has, which once were top-level keys.
constexpr const char* kMotionKeys[] = {"amplitude_m", "amplitude_mm", "velocity_m_s", "velocity_amplitude_mm_s",
                                       "frequency_hz", "current_A", "command", "temperature_C", "cycles",
                                       "ramp_cycles", "settle_fraction", "record", "variable", "time_variable", "dt_s"};

// The motion is the [motion] table; a string `motion` or a motion key at top level is the old
// top-level layout, refused with how to write it as a table.
void RefuseTopLevelMotion(const Scenario& s) {
  if (const auto* n = s.root.get("motion"); n && !n->is_table())
    throw ConfigError::At(s.path, "motion", ShowNode(*n),
                          fmt::format("a characterization motion is the [motion] table: write the shape as motion.type "
                                      "([motion] then type = {}) and the other motion keys under [motion] with it",
                                      ShowNode(*n)));
  for (const char* k : kMotionKeys)
    if (const auto* n = s.root.get(k))
      throw ConfigError::At(s.path, k, ShowNode(*n),
                            fmt::format("is a motion key: a characterization motion is the [motion] table; write it as "
                                        "motion.{0} ([motion] then {0} = {1}; on the command line --set motion.{0}={1})",
                                        k, ShowNode(*n)));
}

CharMotion ReadMotion(const Scenario& s, TableReader& r) {
  RefuseTopLevelMotion(s);
  auto t = r.Sub("motion");
  if (!t.present()) r.Fail("motion", "is required for kind = \"characterization\": a [motion] table");
  CharMotion m;
  const std::string type = t.String("type", "sine", {"sine", "triangular", "record"});
  m.is_record = type == "record";
  m.triangular = type == "triangular";
  if (m.is_record) ReadRecordMotion(s, t, m);
  else ReadPeriodicMotion(t, m);
  if (t.Has("current_A") && t.Has("command")) t.Fail("command", "is also given as current_A; give the damper command once");
  m.command = t.Number(t.Has("current_A") ? "current_A" : "command", 0.0, -1e3, 1e3);
  m.temperature = t.OptionalNumber("temperature_C", -60.0, 200.0);
  if (m.is_record) m.si = true;
  t.CheckUnknown();
  return m;
}

// The prescribed motion of the loop's substructure (hybrid/prescribed_motion.h).
hybrid::MotionProfile ProfileOf(const CharMotion& m) {
  hybrid::MotionProfile p;
  p.shape = m.is_record ? hybrid::MotionProfile::Shape::kRecord
            : m.triangular ? hybrid::MotionProfile::Shape::kTriangular
                           : hybrid::MotionProfile::Shape::kSine;
  p.frequency_hz = m.f;
  p.amplitude_m = m.X;
  p.ramp_cycles = m.ramp;
  p.record_t_s = m.rec_t;
  p.record_x_m = m.rec_x;
  return p;
}

// Energy dissipated over the last full period T: ∫ F v dt over [t_end − T, t_end] by the
// trapezoid rule on the recorded power, the partial first interval interpolated linearly (the
// window need not start on a sample). Exact to O(h²), spectrally accurate for periodic loops.
double EnergyOfLastPeriod(std::span<const double> F, std::span<const double> V, const TimeBase& tb, Tick steps, double f) {
  double work = 0.0;
  const double T = 1.0 / f, dt = tb.dt();
  const std::size_t n = F.size();
  const double start = tb.TimeOf(steps) - T;
  for (std::size_t k = 1; k < n; ++k) {
    const double ta = tb.TimeOf(static_cast<Tick>(k - 1)), tb2 = tb.TimeOf(static_cast<Tick>(k));
    if (tb2 <= start) continue;
    double pa = F[k - 1] * V[k - 1], pb = F[k] * V[k];
    double a = ta;
    if (ta < start) {  // interpolate the power at the window start
      pa = pa + (pb - pa) * (start - ta) / dt;
      a = start;
    }
    work += 0.5 * (pa + pb) * (tb2 - a);
  }
  return work;
}

nlohmann::json MotionJson(const CharMotion& m) {
  const double w = 2 * M_PI * m.f;
  if (m.is_record)
    return {{"type", "record"}, {"record", m.rec_file}, {"variable", m.rec_var}, {"samples", m.rec_x.size()},
            {"record_duration_s", m.rec_t.back()}, {"max_abs_displacement_m", m.X}, {"current_A", m.command}};
  if (m.si) {
    nlohmann::json j = {{"type", m.triangular ? "triangular" : "sine"}, {"amplitude_m", m.X}, {"frequency_hz", m.f},
                        {"cycles", m.cycles}, {"current_A", m.command}, {"settle_fraction", m.settle}};
    j["velocity_m_s"] = m.triangular ? 4.0 * m.X * m.f : m.X * w;
    if (!m.triangular) j["ramp_cycles"] = m.ramp;
    return j;
  }
  if (m.triangular)  // the constant speed 4 X f
    return {{"type", "triangular"}, {"frequency_hz", m.f}, {"amplitude_mm", m.X / units::kMm},
            {"velocity_amplitude_mm_s", 4.0 * m.X * m.f / units::kMm}, {"cycles", m.cycles}, {"command", m.command}};
  return {{"frequency_hz", m.f}, {"amplitude_mm", m.X / units::kMm}, {"velocity_amplitude_mm_s", m.X * w / units::kMm},
          {"cycles", m.cycles}, {"ramp_cycles", m.ramp}, {"command", m.command}};
}

// Steady force: mean |F| over the constant-velocity parts. Triangular: the samples of each
// segment between reversals (t = 0, T/4, 3T/4, ...) after the first settle_fraction of it.
// Sine: the samples of the full-amplitude cycles where |v| >= 0.9 of the peak velocity.
nlohmann::json SteadyForceJson(const CharMotion& m, const Recording& rec, double t_end) {
  const double period = 1.0 / m.f, t_ramp = m.ramp / m.f, w = 2 * M_PI * m.f;
  auto F = rec.data(rec.Find("fd")), V = rec.data(rec.Find("vm")), Tt = rec.data(rec.Find("t"));
  double sum = 0, up = 0, down = 0;
  long n = 0, nu = 0, nd = 0;
  for (std::size_t k = 1; k < rec.size(); ++k) {
    const double t = Tt[k];
    bool use;
    if (m.triangular) {
      // Segment boundaries b_0 = 0, b_m = T/4 + (m − 1) T/2.
      const double u = (t - 0.25 * period) / (0.5 * period);
      const double start = u < 0 ? 0.0 : 0.25 * period + std::floor(u) * 0.5 * period;
      // The last segment ends with the run (a quarter period: the motion stops at x = 0).
      const double len = std::min(u < 0 ? 0.25 * period : 0.5 * period, t_end - start);
      use = t - start >= m.settle * len && t - start < len * (1 - 1e-9);
    } else {
      use = t >= t_ramp && std::abs(V[k]) >= 0.9 * m.X * w;
    }
    if (!use) continue;
    sum += std::abs(F[k]);
    ++n;
    if (V[k] > 0) { up += F[k]; ++nu; } else { down -= F[k]; ++nd; }
  }
  return {{"steady_force_N", n ? sum / n : 0.0}, {"steady_samples", n},
          {"steady_force_up_N", nu ? up / nu : 0.0}, {"steady_force_down_N", nd ? down / nd : 0.0}};
}

// summary.json `damper` (a motion in m or a record): the model and command; for a periodic
// motion the steady forces; for the BMM its temperature (and, periodic, its parameter set and
// yield stress).
nlohmann::json DamperJson(const Scenario& s, const CharMotion& m, const std::string& model, dampers::BmmDamper* bmm,
                          const Recording& rec, double t_end) {
  nlohmann::json d = {{"model", model}, {"current_A", m.command}};
  if (m.is_record) {
    if (bmm) d["temperature_C"] = bmm->temperature_C();
    return d;
  }
  d.update(SteadyForceJson(m, rec, t_end));
  if (bmm) {
    d["temperature_C"] = bmm->temperature_C();
    const auto set = s.root["damper"]["parameters"].value<std::string>();
    d["parameters"] = set.value_or("seed003_documented");
    d["tau1_Pa"] = bmm->FluidAt(m.command).tau1;
  }
  return d;
}

// What the scenario asks for, every key read (throws ConfigError).
struct CharSetup {
  const Scenario* scenario = nullptr;
  double rate = 1000.0;
  CharMotion m;
  std::string model;
  int substeps = 1;
  Tick steps = 0;
};

CharSetup ReadCharacterization(const Scenario& s) {
  TableReader r(&s.root, s.path, "");
  r.String("name", "");
  r.String("description", "");
  r.String("kind", "characterization", {"characterization"});
  CharSetup c;
  c.scenario = &s;
  c.rate = r.Number("rate_hz", 1000.0, 10.0, 1e6);
  c.m = ReadMotion(s, r);
  const bool damper_temperature = r.Sub("damper").Has("temperature_C");
  auto damper = BuildDamper(s, r.Sub("damper"), &c.model, &c.substeps);
  r.CheckUnknown();
  if (c.m.temperature) {
    if (!dynamic_cast<dampers::BmmDamper*>(damper.get()))
      r.Fail("motion.temperature_C", fmt::format("needs damper.model = \"bmm\" (model \"{}\" has no temperature)", c.model));
    if (damper_temperature) r.Fail("motion.temperature_C", "is also given as damper.temperature_C; give it once");
  }
  const TimeBase tb(c.rate);
  c.steps = tb.StepsIn((c.m.ramp + c.m.cycles) / c.m.f);
  if (c.steps < 4)
    r.Fail("motion", fmt::format("the motion lasts {} steps at {} Hz; it needs at least 4", c.steps, c.rate));
  return c;
}

// The parts of the test (hybrid/hybrid_test.h): the prescribed motion as the substructure, the
// damper with direct coupling at a unit interface scale, the held command; no failsafe limit
// but a non-finite force, which stops the test at once.
struct CharBuilt {
  hybrid::TestParts parts;
  dampers::BmmDamper* bmm = nullptr;
};

CharBuilt MakeCharParts(const CharSetup& c) {
  const Scenario& s = *c.scenario;
  CharBuilt b;
  hybrid::TestParts& p = b.parts;
  p.time = TimeBase(c.rate);
  p.steps = c.steps;
  p.substructure = std::make_unique<hybrid::PrescribedMotion>(ProfileOf(c.m), p.time);
  std::string model;
  p.damper = BuildDamper(s, TableReader(s.root["damper"].as_table(), s.path, "damper"), &model, &p.damper_substeps);
  b.bmm = dynamic_cast<dampers::BmmDamper*>(p.damper.get());
  if (c.m.temperature) b.bmm->set_temperature_C(*c.m.temperature);
  p.semi_active = std::make_unique<hybrid::HeldCurrent>(c.m.command);
  p.scaling = {1.0, 1.0};
  p.failsafe.detect_instability = false;
  p.safe_ramp_s = 0.0;
  p.channels = hybrid::CharacterizationChannels();
  return b;
}

// summary.json of a finished test.
nlohmann::json CharSummary(const CharSetup& c, const hybrid::HybridTest& test, dampers::BmmDamper* bmm,
                           const std::string& mode) {
  const Scenario& s = *c.scenario;
  const CharMotion& m = c.m;
  const Recording& rec = test.recording();
  const TimeBase tb(c.rate);
  const std::string reason(test.stop().reason);
  auto data = [&](const char* n) { return rec.data(rec.Find(n)); };
  auto peak = [&](const char* n) { return analysis::PeakAbs(data(n)); };
  nlohmann::json j = SummaryHeader(s, "characterization", mode);
  j["rate_hz"] = c.rate;
  j["duration_s"] = tb.TimeOf(c.steps);
  j["steps"] = c.steps;
  j["test"] = {{"damper", c.model}, {"damper_substeps", test.parts().damper_substeps}};
  j["motion"] = MotionJson(m);
  j["stop"] = {{"reason", reason}, {"time_s", rec.size() ? data("t").back() : 0.0}};
  j["peaks"] = {{"damper_force_kN", peak("fd") / units::kKN}, {"damper_force_N", peak("fd")},
                {"damper_velocity_mm_s", peak("vm") / units::kMm}, {"damper_stroke_mm", peak("xm") / units::kMm}};
  if (reason == "completed" && !m.is_record) {
    const double work = EnergyOfLastPeriod(data("fd"), data("vm"), tb, c.steps, m.f);
    j["energy_per_cycle_J"] = work;
    if (!m.triangular) {
      const double w = 2 * M_PI * m.f;
      j["equivalent_damping_N_s_per_m"] = work / (M_PI * w * m.X * m.X);
    }
  }
  if (m.si) j["damper"] = DamperJson(s, m, c.model, bmm, rec, tb.TimeOf(c.steps));
  return j;
}

}  // namespace

RunResult RunCharacterization(const Scenario& s, const RunOptions& o) {
  const CharSetup c = ReadCharacterization(s);
  CharBuilt built = MakeCharParts(c);
  dampers::BmmDamper* bmm = built.bmm;
  runtime::ParameterRegistry params;  // the live view's `current_scale`
  hybrid::HybridTest test(std::move(built.parts));
  if (o.live)
    test.SetCurrentScale(params.Add("current_scale", "1", "multiplier on the held damper command (1: as given)", 1.0, 0.0, 2.0));
  test.WatchStopFlag(o.stop_flag);
  RemoteLab* remote = ConnectLab(test, o, c.rate);  // --mode lab: the specimen in `rths lab`
  auto t0 = std::chrono::steady_clock::now();
  StepLoop loop(o, s, c.rate, test.recording(), o.live ? LiveHooksFor(test, &params) : LiveHooks{});
  loop.Run([&] { return test.Step(); }, [&](const char* why) { test.RequestStop(why); }, test.capacity(),
           static_cast<std::uint64_t>(c.steps));
  if (remote) remote->Close();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string reason(test.stop().reason);
  RunResult res;
  res.summary = CharSummary(c, test, bmm, o.mode);
  res.summary["timing"] = {{"wall_s", wall}};
  if (remote) res.summary["lab"] = LabJson(remote->client().stats(), o.lab);
  res.exit_code = reason == "completed" ? 0 : 3;
  runtime::SignalFileInfo sfi{s.name, c.rate,
                              {{"kind", "characterization"}, {"mode", o.mode}, {"stop_reason", reason}, {"scenario_file", s.path}}};
  loop.Report(res.summary, sfi);
  WriteRunFiles(o, test.recording(), sfi, res);
  loop.FinishJournal(reason, o.write_signals && !o.out_dir.empty());
  return res;
}

LabRig CharacterizationLabRig(const Scenario& s) { return PartsLabRig(MakeCharParts(ReadCharacterization(s)).parts); }

std::string FormatCharacterizationSummary(const nlohmann::json& j) {
  std::string out;
  const auto& mo = j["motion"];
  if (mo.value("type", "") == "record") {  // a displacement record (matlab/mat_file.h)
    out += fmt::format("{}: damper {} alone, displacement record {} ({}, {} samples, {:.3f} s, max |x| {:.3f} mm), {:.3f} A\n",
                       j["scenario"].get<std::string>(), j["test"]["damper"].get<std::string>(),
                       mo["record"].get<std::string>(), mo["variable"].get<std::string>(),
                       mo["samples"].get<std::size_t>(), mo["record_duration_s"].get<double>(),
                       mo["max_abs_displacement_m"].get<double>() * 1e3, mo["current_A"].get<double>());
  } else if (mo.contains("amplitude_m")) {  // a motion given in m (seed 003)
    const bool tri = mo["type"] == "triangular";
    out += fmt::format("{}: damper {} alone, {} {}, {:.3f} mm, {:.3f} A, {} cycles\n",
                       j["scenario"].get<std::string>(), j["test"]["damper"].get<std::string>(),
                       tri ? fmt::format("{:.4f} m/s", mo["velocity_m_s"].get<double>())
                           : fmt::format("{} Hz", mo["frequency_hz"].get<double>()),
                       tri ? "triangular" : "sine", mo["amplitude_m"].get<double>() * 1e3,
                       mo["current_A"].get<double>(), mo["cycles"].get<int>());
  } else {
    const bool tri = mo.value("type", "") == "triangular";
    out += fmt::format("{}: damper {} alone, {} Hz {}, {:.1f} mm/s {} ({:.3f} mm), {} cycles\n",
                       j["scenario"].get<std::string>(), j["test"]["damper"].get<std::string>(),
                       mo["frequency_hz"].get<double>(), tri ? "triangular" : "sine",
                       mo["velocity_amplitude_mm_s"].get<double>(), tri ? "constant speed" : "peak velocity",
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

std::vector<TableColumn> CharacterizationColumns() {
  return {{"stop", "stop_reason", "/stop/reason", 1.0, -1},
          {"F_peak [kN]", "peak_force_kN", "/peaks/damper_force_kN", 1.0, 3},
          {"x_peak [mm]", "peak_stroke_mm", "/peaks/damper_stroke_mm", 1.0, 2},
          {"v_peak [mm/s]", "peak_velocity_mm_s", "/peaks/damper_velocity_mm_s", 1.0, 1},
          {"E/cycle [J]", "energy_per_cycle_J", "/energy_per_cycle_J", 1.0, 3},
          {"c_eq [kN s/m]", "equivalent_damping_kN_s_per_m", "/equivalent_damping_N_s_per_m", 1e-3, 2},
          {"F_steady [N]", "steady_force_N", "/damper/steady_force_N", 1.0, 1}};
}

}  // namespace rths::scenario
