#include "rths/scenario/rotor_steady_state.h"

#include "rths/scenario/rotor_stability.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "rths/core/error.h"
#include "rths/runtime/signal_files.h"
#include "rths/scenario/build.h"
#include "rths/scenario/table_reader.h"

namespace rths::scenario {
namespace {

constexpr const char* kRootNames[] = {"root_Fx", "root_Fy", "root_Fz", "root_Mx", "root_My", "root_Mz"};

}  // namespace

bool IsRotorSteadyState(const Scenario& s) {
  auto k = s.root["kind"].value<std::string>();
  return k && *k == "rotor_steady_state";
}

BuiltRotorSteadyState BuildRotorSteadyState(const Scenario& s) {
  TableReader r(&s.root, s.path, "");
  r.String("name", "");
  r.String("description", "");
  r.String("kind", "rotor_steady_state", {"rotor_steady_state"});
  BladeConfig blade = ReadBladeConfig(s, r.Sub("blade"));
  // [stability] is for `rths stability` (scenario/rotor_stability.h); checked here, not used.
  r.Accept("stability");
  ReadStabilitySettings(s);

  hybrid::RotorSteadyStateParams p;
  p.forcing = blade.forcing;
  auto c = r.Sub("coupling");
  p.rotor_steps_per_rev = static_cast<int>(c.Integer("rotor_steps_per_rev", p.rotor_steps_per_rev, 4, 1000000));
  p.damper_substeps = static_cast<int>(c.Integer("damper_substeps", p.damper_substeps, 1, 100000));
  p.max_revolutions = static_cast<int>(c.Integer("max_revolutions", p.max_revolutions, 2, 100000));
  p.periodicity_threshold = c.Number("periodicity_threshold", p.periodicity_threshold, 1e-14, 0.5);
  p.extrapolation_revolutions = static_cast<int>(
      c.Integer("extrapolation_revolutions", p.extrapolation_revolutions, 0, hybrid::RotorSteadyState::kMaxExtrapolation));
  p.piston_motion = c.String("piston_motion", "held", {"held", "interpolated"}) == "held"
                        ? hybrid::PistonMotion::kHeld
                        : hybrid::PistonMotion::kInterpolated;
  c.CheckUnknown();
  if (p.rotor_steps_per_rev % blade.params.blades != 0)
    c.Fail("rotor_steps_per_rev",
           fmt::format("must be a multiple of the number of blades ({}) so that every blade's phase "
                       "falls on the azimuth grid",
                       blade.params.blades));

  auto sa = r.Sub("semi_active");
  p.p1 = sa.Number("p1", 0.0, -10.0, 10.0);
  p.p2 = sa.Number("p2", 0.0, -10.0, 10.0);
  p.epsilon_v = sa.Number("epsilon_v", p.epsilon_v, 1e-6, 1.0);
  p.x_v_min = sa.Number("x_v_min", p.x_v_min, 0.0, 0.999);
  p.activity_harmonic = static_cast<int>(sa.Integer("harmonic", p.activity_harmonic, 1, 100));
  sa.CheckUnknown();

  BuiltRotorSteadyState b;
  auto out = r.Sub("hub_loads");
  const std::string dl = out.String("damper", "internal", {"internal", "couple", "reaction"});
  p.hub_damper_load = dl == "internal" ? hybrid::HubDamperLoad::kInternal
                      : dl == "couple" ? hybrid::HubDamperLoad::kCouple
                                       : hybrid::HubDamperLoad::kReaction;
  if (out.Has("harmonics")) {
    for (double v : out.NumberArray("harmonics")) {
      if (!(v >= 1 && v < p.rotor_steps_per_rev / 2.0 && v == std::floor(v)))
        out.Fail("harmonics",
                 fmt::format("has {}: harmonics are integers n/rev with 1 <= n < rotor_steps_per_rev/2 = {}",
                             v, p.rotor_steps_per_rev / 2));
      b.hub_harmonics.push_back(static_cast<int>(v));
    }
  } else {
    b.hub_harmonics = {blade.params.blades};
  }
  out.CheckUnknown();

  int substeps_unused = 1;
  auto damper = BuildDamper(s, r.Sub("damper"), &b.damper_model, &substeps_unused);
  r.CheckUnknown();
  b.blade_source = blade.source;
  b.model = std::make_unique<hybrid::RotorSteadyState>(std::move(blade.params), std::move(damper), p);
  return b;
}

nlohmann::json RotorSteadyStateSummary(const Scenario& s, const BuiltRotorSteadyState& b,
                                       const char* stop_reason) {
  const hybrid::RotorSteadyState& m = *b.model;
  const auto& p = m.params();
  const auto& res = m.result();
  const int nb = m.blade().params().blades;
  nlohmann::json j = SummaryHeader(s, "rotor_steady_state");
  j["stop"] = {{"reason", stop_reason}, {"revolutions", res.revolutions}};
  j["blade"] = {{"source", b.blade_source},
                {"name", m.blade().params().name},
                {"blades", nb},
                {"rotor_speed_rad_s", m.blade().rotor_speed()},
                {"forcing", p.forcing == structures::DamperForcing::kExact ? "exact" : "small_angle"}};
  j["coupling"] = {{"rotor_steps_per_rev", p.rotor_steps_per_rev},
                   {"damper_substeps", p.damper_substeps},
                   {"scheme", fmt::format("{}:{}", p.rotor_steps_per_rev, p.damper_substeps)},
                   {"damper_substep_deg", 360.0 / (p.rotor_steps_per_rev * p.damper_substeps)},
                   {"piston_motion", p.piston_motion == hybrid::PistonMotion::kHeld ? "held" : "interpolated"},
                   {"extrapolation_revolutions", p.extrapolation_revolutions},
                   {"max_revolutions", p.max_revolutions}};
  j["periodicity"] = {{"converged", res.converged},
                      {"revolutions", res.revolutions},
                      {"residual", std::isfinite(res.residual) ? nlohmann::json(res.residual) : nlohmann::json(nullptr)},
                      {"threshold", p.periodicity_threshold},
                      {"extrapolations", res.extrapolations}};
  auto harmonics = [&](int n) {
    nlohmann::json h;
    for (int l = 0; l < 6; ++l) {
      const hybrid::Harmonic c = m.HubHarmonic(l, n);
      h[kHubLoadNames[l]] = {{"cos", c.cos}, {"sin", c.sin}, {"amplitude", c.amplitude()}};
    }
    return h;
  };
  j["hub_damper_load"] = p.hub_damper_load == hybrid::HubDamperLoad::kInternal ? "internal"
                         : p.hub_damper_load == hybrid::HubDamperLoad::kCouple ? "couple"
                                                                               : "reaction";
  j[fmt::format("hub_loads_{}rev", nb)] = harmonics(nb);
  nlohmann::json hh = nlohmann::json::object();
  for (int n : b.hub_harmonics) hh[fmt::format("{}", n)] = harmonics(n);
  j["hub_harmonics"] = hh;
  // One blade's rotating-frame root loads at N_b − 1 and N_b + 1 (/rev): the in-plane ones make
  // the N_b/rev in-plane hub forces.
  nlohmann::json rh = nlohmann::json::object();
  const auto& rl = m.history().root_loads;
  for (int n : {nb - 1, nb + 1}) {
    nlohmann::json h;
    for (int l = 0; l < 6; ++l) {
      const hybrid::Harmonic c =
          hybrid::HarmonicOf(rl.data() + l, static_cast<int>(rl.rows()), n, 6);
      h[kRootNames[l] + 5] = {{"cos", c.cos}, {"sin", c.sin}, {"amplitude", c.amplitude()}};
    }
    rh[fmt::format("{}", n)] = h;
  }
  j["root_load_harmonics"] = rh;
  j["J_XY"] = m.JXY();
  double stroke = 0;
  for (double y : m.history().piston_displacement) stroke = std::max(stroke, std::abs(y));
  j["damper"] = {{"model", b.damper_model},
                 {"peak_force_N", res.peak_force},
                 {"peak_piston_velocity_mps", res.peak_piston_velocity},
                 {"peak_stroke_m", stroke},
                 {"min_opening", res.min_opening}};
  j["semi_active"] = {{"p1", p.p1},
                      {"p2", p.p2},
                      {"epsilon_v", p.epsilon_v},
                      {"harmonic", p.activity_harmonic},
                      {"x_v_min", p.x_v_min},
                      {"min_opening_analytic", res.min_opening_analytic}};
  j["feasible"] = res.feasible;
  return j;
}

Recording RotorSteadyStateRecording(const hybrid::RotorSteadyState& m) {
  const auto& h = m.history();
  const int n = static_cast<int>(h.psi.size());
  Recording rec;
  std::vector<Recording::Channel> ch;
  ch.push_back(rec.Add("psi", "rad", "azimuth of the reference blade"));
  for (int i = 0; i < structures::kBladeModes; ++i)
    ch.push_back(rec.Add(fmt::format("q{}", i + 1), "1",
                         fmt::format("modal displacement of mode {} ({})", i + 1, m.blade().params().modes[i].name)));
  ch.push_back(rec.Add("y_p", "m", "piston displacement from mid-stroke"));
  ch.push_back(rec.Add("v_p", "m/s", "piston velocity (positive = extension)"));
  ch.push_back(rec.Add("f_d", "N", "damper force at the azimuth"));
  ch.push_back(rec.Add("f_d_work", "N", "work-equivalent damper force of the rotor step ending here"));
  ch.push_back(rec.Add("x_v", "1", "normalized restrictor opening x_V,norm"));
  for (const char* c : kRootNames) ch.push_back(rec.Add(c, c[5] == 'F' ? "N" : "N m", "one blade's root load, rotating frame"));
  for (const char* c : kHubLoadNames)
    ch.push_back(
        rec.Add(c, c[0] == 'F' ? "N" : "N m", "hub load of all blades, nonrotating frame"));
  rec.Reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    int c = 0;
    rec.Set(ch[c++], h.psi[k]);
    for (int i = 0; i < structures::kBladeModes; ++i) rec.Set(ch[c++], h.q(k, i));
    rec.Set(ch[c++], h.piston_displacement[k]);
    rec.Set(ch[c++], h.piston_velocity[k]);
    rec.Set(ch[c++], h.damper_force[k]);
    rec.Set(ch[c++], h.work_equivalent_force[k]);
    rec.Set(ch[c++], h.opening[k]);
    for (int l = 0; l < 6; ++l) rec.Set(ch[c++], h.root_loads(k, l));
    for (int l = 0; l < 6; ++l) rec.Set(ch[c++], h.hub_loads(k, l));
    rec.Commit();
  }
  return rec;
}

