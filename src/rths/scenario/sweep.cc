#include "rths/scenario/sweep.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <numbers>
#include <thread>

#include "rths/core/error.h"
#include "rths/runtime/signal_files.h"
#include "rths/scenario/rotor_steady_state.h"
#include "rths/scenario/scenario.h"
#include "rths/scenario/table_reader.h"

namespace rths::scenario {
namespace fs = std::filesystem;
namespace {

constexpr const char* kLoadNames[] = {"F_X", "F_Y", "F_Z", "M_X", "M_Y", "M_Z"};

// A TOML literal for an override: integral values as integers (accepted by number and integer
// keys alike), the rest with 17 significant digits.
std::string Literal(double v) {
  if (v == std::floor(v) && std::abs(v) < 1e15) return fmt::format("{}", static_cast<long long>(v));
  return fmt::format("{:.17g}", v);
}

Scenario WithOverrides(const Scenario& base, const std::vector<std::pair<std::string, double>>& kv,
                       const std::string& origin) {
  Scenario s = base;
  for (const auto& [k, v] : kv) {
    ApplyOverride(s.root, k + "=" + Literal(v), origin);
    s.overrides.push_back(k + "=" + Literal(v));
  }
  return s;
}

SweepPointResult Evaluate(const Scenario& s, const structures::ModalState* z0, structures::ModalState* z_out,
                          const std::atomic<const char*>* stop) {
  BuiltRotorSteadyState b = BuildRotorSteadyState(s);
  hybrid::RotorSteadyState& m = *b.model;
  SweepPointResult r;
  const auto& p = m.params();
  r.feasible = 1.0 - std::hypot(p.p1, p.p2) >= p.x_v_min;
  if (!r.feasible && z0) return r;  // grid points outside D_P are not computed
  m.WatchStopFlag(stop);
  const auto& res = m.Run(z0);
  r.computed = true;
  r.converged = res.converged && res.healthy;
  r.revolutions = res.revolutions;
  r.residual = res.residual;
  r.jxy = m.JXY();
  r.peak_force = res.peak_force;
  r.min_opening = res.min_opening;
  const int nb = m.blade().params().blades;
  for (int l = 0; l < 6; ++l) r.hub5[l] = m.HubHarmonic(l, nb).amplitude();
  const hybrid::Harmonic x = m.HubHarmonic(0, nb), y = m.HubHarmonic(1, nb);
  r.z_r[0] = x.cos;
  r.z_r[1] = x.sin;
  r.z_r[2] = y.cos;
  r.z_r[3] = y.sin;
  const auto& h = m.history();
  r.psi = h.psi;
  r.force = h.damper_force;
  r.piston_velocity = h.piston_velocity;
  r.opening = h.opening;
  if (z_out) *z_out = m.final_state();
  return r;
}

double Nan() { return std::numeric_limits<double>::quiet_NaN(); }

}  // namespace

SweepSpec ReadSweep(const std::string& path) {
  SweepSpec sp;
  sp.path = path;
  if (!fs::exists(path)) throw ConfigError(fmt::format("{}: sweep file not found", path));
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw ConfigError(fmt::format("{}:{}:{}: TOML syntax error: {}", path, b.line, b.column, e.description()));
  }
  TableReader r(&root, path, "");
  auto scen = r.OptionalString("scenario");
  if (!scen) r.Fail("scenario", "is required: the scenario file the grid is run over (relative to the sweep file)");
  const fs::path dir = fs::absolute(fs::path(path)).parent_path();
  fs::path sfile(*scen);
  sp.scenario_path = sfile.is_absolute() ? sfile.string() : (dir / sfile).lexically_normal().string();
  if (!fs::exists(sp.scenario_path))
    throw ConfigError::At(path, "scenario", fmt::format("\"{}\"", *scen),
                          fmt::format("scenario file not found (looked for {})", sp.scenario_path));
  sp.out = r.String("out", "");
  sp.peak_force_bound = r.Number("peak_force_bound", 1.14, 1e-6, 1e6);
  r.Accept("grid");
  r.Accept("reference");
  r.CheckUnknown();
  const toml::table* grid = root["grid"].as_table();
  if (!grid || grid->empty())
    r.Fail("grid", "is required: a table of axes, e.g. \"semi_active.p1\" = { from = -1.0, to = 1.0, points = 17 }");
  for (const auto& [k, node] : *grid) {
    const std::string key(k.str());
    const toml::table* t = node.as_table();
    if (!t)
      throw ConfigError::At(path, "grid." + key, ShowNode(node), "must be a table { from = ..., to = ..., points = ... }");
    TableReader a(t, path, "grid.\"" + key + "\"");
    SweepAxis ax;
    ax.key = key;
    auto dot = key.rfind('.');
    ax.column = dot == std::string::npos ? key : key.substr(dot + 1);
    ax.from = a.RequiredNumber("from", -1e12, 1e12);
    ax.to = a.RequiredNumber("to", -1e12, 1e12);
    ax.points = static_cast<int>(a.Integer("points", 0, 2, 10000));
    if (!a.Has("points")) a.Fail("points", "is required (an integer >= 2)");
    a.CheckUnknown();
    if (!(ax.from < ax.to))
      throw ConfigError::At(path, "grid.\"" + key + "\".to", Literal(ax.to),
                            fmt::format("must be greater than from = {}", Literal(ax.from)));
    for (int i = 0; i < ax.points; ++i)
      ax.values.push_back(i == ax.points - 1 ? ax.to : ax.from + i * (ax.to - ax.from) / (ax.points - 1));
    sp.axes.push_back(std::move(ax));
  }
  if (const toml::table* ref = root["reference"].as_table()) {
    for (const auto& [k, node] : *ref) {
      auto v = node.value<double>();
      if (!v || !node.is_number())
        throw ConfigError::At(path, "reference.\"" + std::string(k.str()) + "\"", ShowNode(node), "must be a number");
      sp.reference.emplace_back(std::string(k.str()), *v);
    }
  } else if (root.contains("reference")) {
    r.Fail("reference", "must be a table of scenario keys and values");
  }
  // Every key must be one the scenario reads: build the scenario with the reference and with
  // each axis at its first value.
  const Scenario base = LoadScenario(sp.scenario_path);
  if (!IsRotorSteadyState(base))
    throw ConfigError::At(path, "scenario", fmt::format("\"{}\"", *scen),
                          "rths sweep runs scenarios of kind = \"rotor_steady_state\"");
  auto check = [&](const std::string& what, const std::vector<std::pair<std::string, double>>& kv) {
    try {
      BuildRotorSteadyState(WithOverrides(base, kv, path + " (" + what + ")"));
    } catch (const ConfigError& e) {
      throw ConfigError(fmt::format("{}: {} is not valid for the scenario: {}", path, what, e.what()));
    }
  };
  check("[reference]", sp.reference);
  for (const auto& ax : sp.axes) {
    for (const auto& other : sp.axes)
      if (&other != &ax && other.key == ax.key)
        throw ConfigError::At(path, "grid." + ax.key, "", "appears twice");
    check(fmt::format("grid key '{}' = {}", ax.key, Literal(ax.values.front())), {{ax.key, ax.values.front()}});
  }
  return sp;
}

