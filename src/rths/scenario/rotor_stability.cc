#include "rths/scenario/rotor_stability.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <future>
#include <complex>
#include <limits>
#include <numbers>
#include <optional>

#include "rths/core/error.h"
#include "rths/scenario/build.h"
#include "rths/scenario/kinds.h"
#include "rths/scenario/table_reader.h"

namespace rths::scenario {
namespace {

using nlohmann::json;

json NumberOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json CountOrNull(int c) { return c >= 0 ? json(c) : json(nullptr); }
// [re, im], or null when not located (NaN).
json ComplexOrNull(std::complex<double> z) {
  if (!std::isfinite(z.real()) || !std::isfinite(z.imag())) return json(nullptr);
  return json::array({z.real(), z.imag()});
}

// Least-squares slopes of F = c1 min(v, vk) + c2 max(v − vk, 0); returns the sum of squares.
double FitAtKnee(const std::vector<double>& v, const std::vector<double>& f, double vk,
                 double* c1, double* c2) {
  double aa = 0, ab = 0, bb = 0, af = 0, bf = 0;
  for (std::size_t j = 0; j < v.size(); ++j) {
    const double a = std::min(v[j], vk), b = std::max(v[j] - vk, 0.0);
    aa += a * a;
    ab += a * b;
    bb += b * b;
    af += a * f[j];
    bf += b * f[j];
  }
  const double det = aa * bb - ab * ab;
  if (bb <= 0.0 || std::abs(det) <= 1e-14 * aa * bb) {
    *c1 = af / aa;  // no sample beyond the knee: one slope
    *c2 = *c1;
  } else {
    *c1 = (af * bb - bf * ab) / det;
    *c2 = (aa * bf - ab * af) / det;
  }
  double sse = 0;
  for (std::size_t j = 0; j < v.size(); ++j) {
    const double e = *c1 * std::min(v[j], vk) + *c2 * std::max(v[j] - vk, 0.0) - f[j];
    sse += e * e;
  }
  return sse;
}

// The steady force of d at the constant piston speeds v_max j / points for j = first, first +
// stride, ... (each from d.Reset()), written to force[j - 1].
void SampleSteadyForces(dampers::Damper& d, double v_max, int points, double command, int first,
                        int stride, std::vector<double>& force) {
  // Constant piston speed over a ±10 mm stroke (small enough for the variable-volume models),
  // force read at the end of the stroke.
  constexpr double kHalfStroke = 0.01, kStep = 1e-4;
  for (int j = first; j <= points; j += stride) {
    const double v = v_max * j / points;
    const int n = static_cast<int>(std::ceil(2.0 * kHalfStroke / (v * kStep)));
    const double h = 2.0 * kHalfStroke / (v * n);
    d.Reset();
    Motion m0{-kHalfStroke, v, 0.0};
    for (int k = 1; k <= n; ++k) {
      Motion m1{-kHalfStroke + v * h * k, v, 0.0};
      d.Advance(h, m0, m1, command);
      m0 = m1;
    }
    if (!d.healthy() || !std::isfinite(d.force()))
      throw ConfigError(fmt::format("damper '{}' became unhealthy at a constant {:.4g} mm/s while its "
                                    "steady characteristic was measured", d.name(), 1e3 * v));
    force[static_cast<std::size_t>(j - 1)] = d.force();
  }
  d.Reset();
}

}  // namespace

DamperSlopes FitDamperSlopes(dampers::Damper& d, double v_max, int points, double command,
                             dampers::Damper* second) {
  if (!(v_max > 0) || points < 3)
    throw ConfigError(fmt::format("FitDamperSlopes: v_max = {} and points = {}: need v_max > 0 and "
                                  "at least 3 points", v_max, points));
  DamperSlopes s;
  s.force_N.assign(static_cast<std::size_t>(points), 0.0);
  for (int j = 1; j <= points; ++j) s.velocity_mps.push_back(v_max * j / points);
  if (second) {  // every second speed on the other copy, in a second thread
    auto odd = std::async(std::launch::async, [&] {
      SampleSteadyForces(*second, v_max, points, command, 2, 2, s.force_N);
    });
    SampleSteadyForces(d, v_max, points, command, 1, 2, s.force_N);
    odd.get();
  } else {
    SampleSteadyForces(d, v_max, points, command, 1, 1, s.force_N);
  }
  // Knee search over the samples, then golden section between the neighbours of the best one.
  const auto& vs = s.velocity_mps;
  const auto& fs = s.force_N;
  double best = kInf, c1 = 0, c2 = 0;
  std::size_t jb = vs.size() - 1;
  for (std::size_t j = 0; j < vs.size(); ++j) {
    double a, b;
    const double e = FitAtKnee(vs, fs, vs[j], &a, &b);
    if (e < best) best = e, jb = j;
  }
  double lo = jb > 0 ? vs[jb - 1] : 0.5 * vs[0], hi = jb + 1 < vs.size() ? vs[jb + 1] : vs[jb];
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo), a, b;
  double f1 = FitAtKnee(vs, fs, x1, &a, &b), f2 = FitAtKnee(vs, fs, x2, &a, &b);
  for (int it = 0; it < 60 && hi - lo > 1e-9 * vs.back(); ++it) {
    if (f1 < f2) {
      hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo), f1 = FitAtKnee(vs, fs, x1, &a, &b);
    } else {
      lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo), f2 = FitAtKnee(vs, fs, x2, &a, &b);
    }
  }
  double vk = 0.5 * (lo + hi);
  double sse = FitAtKnee(vs, fs, vk, &c1, &c2);
  if (FitAtKnee(vs, fs, vs[jb], &a, &b) < sse) vk = vs[jb], sse = FitAtKnee(vs, fs, vk, &c1, &c2);
  s.c1 = c1;
  s.c2 = c2;
  s.knee_velocity_mps = vk;
  s.rms_error_N = std::sqrt(sse / static_cast<double>(vs.size()));
  return s;
}