RunResult RunRotorSteadyState(const Scenario& s, const RunOptions& o) {
  namespace fs = std::filesystem;
  BuiltRotorSteadyState b = BuildRotorSteadyState(s);
  b.model->WatchStopFlag(o.stop_flag);
  auto t0 = std::chrono::steady_clock::now();
  const auto& res = b.model->Run();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (o.progress) o.progress(1.0);
  const char* reason = !res.healthy           ? "failsafe:nonfinite"
                       : res.converged        ? "converged"
                       : (o.stop_flag && o.stop_flag->load()) ? "signal"
                                                              : "not_converged";
  RunResult out;
  out.summary = RotorSteadyStateSummary(s, b, reason);
  out.summary["timing"] = {{"wall_s", wall},
                           {"ms_per_revolution", res.revolutions ? 1e3 * wall / res.revolutions : 0.0}};
  out.exit_code = res.converged ? 0 : 3;
  if (!o.out_dir.empty() || o.recording) {
    const Recording rec = RotorSteadyStateRecording(*b.model);
    const double rate = b.model->params().rotor_steps_per_rev * b.model->blade().rotor_speed() / (2 * std::numbers::pi);
    WriteRunFiles(o, rec, {s.name, rate, {{"kind", "rotor_steady_state"}, {"stop_reason", reason}, {"scenario_file", s.path}}},
                  out);
  }
  return out;
}