SweepResult RunSweep(const SweepSpec& sp, const SweepOptions& o) {
  SweepResult res;
  const auto t0 = std::chrono::steady_clock::now();
  const Scenario base = LoadScenario(sp.scenario_path);
  // Reference first, from rest; its converged state starts every grid point.
  structures::ModalState z_ref = structures::ModalState::Zero();
  res.reference = Evaluate(WithOverrides(base, sp.reference, sp.path), nullptr, &z_ref, o.stop_flag);
  std::size_t n = 1;
  for (const auto& ax : sp.axes) n *= ax.values.size();
  res.points.resize(n);
  std::vector<char> done(n, 0);
  int threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = static_cast<int>(std::min<std::size_t>(threads, n));
  res.threads = threads;
  std::atomic<std::size_t> next{0}, finished{0};
  std::mutex progress_mutex;
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    while (true) {
      if (o.stop_flag && o.stop_flag->load()) return;
      const std::size_t i = next.fetch_add(1);
      if (i >= n) return;
      std::vector<std::pair<std::string, double>> kv = sp.reference;
      std::vector<double> values(sp.axes.size());
      std::size_t rem = i;
      for (std::size_t a = sp.axes.size(); a-- > 0;) {
        values[a] = sp.axes[a].values[rem % sp.axes[a].values.size()];
        rem /= sp.axes[a].values.size();
      }
      for (std::size_t a = 0; a < sp.axes.size(); ++a) kv.emplace_back(sp.axes[a].key, values[a]);
      // The reference itself, when it is a grid point, is not run twice (its row is exactly 1).
      bool is_reference = true;
      for (std::size_t a = 0; a < sp.axes.size(); ++a) {
        bool same = false;
        for (const auto& [k, v] : sp.reference) same = same || (k == sp.axes[a].key && v == values[a]);
        is_reference = is_reference && same;
      }
      if (is_reference && sp.reference.size() == sp.axes.size()) {
        res.points[i] = res.reference;
        res.points[i].values = values;
        done[i] = 1;
        const std::size_t f = ++finished;
        if (o.progress) {
          std::lock_guard<std::mutex> l(progress_mutex);
          o.progress(static_cast<double>(f) / n);
        }
        continue;
      }
      try {
        SweepPointResult r = Evaluate(WithOverrides(base, kv, sp.path), &z_ref, nullptr, o.stop_flag);
        r.values = values;
        // A point cut short by the stop flag is not a result.
        if (o.stop_flag && o.stop_flag->load() && r.computed && !r.converged) return;
        res.points[i] = std::move(r);
        done[i] = 1;
      } catch (...) {
        std::lock_guard<std::mutex> l(error_mutex);
        if (!error) error = std::current_exception();
        next.store(n);
        return;
      }
      const std::size_t f = ++finished;
      if (o.progress) {
        std::lock_guard<std::mutex> l(progress_mutex);
        o.progress(static_cast<double>(f) / n);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  // Keep the rows done, in grid order.
  std::vector<SweepPointResult> kept;
  for (std::size_t i = 0; i < n; ++i)
    if (done[i]) kept.push_back(std::move(res.points[i]));
  res.stopped = kept.size() < n;
  res.points = std::move(kept);
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

nlohmann::json WriteSweep(const std::string& dir, const SweepSpec& sp, const SweepResult& r) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot create the output directory: {}", dir, ec.message()));
  const SweepPointResult& ref = r.reference;
  auto norm = [](double v, double ref_v) { return ref_v != 0 ? v / ref_v : Nan(); };
  // sweep.csv
  {
    const std::string path = (fs::path(dir) / "sweep.csv").string();
    std::ofstream f(path);
    for (const auto& ax : sp.axes) f << ax.column << ",";
    f << "feasible,J_XY,F_peak,F_X,F_Y,F_Z,M_X,M_Y,M_Z,converged,revolutions,residual,min_opening,J_XY_abs_N,F_peak_abs_N\n";
    for (const auto& p : r.points) {
      for (double v : p.values) f << fmt::format("{:.17g},", v);
      f << (p.feasible ? 1 : 0) << ",";
      if (p.computed) {
        f << fmt::format("{:.10g},{:.10g}", norm(p.jxy, ref.jxy), norm(p.peak_force, ref.peak_force));
        for (int l = 0; l < 6; ++l) f << fmt::format(",{:.10g}", norm(p.hub5[l], ref.hub5[l]));
        f << fmt::format(",{},{},{:.6g},{:.10g},{:.10g},{:.10g}\n", p.converged ? 1 : 0, p.revolutions, p.residual,
                         p.min_opening, p.jxy, p.peak_force);
      } else {
        f << "nan,nan,nan,nan,nan,nan,nan,nan,0,0,nan,nan,nan,nan\n";
      }
    }
    f.close();
    if (!f) throw std::runtime_error(fmt::format("{}: error writing the sweep table", path));
  }
  // Analysis.
  nlohmann::json j;
  j["sweep_file"] = sp.path;
  j["scenario_file"] = sp.scenario_path;
  nlohmann::json grid = nlohmann::json::array();
  for (const auto& ax : sp.axes)
    grid.push_back({{"key", ax.key}, {"column", ax.column}, {"from", ax.from}, {"to", ax.to}, {"points", ax.points}});
  j["grid"] = grid;
  nlohmann::json refv = nlohmann::json::object();
  for (const auto& [k, v] : sp.reference) refv[k] = v;
  nlohmann::json hub = nlohmann::json::object();
  for (int l = 0; l < 6; ++l) hub[kLoadNames[l]] = ref.hub5[l];
  j["reference"] = {{"values", refv},           {"J_XY_N", ref.jxy},
                    {"F_peak_N", ref.peak_force}, {"hub_5rev_amplitudes", hub},
                    {"z_R", {ref.z_r[0], ref.z_r[1], ref.z_r[2], ref.z_r[3]}},
                    {"converged", ref.converged}, {"revolutions", ref.revolutions}};
  j["peak_force_bound"] = sp.peak_force_bound;
  int feasible = 0, computed = 0, converged = 0;
  for (const auto& p : r.points) {
    feasible += p.feasible;
    computed += p.computed;
    converged += p.converged;
  }
  std::size_t total = 1;
  for (const auto& ax : sp.axes) total *= ax.values.size();
  j["counts"] = {{"grid", total}, {"rows", r.points.size()}, {"feasible", feasible}, {"computed", computed}, {"converged", converged}};
  j["timing"] = {{"wall_s", r.wall_s}, {"threads", r.threads}};
  j["stopped"] = r.stopped;

  const SweepPointResult* pts[4] = {nullptr, nullptr, &ref, nullptr};  // O S N R
  for (const auto& p : r.points) {
    if (!p.computed || !p.feasible) continue;
    const double jn = p.jxy / ref.jxy, fn = p.peak_force / ref.peak_force;
    if (!pts[0] || jn < pts[0]->jxy / ref.jxy) pts[0] = &p;
    if (fn <= sp.peak_force_bound && (!pts[1] || jn < pts[1]->jxy / ref.jxy)) pts[1] = &p;
    if (fn < 1.0 && (!pts[3] || jn > pts[3]->jxy / ref.jxy)) pts[3] = &p;
  }
  // No feasible point with a lower peak force than N: R is the point with J_XY > 1 of least F_peak.
  bool r_fallback = false;
  if (!pts[3]) {
    for (const auto& p : r.points) {
      if (!p.computed || !p.feasible || p.jxy <= ref.jxy) continue;
      if (!pts[3] || p.peak_force < pts[3]->peak_force) pts[3] = &p;
    }
    r_fallback = pts[3] != nullptr;
  }
  const char* names[4] = {"O", "S", "N", "R"};
  const char* meaning[4] = {"least J_XY on the feasible grid", "least J_XY with F_peak <= peak_force_bound",
                            "reference (passive)",
                            r_fallback ? "no feasible point has F_peak < 1: the point with J_XY > 1 of least F_peak"
                                       : "largest J_XY with F_peak < 1"};
  nlohmann::json special = nlohmann::json::object();
  for (int i = 0; i < 4; ++i) {
    if (!pts[i]) {
      special[names[i]] = nullptr;
      continue;
    }
    const auto& p = *pts[i];
    nlohmann::json v = nlohmann::json::object();
    if (i == 2) {
      v = refv;
    } else {
      for (std::size_t a = 0; a < sp.axes.size(); ++a) v[sp.axes[a].key] = p.values[a];
    }
    nlohmann::json hn = nlohmann::json::object();
    for (int l = 0; l < 6; ++l) hn[kLoadNames[l]] = norm(p.hub5[l], ref.hub5[l]);
    special[names[i]] = {{"meaning", meaning[i]},       {"values", v},
                         {"J_XY", p.jxy / ref.jxy},     {"F_peak", p.peak_force / ref.peak_force},
                         {"hub_5rev", hn},              {"min_opening", p.min_opening},
                         {"J_XY_abs_N", p.jxy},         {"F_peak_abs_N", p.peak_force}};
  }
  j["points"] = special;

  // Sensitivity at the reference by central differences over the grid spacing.
  nlohmann::json sens;
  sens["method"] = "central differences over the grid spacing at the reference grid point";
  if (sp.axes.size() == 2) {
    auto find = [&](double a, double b) -> const SweepPointResult* {
      for (const auto& p : r.points)
        if (p.computed && std::abs(p.values[0] - a) < 1e-12 && std::abs(p.values[1] - b) < 1e-12) return &p;
      return nullptr;
    };
    double p0[2] = {0, 0};
    bool on_grid = true;
    for (int a = 0; a < 2; ++a) {
      bool found = false;
      for (const auto& [k, v] : sp.reference)
        if (k == sp.axes[a].key) p0[a] = v, found = true;
      on_grid = on_grid && found;
    }
    const double h[2] = {(sp.axes[0].to - sp.axes[0].from) / (sp.axes[0].points - 1),
                         (sp.axes[1].to - sp.axes[1].from) / (sp.axes[1].points - 1)};
    const SweepPointResult* nb[4] = {find(p0[0] + h[0], p0[1]), find(p0[0] - h[0], p0[1]),
                                     find(p0[0], p0[1] + h[1]), find(p0[0], p0[1] - h[1])};
    if (on_grid && nb[0] && nb[1] && nb[2] && nb[3]) {
      double T[4][2];
      for (int i = 0; i < 4; ++i) {
        T[i][0] = (nb[0]->z_r[i] - nb[1]->z_r[i]) / (2 * h[0]);
        T[i][1] = (nb[2]->z_r[i] - nb[3]->z_r[i]) / (2 * h[1]);
      }
      double g[2] = {0, 0};
      for (int a = 0; a < 2; ++a)
        for (int i = 0; i < 4; ++i) g[a] += T[i][a] * ref.z_r[i];
      nlohmann::json tm = nlohmann::json::array();
      for (auto& row : T) tm.push_back({row[0], row[1]});
      sens["step"] = {h[0], h[1]};
      sens["z_R"] = {ref.z_r[0], ref.z_r[1], ref.z_r[2], ref.z_r[3]};
      sens["T"] = tm;
      sens["gradient_J_XY"] = {g[0] / ref.jxy, g[1] / ref.jxy};
      sens["gradient_J_XY_squared_seed"] = {2 * g[0], 2 * g[1]};
      sens["tangent_plane_normalized"] = {{"at", {p0[0], p0[1]}},
                                          {"value", 1.0},
                                          {"slope", {g[0] / (ref.jxy * ref.jxy), g[1] / (ref.jxy * ref.jxy)}}};
    } else {
      sens["note"] = "the reference is not an interior grid point with computed neighbours";
    }
  } else {
    sens["note"] = "computed for two-axis grids only";
  }
  j["sensitivity"] = sens;

  // points.h5: azimuth histories of O, S, N, R normalized by N's max |.| (seed 001 Fig. 12).
  if (ref.computed && !ref.psi.empty()) {
    Recording rec;
    const std::size_t n = ref.psi.size();
    auto maxabs = [](const std::vector<double>& v) {
      double m = 0;
      for (double x : v) m = std::max(m, std::abs(x));
      return m > 0 ? m : 1.0;
    };
    const double nf = maxabs(ref.force), nv = maxabs(ref.piston_velocity), nx = maxabs(ref.opening);
    std::vector<std::pair<Recording::Channel, const std::vector<double>*>> chans;
    std::vector<double> scale;
    auto c_psi = rec.Add("psi_deg", "deg", "azimuth");
    for (int i = 0; i < 4; ++i) {
      if (!pts[i] || pts[i]->psi.size() != n) continue;
      const std::string pn = names[i];
      chans.push_back({rec.Add(pn + "_F_D", "1", "damper force / max |F_D(N)|"), &pts[i]->force});
      scale.push_back(nf);
      chans.push_back({rec.Add(pn + "_v_P", "1", "piston velocity / max |v_P(N)|"), &pts[i]->piston_velocity});
      scale.push_back(nv);
      chans.push_back({rec.Add(pn + "_x_V", "1", "restrictor opening x_V,norm / max |x_V(N)|"), &pts[i]->opening});
      scale.push_back(nx);
    }
    rec.Reserve(n);
    for (std::size_t k = 0; k < n; ++k) {
      rec.Set(c_psi, ref.psi[k] * 180.0 / std::numbers::pi);
      for (std::size_t c = 0; c < chans.size(); ++c) rec.Set(chans[c].first, (*chans[c].second)[k] / scale[c]);
      rec.Commit();
    }
    runtime::WriteSignalsHdf5((fs::path(dir) / "points.h5").string(), rec,
                              {"sweep", 0.0,
                               {{"F_D_norm_N", fmt::format("{:.10g}", nf)},
                                {"v_P_norm_m_s", fmt::format("{:.10g}", nv)},
                                {"x_V_norm", fmt::format("{:.10g}", nx)}}});
  }
  const std::string jp = (fs::path(dir) / "sweep.json").string();
  std::ofstream f(jp);
  f << j.dump(2) << "\n";
  f.close();
  if (!f) throw std::runtime_error(fmt::format("{}: error writing the sweep analysis", jp));
  return j;
}

}  // namespace rths::scenario
