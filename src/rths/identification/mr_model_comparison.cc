#include "rths/identification/mr_model_comparison.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>

#include "rths/core/error.h"
#include "rths/core/random.h"
#include "rths/dampers/spencer_bouc_wen.h"

namespace rths::identification {
namespace {

constexpr double kDt = 1e-3;
const double kBandHz[] = {17.0, 17.5, 18.0};

std::unique_ptr<dampers::Damper> Truth(const MrComparisonSpec& s) {
  return std::make_unique<dampers::WithUnmodelledEffects>(std::make_unique<dampers::BmmDamper>(s.truth), s.effects);
}

ForceRecord Empty(std::string name, double seconds) {
  ForceRecord r;
  r.name = std::move(name);
  r.dt = kDt;
  const int n = static_cast<int>(std::lround(seconds / kDt)) + 1;
  r.x.reserve(n);
  return r;
}

void Measure(const MrComparisonSpec& s, ForceRecord& r, std::uint64_t seed) {
  auto d = Truth(s);
  r.force = SimulateForce(*d, r);
  NormalSource noise(seed);
  for (double& f : r.force) f += s.noise_N * noise.Next();
}

// Linear chirp f0 → f1 at amplitude a (phase-continuous).
ForceRecord Sweep(double current, double seconds) {
  ForceRecord r = Empty("sweep 1-4 Hz 10 mm " + std::to_string(current) + " A", seconds);
  const double f0 = 1.0, f1 = 4.0, a = 0.01;
  const int n = static_cast<int>(std::lround(seconds / kDt)) + 1;
  for (int i = 0; i < n; ++i) {
    const double t = i * kDt, f = f0 + (f1 - f0) * t / seconds;
    const double phase = 2 * std::numbers::pi * (f0 * t + 0.5 * (f1 - f0) * t * t / seconds);
    r.x.push_back(a * std::sin(phase));
    r.v.push_back(a * 2 * std::numbers::pi * f * std::cos(phase));
    r.command.push_back(current);
  }
  return r;
}

ForceRecord Sine(double f_hz, double a, double current, double seconds) {
  ForceRecord r = Empty(BandSineName(f_hz), seconds);
  const double w = 2 * std::numbers::pi * f_hz;
  const int n = static_cast<int>(std::lround(seconds / kDt)) + 1;
  for (int i = 0; i < n; ++i) {
    r.x.push_back(a * std::sin(w * i * kDt));
    r.v.push_back(a * w * std::cos(w * i * kDt));
    r.command.push_back(current);
  }
  return r;
}

ForceRecord TwoTone(double current, double seconds) {
  ForceRecord r = Empty("two-tone 1.5 + 6 Hz", seconds);
  const double w1 = 2 * std::numbers::pi * 1.5, w2 = 2 * std::numbers::pi * 6.0, a1 = 0.008,
               a2 = 0.0015;
  const int n = static_cast<int>(std::lround(seconds / kDt)) + 1;
  for (int i = 0; i < n; ++i) {
    const double t = i * kDt;
    r.x.push_back(a1 * std::sin(w1 * t) + a2 * std::sin(w2 * t + 0.7));
    r.v.push_back(a1 * w1 * std::cos(w1 * t) + a2 * w2 * std::cos(w2 * t + 0.7));
    r.command.push_back(current);
  }
  return r;
}

dampers::BmmParams BmmFrom(const dampers::BmmParams& base, const std::vector<double>& t) {
  dampers::BmmParams p = base;
  p.field_time_constant = 0.0;
  p.friction_force = t[0];
  p.correction_force = t[1];
  p.viscosity = t[2];
  p.maxwell_stiffness = t[3];
  p.delta = t[4];
  p.alpha = t[5];
  for (double& c : p.yield_stress_cubic) c *= t[6];
  return p;
}

dampers::SpencerBoucWenParams BoucWenBase() {
  dampers::SpencerBoucWenParams p = dampers::Spencer1997Params();
  const double s = 0.1;  // force level of the 3 kN prototype scaled to this damper
  p.c0a *= s;
  p.c0b *= s;
  p.k0 *= s;
  p.c1a *= s;
  p.c1b *= s;
  p.alpha_a *= s;
  p.alpha_b *= s;
  p.k1 = 50.0;    // accumulator, N/m
  p.x0 = -0.3;    // m: offset −k1 x0 = +15 N at rest (the correction force's place)
  p.v_max = 1.0;  // command = current, A
  return p;
}

dampers::SpencerBoucWenParams BoucWenFrom(const std::vector<double>& t) {
  dampers::SpencerBoucWenParams p = BoucWenBase();
  p.c0a = t[0];
  p.c0b = t[1];
  p.alpha_a = t[2];
  p.alpha_b = t[3];
  p.c1a = t[4];
  p.k0 = t[5];
  p.beta = p.gamma = t[6];
  p.eta = t[7];
  return p;
}

ModelScore Score(const DamperFactory& factory, const std::vector<FitParameter>& ps, const ForceFitResult& fit,
                 const std::vector<ForceRecord>& validation) {
  ModelScore m;
  for (const auto& p : ps) m.names.push_back(p.name);
  m.params = fit.params;
  m.fit_rmse_N = fit.rmse;
  m.evaluations = fit.evaluations;
  auto d = factory(fit.params);
  double sum = 0, band = 0;
  std::size_t n = 0;
  int bands = 0;
  for (const ForceRecord& r : validation) {
    const std::vector<double> f = SimulateForce(*d, r);
    for (std::size_t i = 0; i < f.size(); ++i) sum += (r.force[i] - f[i]) * (r.force[i] - f[i]);
    n += f.size();
    for (double hz : kBandHz) {
      if (r.name == BandSineName(hz)) {
        const std::size_t first = f.size() / 2;  // the second half: settled
        const double a_truth = HarmonicAmplitude(r.force, r.dt, hz, first);
        const double a_model = HarmonicAmplitude(f, r.dt, hz, first);
        band += std::abs(a_model / a_truth - 1.0);
        ++bands;
      }
    }
  }
  m.validation_rmse_N = std::sqrt(sum / static_cast<double>(n));
  if (bands) m.band_amplitude_error = band / bands;
  return m;
}

}  // namespace

std::string BandSineName(double hz) { return std::to_string(hz) + " Hz sine"; }

double HarmonicAmplitude(const std::vector<double>& x, double dt, double f_hz, std::size_t first) {
  double cc = 0, ss = 0, cs = 0, xc = 0, xs = 0, c1 = 0, s1 = 0, x1 = 0, n = 0;
  const double w = 2 * std::numbers::pi * f_hz;
  for (std::size_t i = first; i < x.size(); ++i) {
    const double c = std::cos(w * i * dt), s = std::sin(w * i * dt);
    cc += c * c, ss += s * s, cs += c * s, xc += x[i] * c, xs += x[i] * s;
    c1 += c, s1 += s, x1 += x[i], n += 1;
  }
  // Least squares on [1, cos, sin] (the mean is a nuisance).
  Eigen::Matrix3d a;
  a << n, c1, s1, c1, cc, cs, s1, cs, ss;
  const Eigen::Vector3d b(x1, xc, xs);
  const Eigen::Vector3d p = a.ldlt().solve(b);
  return std::hypot(p(1), p(2));
}

std::vector<ForceRecord> TruthIdentificationRecords(const MrComparisonSpec& s) {
  std::vector<ForceRecord> out;
  std::uint64_t seed = s.seed * 1000 + 1;
  for (double i : s.currents) {
    out.push_back(Sweep(i, s.sweep_seconds));
    Measure(s, out.back(), seed++);
  }
  return out;
}

std::vector<ForceRecord> TruthValidationRecords(const MrComparisonSpec& s) {
  std::vector<ForceRecord> out = {TwoTone(0.3, 1.5), TwoTone(0.7, 1.5)};
  for (double hz : kBandHz) out.push_back(Sine(hz, 5e-4, 0.4, 0.6));
  std::uint64_t seed = s.seed * 1000 + 500;
  for (ForceRecord& r : out) Measure(s, r, seed++);
  return out;
}

MrComparisonResult CompareMrModelsOnRecords(const std::vector<ForceRecord>& id, const std::vector<ForceRecord>& val,
                                            const MrFitSpec& s, bool in_sample) {
  if (id.empty()) throw ConfigError("compare MR models: no identification records");
  if (val.empty()) throw ConfigError("compare MR models: no validation records");
  for (const ForceRecord& r : val) r.Validate();
  MrComparisonResult res;
  res.in_sample = in_sample;
  double sq = 0;
  std::size_t n = 0;
  for (const ForceRecord& r : val)
    for (double f : r.force) sq += f * f, ++n;
  res.truth_validation_rms_N = std::sqrt(sq / static_cast<double>(n));

  ForceFitOptions o;
  o.global_evaluations = s.global_evaluations;
  o.local_evaluations = s.local_evaluations;
  o.seed = s.seed;
  o.skip_s = s.skip_s;

  // BMM: Table 2/3 bounds (F_f [0, 150] N, F_c [−50, 50] N, δ [0.05, 0.2], α [0.02, 0.04],
  // μ1 (0, 30] cP, K_mw [1, 2]e6 N/m), the τ1 cubic scaled in [0.2, 5].
  const std::vector<FitParameter> bmm_ps = {{"F_f", 0.0, 150.0, false},    {"F_c", -50.0, 50.0, false},
                                            {"mu1", 1e-3, 30e-3, true},     {"K_mw", 1e6, 2e6, false},
                                            {"delta", 0.05, 0.2, false},    {"alpha", 0.02, 0.04, false},
                                            {"tau1_scale", 0.2, 5.0, true}};
  const dampers::BmmParams base = s.bmm_base ? *s.bmm_base : dampers::Seed003BmmParams();
  base.Validate("BMM base", "parameters");
  const DamperFactory bmm = [base](const std::vector<double>& t) {
    return std::make_unique<dampers::BmmDamper>(BmmFrom(base, t));
  };
  if (s.progress) o.progress = [&](int e, double r) { s.progress("bmm", e, r); };
  res.bmm = Score(bmm, bmm_ps, FitDamperToRecords(bmm, id, bmm_ps, o), val);
  res.bmm_fitted = BmmFrom(base, res.bmm.params);

  const dampers::SpencerBoucWenParams bw0 = BoucWenBase();
  std::vector<FitParameter> bw_ps;
  for (auto [name, v] : {std::pair{"c0a", bw0.c0a}, {"c0b", bw0.c0b}, {"alpha_a", bw0.alpha_a},
                         {"alpha_b", bw0.alpha_b}, {"c1a", bw0.c1a}, {"k0", bw0.k0}, {"beta", bw0.beta},
                         {"eta", bw0.eta}})
    bw_ps.push_back({name, v / 30.0, v * 30.0, true});
  const DamperFactory bw = [](const std::vector<double>& t) {
    return std::make_unique<dampers::SpencerBoucWenDamper>(BoucWenFrom(t));
  };
  if (s.progress) o.progress = [&](int e, double r) { s.progress("bouc_wen", e, r); };
  res.bouc_wen = Score(bw, bw_ps, FitDamperToRecords(bw, id, bw_ps, o), val);
  return res;
}

MrComparisonResult CompareMrModels(const MrComparisonSpec& s) {
  MrFitSpec fit = s;
  if (!fit.bmm_base) fit.bmm_base = s.truth;
  return CompareMrModelsOnRecords(TruthIdentificationRecords(s), TruthValidationRecords(s), fit, false);
}

nlohmann::json MrComparisonResult::ToJson() const {
  auto one = [](const ModelScore& m) {
    nlohmann::json p;
    for (std::size_t k = 0; k < m.names.size(); ++k) p[m.names[k]] = m.params[k];
    return nlohmann::json{{"parameters", p},
                          {"fit_rmse_N", m.fit_rmse_N},
                          {"validation_rmse_N", m.validation_rmse_N},
                          {"band_17_18Hz_amplitude_error",
                           m.band_amplitude_error ? nlohmann::json(*m.band_amplitude_error) : nlohmann::json()},
                          {"evaluations", m.evaluations}};
  };
  using S = Seed003Comparison;
  return {{"bmm", one(bmm)},
          {"bouc_wen", one(bouc_wen)},
          {"truth_validation_rms_N", truth_validation_rms_N},
          {"validation", in_sample ? "in-sample" : "held-out"},
          {"seed003", {{"bmm_rmse_N", S::kBmmRmseN}, {"bouc_wen_rmse_N", S::kBoucWenRmseN},
                       {"bmm_band_error", S::kBmmBandError}, {"bouc_wen_band_error", S::kBoucWenBandError}}}};
}

std::string MrComparisonResult::ToCsv() const {
  using S = Seed003Comparison;
  std::string out =
      "model,validation_rmse_N,seed003_rmse_N,band_17_18Hz_amplitude_error_pct,seed003_band_error_pct,"
      "fit_rmse_N,evaluations,truth_validation_rms_N\n";
  auto row = [&](const char* name, const ModelScore& m, double seed_rmse, double seed_band) {
    const std::string band = m.band_amplitude_error ? fmt::format("{:.6g}", 100.0 * *m.band_amplitude_error) : "";
    out += fmt::format("{},{:.6g},{:.6g},{},{:.6g},{:.6g},{},{:.6g}\n", name, m.validation_rmse_N, seed_rmse, band,
                       100.0 * seed_band, m.fit_rmse_N, m.evaluations, truth_validation_rms_N);
  };
  row("bmm", bmm, S::kBmmRmseN, S::kBmmBandError);
  row("bouc_wen", bouc_wen, S::kBoucWenRmseN, S::kBoucWenBandError);
  return out;
}

std::string MrComparisonResult::ToText() const {
  using S = Seed003Comparison;
  std::string out;
  if (in_sample)
    out += "*** IN-SAMPLE VALIDATION: the models are scored on their own identification records (no held-out\n"
           "*** data was given); the validation RMSE is a fit quality, not a prediction error.\n";
  out += fmt::format("{:<10}{:>22}{:>12}{:>26}{:>12}{:>16}{:>8}\n", "model", "validation RMSE [N]",
                                "seed [N]", "17-18 Hz amp. error [%]", "seed [%]", "fit RMSE [N]", "evals");
  auto row = [&](const char* name, const ModelScore& m, double seed_rmse, double seed_band) {
    const std::string band = m.band_amplitude_error ? fmt::format("{:.1f}", 100.0 * *m.band_amplitude_error) : "--";
    out += fmt::format("{:<10}{:>22.1f}{:>12.1f}{:>26}{:>12.1f}{:>16.1f}{:>8}\n", name, m.validation_rmse_N,
                       seed_rmse, band, 100.0 * seed_band, m.fit_rmse_N, m.evaluations);
  };
  row("BMM", bmm, S::kBmmRmseN, S::kBmmBandError);
  row("Bouc-Wen", bouc_wen, S::kBoucWenRmseN, S::kBoucWenBandError);
  out += fmt::format("{} validation force RMS {:.1f} N (the scale of the RMSEs)\n", in_sample ? "in-sample" : "held-out",
                     truth_validation_rms_N);
  if (!bmm.band_amplitude_error && !bouc_wen.band_amplitude_error)
    out += "17-18 Hz amplitude error: -- (the validation set has no 17, 17.5, 18 Hz band sines)\n";
  return out;
}

void WriteComparisonFiles(const MrComparisonResult& r, const MrComparisonSpec& s, const std::string& dir) {
  const nlohmann::json spec = {{"global_evaluations", s.global_evaluations},
               {"local_evaluations", s.local_evaluations},
               {"seed", s.seed},
               {"noise_N", s.noise_N},
               {"currents_A", s.currents},
               {"sweep_seconds", s.sweep_seconds},
               {"truth_effects",
                {{"field_lag_s", s.effects.field_lag_s}, {"dahl_stiffness_N_per_m", s.effects.dahl_stiffness},
                 {"dahl_force_N", s.effects.dahl_force}, {"moving_mass_kg", s.effects.moving_mass_kg}}},
               {"truth_tau1_at_0p4A_Pa", s.truth.YieldStressAt(0.4)}};
  const std::string header = fmt::format(
      "BMM vs Bouc-Wen comparator (seed 003 \"Test for MR damper model\"), both identified on the emulated truth "
      "damper\n(BMM + {} ms field lag + Dahl friction {} N + {} kg + {} N noise; tau1(0.4 A) = {:.0f} Pa), "
      "{} + {} evaluations per model, seed {}\n",
      1e3 * s.effects.field_lag_s, s.effects.dahl_force, s.effects.moving_mass_kg, s.noise_N, s.truth.YieldStressAt(0.4),
      s.global_evaluations, s.local_evaluations, s.seed);
  WriteComparisonFiles(r, spec, header, dir);
}

void WriteComparisonFiles(const MrComparisonResult& r, const nlohmann::json& spec, const std::string& header,
                          const std::string& dir) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  nlohmann::json j = r.ToJson();
  j["spec"] = spec;
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"comparison.json", j.dump(2) + "\n"},
                                   {"comparison.csv", r.ToCsv()},
                                   {"comparison.txt", header + r.ToText()}}) {
    const fs::path path = fs::path(dir) / name;
    std::ofstream f(path);
    f << text;
    f.close();
    if (!f) throw std::runtime_error(path.string() + ": error writing the comparison table");
  }
}

}  // namespace rths::identification