analysis::DelaySystem BladeDamperDelaySystem(const structures::RotorBlade& blade, double c,
                                             int azimuth_samples) {
  using structures::kBladeModes;
  const auto& p = blade.params();
  analysis::DelaySystem sys;
  sys.M = Eigen::MatrixXd::Zero(kBladeModes, kBladeModes);
  sys.C = sys.M;
  sys.K = sys.M;
  sys.Kd = sys.M;
  const structures::ModalVector w = blade.NaturalFrequencies();
  for (int i = 0; i < kBladeModes; ++i) {
    const double I = p.modes[i].inertia;
    sys.M(i, i) = I;
    sys.C(i, i) = 2.0 * p.modes[i].damping_ratio * w(i) * I;
    sys.K(i, i) = w(i) * w(i) * I;
  }
  Eigen::MatrixXd ggt = Eigen::MatrixXd::Zero(kBladeModes, kBladeModes);
  const structures::ModalVector zero = structures::ModalVector::Zero();
  structures::DamperKinematics k;
  for (int j = 0; j < azimuth_samples; ++j) {
    blade.Kinematics(2.0 * std::numbers::pi * j / azimuth_samples, zero, zero, k);
    const structures::ModalVector g = k.jacobian.transpose() * k.axis;
    ggt += g * g.transpose();
  }
  sys.Cd = (c / azimuth_samples) * ggt;
  return sys;
}

StabilitySettings ReadStabilitySettings(const Scenario& s, bool verify) {
  if (s.root.contains("stability") && !s.root["stability"].as_table())
    throw ConfigError::At(s.path, "stability", "", "must be a table", "[stability] (docs/scenarios.md)");
  TableReader st(s.root["stability"].as_table(), s.path, "stability");
  StabilitySettings out;
  out.v_max = 1e-3 * st.Number("velocity_max_mm_s", 450.0, 1e-3, 1e5);
  out.points = static_cast<int>(st.Integer("points", 40, 3, 10000));
  out.command = st.Number("command", 0.0, -1e6, 1e6);
  out.azimuth_samples = static_cast<int>(st.Integer("azimuth_samples", 72, 1, 100000));
  out.c1 = st.OptionalNumber("c1_N_s_per_m", 1e-9, 1e12);
  out.c2 = st.OptionalNumber("c2_N_s_per_m", 1e-9, 1e12);
  if (out.c1.has_value() != out.c2.has_value())
    st.Fail(out.c1 ? "c2_N_s_per_m" : "c1_N_s_per_m", "is required when the other slope is given",
            "both c1_N_s_per_m and c2_N_s_per_m, or neither (fitted to the damper model)");
  out.verify = st.Bool("verify", verify);
  st.CheckUnknown();
  return out;
}