std::string FormatRotorSteadyStateSummary(const nlohmann::json& j) {
  std::string out;
  const auto& c = j["coupling"];
  const auto& per = j["periodicity"];
  out += fmt::format("{}: rotor-damper steady state {} ({}), damper {}, p = ({:.3f}, {:.3f})\n",
                     j["scenario"].get<std::string>(), c["scheme"].get<std::string>(),
                     c["piston_motion"].get<std::string>(), j["damper"]["model"].get<std::string>(),
                     j["semi_active"]["p1"].get<double>(), j["semi_active"]["p2"].get<double>());
  out += fmt::format("stop: {} after {} revolutions (Eq. 14 residual {}, threshold {:.1e})\n",
                     j["stop"]["reason"].get<std::string>(), per["revolutions"].get<int>(),
                     per["residual"].is_null() ? std::string("-") : fmt::format("{:.2e}", per["residual"].get<double>()),
                     per["threshold"].get<double>());
  const int nb = j["blade"]["blades"].get<int>();
  const auto& h = j[fmt::format("hub_loads_{}rev", nb)];
  out += fmt::format("{}/rev hub loads (amplitude):", nb);
  for (const char* n : kHubLoadNames)
    out += fmt::format(" {}={:.1f}{}", n, h[n]["amplitude"].get<double>(), n[0] == 'F' ? " N" : " N m");
  out += "\n";
  out += fmt::format("J_XY {:.1f} N   peak damper force {:.2f} kN   peak piston velocity {:.1f} mm/s   min opening {:.3f}{}\n",
                     j["J_XY"].get<double>(), j["damper"]["peak_force_N"].get<double>() / 1e3,
                     j["damper"]["peak_piston_velocity_mps"].get<double>() * 1e3, j["damper"]["min_opening"].get<double>(),
                     j["feasible"].get<bool>() ? "" : " (infeasible: below x_v_min)");
  if (j.contains("timing"))
    out += fmt::format("compute: {:.3f} s wall, {:.2f} ms per revolution\n", j["timing"]["wall_s"].get<double>(),
                       j["timing"]["ms_per_revolution"].get<double>());
  return out;
}

}  // namespace rths::scenario