RotorStabilityPrediction PredictRotorStability(const Scenario& s, bool verify) {
  RotorStabilityPrediction out;
  const toml::table* blade_t = s.root["blade"].as_table();
  if (s.root.contains("blade") && !blade_t)
    throw ConfigError::At(s.path, "blade", "", "must be a table", "[blade] with file, forcing");
  out.blade = ReadBladeConfig(s, TableReader(blade_t, s.path, "blade"));
  const structures::RotorBlade blade(out.blade.params);

  const StabilitySettings set = ReadStabilitySettings(s, verify);
  const double v_max = set.v_max, command = set.command;
  const int points = set.points, az = set.azimuth_samples;
  const std::optional<double> c1 = set.c1, c2 = set.c2;
  analysis::DdeStabilityOptions opt;
  opt.verify = set.verify;

  int substeps = 1;
  const toml::table* damper_t = s.root["damper"].as_table();
  if (!damper_t && !c1)
    throw ConfigError::At(s.path, "damper", "", "is required to predict the stability (the specimen "
                          "damper is linearized), or give [stability] c1_N_s_per_m and c2_N_s_per_m");
  if (damper_t) {
    auto d = BuildDamper(s, TableReader(damper_t, s.path, "damper"), &out.damper_model, &substeps);
    if (!c1) {  // a second copy of the specimen samples half the speeds on another thread
      std::string model2;
      int substeps2 = 1;
      auto d2 = BuildDamper(s, TableReader(damper_t, s.path, "damper"), &model2, &substeps2);
      out.slopes = FitDamperSlopes(*d, v_max, points, command, d2.get());
    }
  }
  if (c1) {
    out.slopes.c1 = *c1;
    out.slopes.c2 = *c2;
    out.slopes.fitted = false;
  }

  // Spread of the damper's modal direction over the azimuth.
  {
    const structures::ModalVector zero = structures::ModalVector::Zero();
    structures::DamperKinematics k;
    std::vector<structures::ModalVector> gs;
    structures::ModalVector mean = structures::ModalVector::Zero();
    for (int j = 0; j < az; ++j) {
      blade.Kinematics(2.0 * std::numbers::pi * j / az, zero, zero, k);
      gs.push_back(k.jacobian.transpose() * k.axis);
      mean += gs.back() / az;
    }
    for (const auto& g : gs) out.g_variation = std::max(out.g_variation, (g - mean).norm() / mean.norm());
  }

  // The two slopes' analyses are independent: c2 on a second thread.
  const analysis::DelaySystem sys1 = BladeDamperDelaySystem(blade, out.slopes.c1, az);
  const analysis::DelaySystem sys2 = BladeDamperDelaySystem(blade, out.slopes.c2, az);
  auto c2_result =
      std::async(std::launch::async, [&] { return analysis::AnalyzeDelayStability(sys2, opt); });
  out.c1 = analysis::AnalyzeDelayStability(sys1, opt);
  out.c2 = c2_result.get();
  out.critical_delay_s = kInf;
  for (int k = 0; k < 2; ++k) {
    const analysis::DdeStabilityResult& r = k == 0 ? out.c1 : out.c2;
    if (!r.stable_for_all_delays && r.critical_delay_s < out.critical_delay_s) {
      out.critical_delay_s = r.critical_delay_s;
      out.crossing_frequency_rad_s = r.crossing_frequency_rad_s;
      out.limiting_slope = k == 0 ? std::string("c1") : std::string("c2");
      out.limiting_mode = r.crossing_mode;
    }
  }
  return out;
}

json StabilityJson(const analysis::DdeStabilityResult& r, const analysis::DdeStabilityOptions& opt) {
  json j;
  j["critical_delay_s"] = NumberOrNull(r.critical_delay_s);
  j["crossing_frequency_rad_s"] =
      r.stable_for_all_delays ? json(nullptr) : json(r.crossing_frequency_rad_s);
  j["stable_for_all_delays"] = r.stable_for_all_delays;
  j["crossing_mode"] = r.crossing_mode >= 0 ? json(r.crossing_mode + 1) : json(nullptr);
  j["crossing_mode_share"] = r.crossing_mode >= 0 ? json(r.crossing_mode_share) : json(nullptr);
  j["omega_max_rad_s"] = r.omega_max_rad_s;
  json cr = json::array();
  for (const auto& c : r.crossings) cr.push_back({{"omega_rad_s", c.omega_rad_s}, {"tau0_s", c.tau0_s}});
  j["crossings"] = cr;
  j["verification"] = {{"method", "chebyshev_collocation_infinitesimal_generator"},
                       {"chebyshev_nodes", r.verification_nodes},
                       {"verify_margin", opt.verify_margin},
                       {"rightmost_real_at_zero_delay", r.rightmost_real_at_zero},
                       {"rightmost_real_below", NumberOrNull(r.rightmost_real_below)},
                       {"rightmost_real_above", NumberOrNull(r.rightmost_real_above)},
                       {"verified", r.verified}};
  // The details of the check, present when it ran (dde_stability.h, "Verification").
  if (r.verification_nodes > 0) {
    json& v = j["verification"];
    v["certificate"] = "argument_principle_newton";
    v["chebyshev_nodes_check"] = r.verification_nodes_check;
    v["collocation_deviation"] = NumberOrNull(r.collocation_deviation);
    v["roots_right_half_plane_below"] = CountOrNull(r.roots_right_half_plane_below);
    v["roots_right_half_plane_above"] = CountOrNull(r.roots_right_half_plane_above);
    v["rightmost_root_below"] = ComplexOrNull(r.rightmost_root_below);
    v["rightmost_root_above"] = ComplexOrNull(r.rightmost_root_above);
    v["rightmost_certified"] = r.rightmost_certified;
    v["missed_by_crossing_search"] = r.missed_by_crossing_search;
    v["rightmost_by_bisection"] = r.rightmost_by_bisection;
  }
  json modes = json::array();
  for (const auto& m : r.modes) {
    const bool crosses = m.stable_without_delay && !m.result.delay_independent;
    modes.push_back({{"mode", m.index + 1},
                     {"natural_frequency_rad_s", m.natural_frequency_rad_s},
                     {"natural_frequency_hz", m.natural_frequency_rad_s / (2.0 * std::numbers::pi)},
                     {"modal", {{"m", m.modal.m}, {"c", m.modal.c}, {"k", m.modal.k},
                                {"c_e", m.modal.c_e}, {"k_e", m.modal.k_e}}},
                     {"stable_without_delay", m.stable_without_delay},
                     {"stable_for_all_delays", m.stable_without_delay && m.result.delay_independent},
                     {"critical_delay_s", crosses ? json(m.result.tau_s) : json(nullptr)},
                     {"crossing_frequency_rad_s", crosses ? json(m.result.omega_rad_s) : json(nullptr)}});
  }
  j["modes"] = modes;
  const bool has_limit = r.limiting_mode >= 0;
  j["limiting_mode"] = has_limit ? json(r.limiting_mode + 1) : json(nullptr);
  j["decoupled_critical_delay_s"] =
      has_limit ? json(r.modes[r.limiting_mode].result.tau_s) : json(nullptr);
  j["max_modal_coupling"] = NumberOrNull(r.max_modal_coupling);
  return j;
}

json RotorStabilityJson(const RotorStabilityPrediction& p) {
  const auto& bp = p.blade.params;
  auto mode_name = [&](int i) { return i >= 0 ? json(bp.modes[i].name) : json(nullptr); };
  auto kind_name = [](structures::BladeModeKind k) {
    return k == structures::BladeModeKind::kFlap ? "flap" : k == structures::BladeModeKind::kLag ? "lag" : "twist";
  };
  const analysis::DdeStabilityOptions opt;
  json j;
  j["system"] = "rotor_blade_with_delayed_damper";
  j["blade"] = {{"name", bp.name}, {"source", p.blade.source}};
  j["damper_model"] = p.damper_model.empty() ? json(nullptr) : json(p.damper_model);
  j["critical_delay_s"] = NumberOrNull(p.critical_delay_s);
  j["crossing_frequency_rad_s"] = std::isfinite(p.critical_delay_s) ? json(p.crossing_frequency_rad_s) : json(nullptr);
  j["stable_for_all_delays"] = !std::isfinite(p.critical_delay_s);
  j["limiting_slope"] = p.limiting_slope.empty() ? json(nullptr) : json(p.limiting_slope);
  j["limiting_mode"] = p.limiting_mode >= 0 ? json(p.limiting_mode + 1) : json(nullptr);
  j["limiting_mode_name"] = mode_name(p.limiting_mode);
  j["slopes"] = {{"c1_N_s_per_m", p.slopes.c1},
                 {"c2_N_s_per_m", p.slopes.c2},
                 {"fitted", p.slopes.fitted},
                 {"knee_velocity_mps", p.slopes.fitted ? json(p.slopes.knee_velocity_mps) : json(nullptr)},
                 {"fit_rms_error_N", p.slopes.fitted ? json(p.slopes.rms_error_N) : json(nullptr)}};
  j["damper_direction_variation_over_azimuth"] = p.g_variation;
  j["c1"] = StabilityJson(p.c1, opt);
  j["c2"] = StabilityJson(p.c2, opt);
  // Per mode: the decoupled limits (seed 000 Eq. 19) under both slopes; the smaller one on top.
  json modes = json::array();
  for (int i = 0; i < structures::kBladeModes; ++i) {
    const auto& m1 = p.c1.modes[i];
    auto tau = [](const analysis::ModeStability& m) {
      return m.stable_without_delay && !m.result.delay_independent ? m.result.tau_s : kInf;
    };
    auto omega = [](const analysis::ModeStability& m) {
      return m.stable_without_delay && !m.result.delay_independent ? m.result.omega_rad_s : kInf;
    };
    const analysis::ModeStability* both[2] = {&p.c1.modes[i], &p.c2.modes[i]};
    const int lim = tau(*both[1]) < tau(*both[0]) ? 1 : 0;
    const double t = tau(*both[lim]);
    json e = {{"mode", i + 1},
              {"name", bp.modes[m1.index].name},
              {"kind", kind_name(bp.modes[m1.index].kind)},
              {"natural_frequency_hz", m1.natural_frequency_rad_s / (2.0 * std::numbers::pi)},
              {"critical_delay_s", NumberOrNull(t)},
              {"crossing_frequency_rad_s", NumberOrNull(omega(*both[lim]))},
              {"stable_for_all_delays", !std::isfinite(t)},
              {"limiting_slope", std::isfinite(t) ? json(lim == 0 ? "c1" : "c2") : json(nullptr)},
              {"c1_critical_delay_s", NumberOrNull(tau(*both[0]))},
              {"c2_critical_delay_s", NumberOrNull(tau(*both[1]))}};
    modes.push_back(e);
  }
  j["modes"] = modes;
  return j;
}

std::string FormatRotorStability(const RotorStabilityPrediction& p) {
  const auto& bp = p.blade.params;
  std::string s = fmt::format(
      "stability: blade '{}' with the {} damper linearized as c1 = {:.4g} N s/m (valves closed) and "
      "c2 = {:.4g} N s/m (one open){}\n",
      bp.name, p.damper_model.empty() ? "given" : p.damper_model, p.slopes.c1, p.slopes.c2,
      p.slopes.fitted ? fmt::format(", knee at {:.4g} mm/s", 1e3 * p.slopes.knee_velocity_mps) : std::string());
  for (auto [r, name] : {std::pair{&p.c1, "c1"}, {&p.c2, "c2"}}) {
    if (r->stable_for_all_delays) {
      s += fmt::format("  {}: stable for all delays\n", name);
    } else {
      s += fmt::format("  {}: coupled critical delay {:.4g} ms at {:.4g} Hz, mostly mode {} ({}){}\n", name,
                       1e3 * r->critical_delay_s, r->crossing_frequency_rad_s / (2 * std::numbers::pi),
                       r->crossing_mode + 1, bp.modes[r->crossing_mode].name,
                       r->verified ? ", verified by the rightmost root" : ", NOT verified by the rightmost root");
      if (r->limiting_mode >= 0)
        s += fmt::format("      decoupled (seed 000 Eq. 19): {:.4g} ms, mode {} ({})\n",
                         1e3 * r->modes[r->limiting_mode].result.tau_s, r->limiting_mode + 1,
                         bp.modes[r->limiting_mode].name);
    }
  }
  if (std::isfinite(p.critical_delay_s))
    s += fmt::format("  predicted critical delay: {:.4g} ms, set by slope {} and mode {} ({})\n",
                     1e3 * p.critical_delay_s, p.limiting_slope, p.limiting_mode + 1,
                     bp.modes[p.limiting_mode].name);
  else
    s += "  predicted: stable for all delays under both slopes\n";
  return s;
}

StabilityReport RotorStabilityReport(const Scenario& s) {
  const RotorStabilityPrediction p = PredictRotorStability(s);
  StabilityReport r;
  r.json = RotorStabilityJson(p);
  r.json["file"] = s.path;
  r.text = fmt::format("rotor blade ({} modes) with a delayed damper\n", structures::kBladeModes) + FormatRotorStability(p);
  return r;
}

}  // namespace rths::scenario
