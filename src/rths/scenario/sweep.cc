#include "rths/scenario/sweep.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <numbers>
#include <optional>
#include <sstream>
#include <thread>

#include "rths/core/error.h"
#include "rths/core/random.h"
#include "rths/scenario/build.h"
#include "rths/scenario/kinds.h"
#include "rths/scenario/run.h"
#include "rths/runtime/signal_files.h"
#include "rths/scenario/rotor_steady_state.h"
#include "rths/scenario/scenario.h"
#include "rths/scenario/table_reader.h"

namespace rths::scenario {
namespace fs = std::filesystem;
namespace {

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

// --- generic sweeps ----------------------------------------------------------------------------

Scenario WithLiterals(const Scenario& base, const std::vector<std::pair<std::string, std::string>>& kv,
                      const std::string& origin) {
  Scenario s = base;
  for (const auto& [k, v] : kv) {
    ApplyOverride(s.root, k + "=" + v, origin);
    s.overrides.push_back(k + "=" + v);
  }
  return s;
}

std::string Describe(const SweepPoint& p) {
  std::string d;
  for (const auto& [k, v] : p.overrides) d += (d.empty() ? "" : ", ") + k + " = " + v;
  return d;
}

// A CSV cell: quoted (with doubled quotes) when it holds a comma, a quote or a line break.
std::string CsvCell(const std::string& v) {
  if (v.find_first_of(",\"\n\r") == std::string::npos) return v;
  std::string q = "\"";
  for (char c : v) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string Column(const std::string& key) {
  auto dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

// One [list] value: its TOML literal (for the override) and its CSV cell.
std::pair<std::string, std::string> ListValue(const toml::node& n, const std::string& file, const std::string& key) {
  if (auto v = n.as_string()) {
    std::ostringstream lit;
    lit << toml::value<std::string>(v->get());
    return {lit.str(), v->get()};
  }
  if (auto v = n.as_integer()) return {fmt::format("{}", v->get()), fmt::format("{}", v->get())};
  if (auto v = n.as_floating_point()) return {fmt::format("{:.17g}", v->get()), fmt::format("{:.17g}", v->get())};
  if (auto v = n.as_boolean()) return {v->get() ? "true" : "false", v->get() ? "1" : "0"};
  throw ConfigError::At(file, "list." + key, ShowNode(n), "list values must be numbers, strings or booleans");
}

using Block = std::vector<SweepPoint>;  // the assignments of one block, one entry per value

// Every point of `b` followed by every value of an axis (key, {override literal, CSV cell}).
Block CrossAxis(const Block& b, const std::string& key, const std::vector<std::pair<std::string, std::string>>& vals) {
  Block nb;
  for (const auto& p : b)
    for (const auto& v : vals) {
      SweepPoint q = p;
      q.overrides.emplace_back(key, v.first);
      q.cells.push_back(v.second);
      nb.push_back(std::move(q));
    }
  return nb;
}

// [grid]: the cross product of its axes, the first slowest.
Block GridBlock(SweepSpec& sp, nlohmann::json& desc) {
  Block b(1);
  nlohmann::json g = nlohmann::json::array();
  for (const auto& ax : sp.axes) {
    std::vector<std::pair<std::string, std::string>> vals;
    for (double v : ax.values) vals.emplace_back(Literal(v), fmt::format("{:.17g}", v));
    b = CrossAxis(b, ax.key, vals);
    sp.keys.push_back(ax.key);
    g.push_back({{"key", ax.key}, {"from", ax.from}, {"to", ax.to}, {"points", ax.points}});
  }
  desc["grid"] = g;
  return b;
}

// [list]: crossed (the first slowest) or zipped (list_mode).
Block ListBlock(SweepSpec& sp, const std::string& path, const toml::table& lists, nlohmann::json& desc) {
  std::vector<std::pair<std::string, std::vector<std::pair<std::string, std::string>>>> axes;
  nlohmann::json l = nlohmann::json::object();
  for (const auto& [k, node] : lists) {
    const std::string key(k.str());
    const toml::array* a = node.as_array();
    if (!a || a->empty())
      throw ConfigError::At(path, "list." + key, ShowNode(node), "must be a non-empty array of values, e.g. [1.0, 2.0] or [\"a\", \"b\"]");
    std::vector<std::pair<std::string, std::string>> vals;
    nlohmann::json shown = nlohmann::json::array();
    for (const auto& e : *a) {
      vals.push_back(ListValue(e, path, key));
      shown.push_back(vals.back().second);
    }
    l[key] = shown;
    axes.emplace_back(key, std::move(vals));
    sp.keys.push_back(key);
  }
  Block b;
  if (sp.list_mode == "zip") {
    const std::size_t n = axes.front().second.size();
    for (const auto& [key, vals] : axes)
      if (vals.size() != n)
        throw ConfigError::At(path, "list." + key, fmt::format("({} values)", vals.size()),
                              fmt::format("list_mode = \"zip\" needs lists of the same length; list.{} has {}",
                                          axes.front().first, n));
    for (std::size_t i = 0; i < n; ++i) {
      SweepPoint q;
      for (const auto& [key, vals] : axes) {
        q.overrides.emplace_back(key, vals[i].first);
        q.cells.push_back(vals[i].second);
      }
      b.push_back(std::move(q));
    }
  } else {
    b.resize(1);
    for (const auto& [key, vals] : axes) b = CrossAxis(b, key, vals);
  }
  desc["list"] = l;
  desc["list_mode"] = sp.list_mode;
  return b;
}

// One key's distribution in [random].
struct Dist {
  std::string key;
  bool normal = false;
  double a = 0, b = 0;
};

Dist ReadDist(const std::string& path, const std::string& key, const toml::node& node) {
  const std::string where = "random.\"" + key + "\"";
  const toml::table* t = node.as_table();
  if (!t || t->size() != 1 || !(t->contains("uniform") || t->contains("normal")))
    throw ConfigError::At(path, where, ShowNode(node), "must be { uniform = [a, b] } or { normal = [mean, sd] }");
  Dist d;
  d.key = key;
  d.normal = t->contains("normal");
  const char* name = d.normal ? "normal" : "uniform";
  const toml::array* a = (*t)[name].as_array();
  if (!a || a->size() != 2 || !(*a)[0].is_number() || !(*a)[1].is_number())
    throw ConfigError::At(path, where + "." + name, ShowNode(*t->get(name)),
                          d.normal ? "must be [mean, sd], two numbers" : "must be [a, b], two numbers");
  d.a = *(*a)[0].value<double>();
  d.b = *(*a)[1].value<double>();
  if (!std::isfinite(d.a) || !std::isfinite(d.b) || (d.normal ? d.b < 0 : !(d.a < d.b)))
    throw ConfigError::At(path, where + "." + name, ShowNode(*t->get(name)),
                          d.normal ? "the standard deviation must be >= 0" : "needs a < b");
  return d;
}

// [random]: `samples` draws of every key's distribution from the seeded generator.
Block RandomBlock(SweepSpec& sp, const std::string& path, const toml::table& random, nlohmann::json& desc) {
  TableReader rr(&random, path, "random");
  sp.samples = static_cast<int>(rr.Integer("samples", 0, 1, 10000000));
  if (!rr.Has("samples")) rr.Fail("samples", "is required (an integer >= 1)");
  sp.seed = static_cast<std::uint64_t>(rr.Integer("seed", 0, 0, std::numeric_limits<std::int64_t>::max()));
  if (!rr.Has("seed")) rr.Fail("seed", "is required (an integer >= 0: the same seed gives the same samples)");
  std::vector<Dist> dists;
  nlohmann::json rd = nlohmann::json::object();
  for (const auto& [k, node] : random) {
    const std::string key(k.str());
    if (key == "samples" || key == "seed") continue;
    const Dist d = ReadDist(path, key, node);
    rd[key] = {{d.normal ? "normal" : "uniform", {d.a, d.b}}};
    dists.push_back(d);
    sp.keys.push_back(key);
  }
  if (dists.empty()) rr.Fail("samples", "[random] needs at least one key distribution, e.g. \"damper.c1\" = { uniform = [0.9, 1.1] }");
  Xoshiro256StarStar rng(sp.seed);
  Block b;
  for (int i = 0; i < sp.samples; ++i) {
    SweepPoint q;
    for (const auto& d : dists) {
      double v;
      if (d.normal) {
        const double u1 = rng.NextUniformOpenClosed(), u2 = rng.NextUniformOpenClosed();
        v = d.a + d.b * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
      } else {
        v = d.a + (d.b - d.a) * rng.NextUniformOpenClosed();
      }
      q.overrides.emplace_back(d.key, fmt::format("{:.17g}", v));
      q.cells.push_back(fmt::format("{:.17g}", v));
    }
    b.push_back(std::move(q));
  }
  desc["random"] = {{"samples", sp.samples}, {"seed", sp.seed}, {"keys", rd}};
  return b;
}

// The cross product of the blocks, the first slowest.
std::vector<SweepPoint> CrossBlocks(const std::vector<Block>& blocks) {
  std::vector<SweepPoint> pts(1);
  for (const auto& b : blocks) {
    std::vector<SweepPoint> np;
    np.reserve(pts.size() * b.size());
    for (const auto& p : pts)
      for (const auto& q : b) {
        SweepPoint r = p;
        r.overrides.insert(r.overrides.end(), q.overrides.begin(), q.overrides.end());
        r.cells.insert(r.cells.end(), q.cells.begin(), q.cells.end());
        np.push_back(std::move(r));
      }
    pts = std::move(np);
  }
  return pts;
}

void ReadGenericBlocks(SweepSpec& sp, const std::string& path, const toml::table* lists, const toml::table* random) {
  std::vector<Block> blocks;
  nlohmann::json desc = nlohmann::json::object();
  if (!sp.axes.empty()) blocks.push_back(GridBlock(sp, desc));
  if (lists && !lists->empty()) blocks.push_back(ListBlock(sp, path, *lists, desc));
  if (random) blocks.push_back(RandomBlock(sp, path, *random, desc));
  sp.points = CrossBlocks(blocks);
  for (std::size_t i = 0; i < sp.keys.size(); ++i)
    for (std::size_t j = 0; j < sp.keys.size(); ++j)
      if (i != j && sp.keys[i] == sp.keys[j])
        throw ConfigError::At(path, sp.keys[i], "", "is swept twice (in [grid], [list] or [random])");
  for (const auto& k : sp.keys) {
    std::string c = Column(k);
    for (const auto& o : sp.keys)
      if (o != k && Column(o) == c) c = k;
    sp.columns.push_back(c);
  }
  sp.blocks = desc;
}

// A summary.json value by path "a.b.c", a component may end in [i] (array element).
const nlohmann::json* Lookup(const nlohmann::json& j, const std::string& path) {
  const nlohmann::json* cur = &j;
  std::size_t pos = 0;
  while (pos <= path.size()) {
    std::size_t end = path.find('.', pos);
    if (end == std::string::npos) end = path.size();
    std::string part = path.substr(pos, end - pos);
    std::vector<std::size_t> idx;
    while (!part.empty() && part.back() == ']') {
      auto open = part.rfind('[');
      if (open == std::string::npos) return nullptr;
      try {
        idx.insert(idx.begin(), std::stoul(part.substr(open + 1, part.size() - open - 2)));
      } catch (...) {
        return nullptr;
      }
      part.resize(open);
    }
    if (!cur->is_object() || !cur->contains(part)) return nullptr;
    cur = &(*cur)[part];
    for (std::size_t i : idx) {
      if (!cur->is_array() || i >= cur->size()) return nullptr;
      cur = &(*cur)[i];
    }
    pos = end + 1;
  }
  return cur;
}

std::string Format(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  if (v.is_number_integer()) return fmt::format("{}", v.get<long long>());
  if (v.is_number()) return fmt::format("{:.17g}", v.get<double>());
  if (v.is_string()) return CsvCell(v.get<std::string>());
  return CsvCell(v.dump());
}

SweepPointResult EvaluateGeneric(const Scenario& base, const SweepSpec& sp, std::size_t i,
                                 const std::atomic<const char*>* stop) {
  const SweepPoint& p = sp.points[i];
  Scenario s = WithLiterals(base, p.overrides, sp.path);
  RunOptions ro;
  ro.write_signals = false;
  ro.stop_flag = stop;
  RunResult rr;
  try {
    rr = RunScenario(s, ro);
  } catch (const ConfigError& e) {
    throw ConfigError(fmt::format("{}: point {} ({}): {}", sp.path, i, Describe(p), e.what()));
  }
  SweepPointResult r;
  r.index = i;
  r.computed = true;
  r.exit_code = rr.exit_code;
  r.converged = rr.exit_code == 0;
  r.outputs = nlohmann::json::array();
  for (const auto& o : sp.outputs) {
    const nlohmann::json* v = Lookup(rr.summary, o);
    r.outputs.push_back(v ? *v : nlohmann::json());
  }
  return r;
}

}  // namespace

std::size_t SweepPointCount(const SweepSpec& sp) {
  if (sp.generic) return sp.points.size();
  std::size_t n = 1;
  for (const auto& ax : sp.axes) n *= ax.values.size();
  return n;
}

namespace {

toml::table ParseSweepFile(const std::string& path) {
  if (!fs::exists(path)) throw ConfigError(fmt::format("{}: sweep file not found", path));
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw ConfigError(fmt::format("{}:{}:{}: TOML syntax error: {}", path, b.line, b.column, e.description()));
  }
}

// `scenario`, resolved against the sweep file's directory; returns it as written.
std::string ReadScenarioPath(SweepSpec& sp, TableReader& r, const std::string& path) {
  auto scen = r.OptionalString("scenario");
  if (!scen) r.Fail("scenario", "is required: the scenario file the grid is run over (relative to the sweep file)");
  const fs::path dir = fs::absolute(fs::path(path)).parent_path();
  fs::path sfile(*scen);
  sp.scenario_path = sfile.is_absolute() ? sfile.string() : (dir / sfile).lexically_normal().string();
  if (!fs::exists(sp.scenario_path))
    throw ConfigError::At(path, "scenario", fmt::format("\"{}\"", *scen),
                          fmt::format("scenario file not found (looked for {})", sp.scenario_path));
  return *scen;
}

void ReadOutputs(SweepSpec& sp, const toml::table& root, const std::string& path) {
  const toml::node* out = root.get("outputs");
  if (!out) return;
  const toml::array* a = out->as_array();
  if (!a || a->empty())
    throw ConfigError::At(path, "outputs", ShowNode(*out), "must be a non-empty array of summary.json paths, e.g. [\"peaks.drift_mm\"]");
  for (const auto& e : *a) {
    auto v = e.value<std::string>();
    if (!e.is_string() || v->empty())
      throw ConfigError::At(path, "outputs", ShowNode(e), "every output must be a summary.json path (a string such as \"tracking.J2_pct\")");
    sp.outputs.push_back(*v);
  }
}

// [grid]: each axis { from, to, points }, its values evenly spaced, `to` exact.
void ReadGridAxes(SweepSpec& sp, const toml::table& grid, const std::string& path) {
  for (const auto& [k, node] : grid) {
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
}

void ReadReference(SweepSpec& sp, const toml::table& root, TableReader& r, const std::string& path) {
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
}

// [set]: fixed overrides of every point, applied before the point's own.
void ReadFixedSet(SweepSpec& sp, const toml::table& root, TableReader& r, const std::string& path) {
  const toml::node* set = root.get("set");
  if (!set) return;
  const toml::table* t = set->as_table();
  if (!t) r.Fail("set", "must be a table of scenario keys and values (applied to every point)");
  std::vector<std::pair<std::string, std::string>> fixed;
  for (const auto& [k, node] : *t) {
    if (node.is_table())
      throw ConfigError::At(path, "set." + std::string(k.str()), ShowNode(node), "use a dotted key (\"damper.model\" = ...) instead of a table");
    fixed.emplace_back(std::string(k.str()), ShowNode(node));
    for (const auto& key : sp.keys)
      if (key == fixed.back().first)
        throw ConfigError::At(path, "set." + key, ShowNode(node), "is also swept");
  }
  for (auto& p : sp.points) p.overrides.insert(p.overrides.begin(), fixed.begin(), fixed.end());
  nlohmann::json fj = nlohmann::json::object();
  for (const auto& [k, v] : fixed) fj[k] = v;
  sp.blocks["set"] = fj;
}

void CheckAxesOnce(const SweepSpec& sp, const std::string& path) {
  for (const auto& ax : sp.axes)
    for (const auto& other : sp.axes)
      if (&other != &ax && other.key == ax.key) throw ConfigError::At(path, "grid." + ax.key, "", "appears twice");
}

// The rest of a sweep of outputs: its points, [set], and the first point checked by the kind.
void FinishGenericSweep(SweepSpec& sp, const Scenario& base, const Kind& kind, const toml::table& root, TableReader& r,
                        const std::string& path, const toml::table* lists, const toml::table* random, bool has_bound) {
  if (sp.outputs.empty())
    r.Fail("outputs", fmt::format("is required for this sweep (the scenario's kind is \"{}\", or the file has [list] or "
                                  "[random]): the summary.json paths to tabulate, e.g. outputs = [\"peaks.drift_mm\", "
                                  "\"tracking.J2_pct\"]",
                                  base.root["kind"].value_or(std::string("hybrid test"))));
  const std::string analysis = fmt::format("is for the grid analysis of kind {} (a sweep without outputs, [list] or [random])",
                                           KindNames([](const Kind& k) { return k.sweep_analysis; }));
  if (!sp.reference.empty() || root.contains("reference")) r.Fail("reference", analysis);
  if (has_bound) r.Fail("peak_force_bound", analysis);
  ReadGenericBlocks(sp, path, lists, random);
  ReadFixedSet(sp, root, r, path);
  CheckAxesOnce(sp, path);
  // The first point must be valid: its keys are keys the scenario reads.
  if (kind.validate && !sp.points.empty()) {
    try {
      kind.validate(WithLiterals(base, sp.points.front().overrides, path));
    } catch (const ConfigError& e) {
      throw ConfigError(fmt::format("{}: the first point ({}) is not valid for the scenario: {}", path,
                                    Describe(sp.points.front()), e.what()));
    }
  }
}

// The rest of a grid analysis: every key must be one the scenario reads (the scenario built with
// the reference and with each axis at its first value).
void FinishAnalysisSweep(SweepSpec& sp, const Scenario& base, const Kind& kind, const toml::table& root, TableReader& r,
                         const std::string& path, const std::string& scen, bool has_list_mode) {
  if (has_list_mode) r.Fail("list_mode", "is for sweeps with a [list] table");
  if (root.contains("set")) r.Fail("set", "is for generic sweeps (with outputs); the rotor analysis takes [reference]");
  if (!kind.sweep_analysis)
    throw ConfigError::At(path, "scenario", fmt::format("\"{}\"", scen),
                          fmt::format("a sweep without outputs runs the grid analysis of the kinds {}",
                                      KindNames([](const Kind& k) { return k.sweep_analysis; })));
  if (sp.axes.empty()) r.Fail("grid", "is required: a table of axes, e.g. \"semi_active.p1\" = { from = -1.0, to = 1.0, points = 17 }");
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
}

}  // namespace

SweepSpec ReadSweep(const std::string& path) {
  SweepSpec sp;
  sp.path = path;
  const toml::table root = ParseSweepFile(path);
  TableReader r(&root, path, "");
  const std::string scen = ReadScenarioPath(sp, r, path);
  sp.out = r.String("out", "");
  const bool has_bound = r.Has("peak_force_bound");
  sp.peak_force_bound = r.Number("peak_force_bound", 1.14, 1e-6, 1e6);
  sp.list_mode = r.String("list_mode", "cross", {"cross", "zip"});
  const bool has_list_mode = r.Has("list_mode");
  ReadOutputs(sp, root, path);
  for (const char* k : {"outputs", "grid", "list", "random", "reference", "set"}) r.Accept(k);
  r.CheckUnknown();
  const toml::table* grid = root["grid"].as_table();
  if (root.contains("grid") && !grid) r.Fail("grid", "must be a table of axes");
  const toml::table* lists = root["list"].as_table();
  if (root.contains("list") && !lists) r.Fail("list", "must be a table of keys and value arrays");
  const toml::table* random = root["random"].as_table();
  if (root.contains("random") && !random) r.Fail("random", "must be a table: samples, seed and key distributions");
  const bool any_axes = (grid && !grid->empty()) || (lists && !lists->empty()) || random;
  if (!any_axes)
    r.Fail("grid", "is required (or [list] or [random]): a table of axes, e.g. \"semi_active.p1\" = { from = -1.0, to = 1.0, points = 17 }");
  if (grid) ReadGridAxes(sp, *grid, path);
  ReadReference(sp, root, r, path);
  const Scenario base = LoadScenario(sp.scenario_path);
  const Kind& kind = KindOf(base);
  sp.generic = !sp.outputs.empty() || (lists && !lists->empty()) || random || !kind.sweep_analysis;
  if (sp.generic)
    FinishGenericSweep(sp, base, kind, root, r, path, lists, random, has_bound);
  else
    FinishAnalysisSweep(sp, base, kind, root, r, path, scen, has_list_mode);
  return sp;
}

namespace {

// Runs eval(i) for this rank's points on a pool of threads; returns the results in sweep order
// (points cut short by the stop flag are left out) and whether all of them ran.
template <typename Eval>
std::vector<SweepPointResult> RunPoints(std::size_t n, const SweepOptions& o, int* threads_used, bool* stopped,
                                        Eval eval) {
  std::vector<std::size_t> mine;
  const int ranks = std::max(1, o.ranks);
  for (std::size_t i = 0; i < n; ++i)
    if (static_cast<int>(i % ranks) == o.rank) mine.push_back(i);
  const std::size_t m = mine.size();
  std::vector<SweepPointResult> out(m);
  std::vector<char> done(m, 0);
  int threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = static_cast<int>(std::max<std::size_t>(1, std::min<std::size_t>(threads, m)));
  *threads_used = threads;
  std::atomic<std::size_t> next{0}, finished{0};
  std::mutex progress_mutex, error_mutex;
  std::exception_ptr error;
  auto worker = [&] {
    while (true) {
      if (o.stop_flag && o.stop_flag->load()) return;
      const std::size_t j = next.fetch_add(1);
      if (j >= m) return;
      try {
        std::optional<SweepPointResult> r = eval(mine[j]);
        if (!r) return;  // cut short by the stop flag
        r->index = mine[j];
        out[j] = std::move(*r);
        done[j] = 1;
      } catch (...) {
        std::lock_guard<std::mutex> l(error_mutex);
        if (!error) error = std::current_exception();
        next.store(m);
        return;
      }
      const std::size_t f = ++finished;
      if (o.progress) {
        std::lock_guard<std::mutex> l(progress_mutex);
        o.progress(static_cast<double>(f) / m);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  std::vector<SweepPointResult> kept;
  for (std::size_t j = 0; j < m; ++j)
    if (done[j]) kept.push_back(std::move(out[j]));
  *stopped = kept.size() < m;
  return kept;
}

}  // namespace

SweepResult RunSweep(const SweepSpec& sp, const SweepOptions& o) {
  SweepResult res;
  const auto t0 = std::chrono::steady_clock::now();
  const Scenario base = LoadScenario(sp.scenario_path);
  if (sp.generic) {
    res.points = RunPoints(sp.points.size(), o, &res.threads, &res.stopped,
                           [&](std::size_t i) -> std::optional<SweepPointResult> {
                             SweepPointResult r = EvaluateGeneric(base, sp, i, o.stop_flag);
                             if (o.stop_flag && o.stop_flag->load()) return std::nullopt;
                             return r;
                           });
    res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
  }
  // Reference first, from rest; its converged state starts every grid point.
  structures::ModalState z_ref = structures::ModalState::Zero();
  res.reference = Evaluate(WithOverrides(base, sp.reference, sp.path), nullptr, &z_ref, o.stop_flag);
  const std::size_t n = SweepPointCount(sp);
  res.points = RunPoints(n, o, &res.threads, &res.stopped, [&](std::size_t i) -> std::optional<SweepPointResult> {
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
      SweepPointResult r = res.reference;
      r.values = values;
      return r;
    }
    SweepPointResult r = Evaluate(WithOverrides(base, kv, sp.path), &z_ref, nullptr, o.stop_flag);
    r.values = values;
    // A point cut short by the stop flag is not a result.
    if (o.stop_flag && o.stop_flag->load() && r.computed && !r.converged) return std::nullopt;
    return r;
  });
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

namespace {

nlohmann::json WriteGenericSweep(const std::string& dir, const SweepSpec& sp, const SweepResult& r) {
  // Width of each output: the longest array among the rows (1 for scalars).
  std::vector<std::size_t> width(sp.outputs.size(), 1);
  std::vector<bool> is_array(sp.outputs.size(), false);
  std::vector<int> present(sp.outputs.size(), 0);
  for (const auto& p : r.points)
    for (std::size_t o = 0; o < sp.outputs.size() && o < p.outputs.size(); ++o) {
      const auto& v = p.outputs[o];
      if (!v.is_null()) ++present[o];
      if (v.is_array()) {
        is_array[o] = true;
        width[o] = std::max<std::size_t>(width[o], v.size());
      }
    }
  const std::string path = (fs::path(dir) / "sweep.csv").string();
  std::ofstream f(path);
  f << "point";
  for (const auto& c : sp.columns) f << "," << CsvCell(c);
  for (std::size_t o = 0; o < sp.outputs.size(); ++o) {
    if (!is_array[o]) {
      f << "," << CsvCell(sp.outputs[o]);
    } else {
      for (std::size_t e = 0; e < width[o]; ++e) f << "," << CsvCell(fmt::format("{}[{}]", sp.outputs[o], e));
    }
  }
  f << ",exit_code\n";
  for (const auto& p : r.points) {
    f << p.index;
    for (const auto& c : sp.points[p.index].cells) f << "," << CsvCell(c);
    for (std::size_t o = 0; o < sp.outputs.size(); ++o) {
      const nlohmann::json v = o < p.outputs.size() ? p.outputs[o] : nlohmann::json();
      if (!is_array[o]) {
        f << "," << Format(v);
      } else {
        for (std::size_t e = 0; e < width[o]; ++e)
          f << "," << (v.is_array() && e < v.size() ? Format(v[e]) : v.is_array() || e ? "" : Format(v));
      }
    }
    f << "," << p.exit_code << "\n";
  }
  f.close();
  if (!f) throw std::runtime_error(fmt::format("{}: error writing the sweep table", path));
  nlohmann::json j;
  j["sweep_file"] = sp.path;
  j["scenario_file"] = sp.scenario_path;
  j["blocks"] = sp.blocks;
  j["keys"] = sp.keys;
  j["columns"] = sp.columns;
  j["outputs"] = sp.outputs;
  nlohmann::json missing = nlohmann::json::array();
  for (std::size_t o = 0; o < sp.outputs.size(); ++o)
    if (present[o] == 0 && !r.points.empty()) missing.push_back(sp.outputs[o]);
  j["outputs_missing"] = missing;
  int completed = 0;
  for (const auto& p : r.points) completed += p.exit_code == 0;
  j["counts"] = {{"points", sp.points.size()}, {"rows", r.points.size()}, {"completed", completed}};
  j["timing"] = {{"wall_s", r.wall_s}, {"threads", r.threads}};
  j["stopped"] = r.stopped;
  std::ofstream(fs::path(dir) / "sweep.json") << j.dump(2) << "\n";
  return j;
}

}  // namespace

nlohmann::json SweepPointsToJson(const SweepResult& r) {
  auto point = [](const SweepPointResult& p) {
    return nlohmann::json{{"index", p.index},           {"values", p.values},
                          {"feasible", p.feasible},     {"computed", p.computed},
                          {"converged", p.converged},   {"revolutions", p.revolutions},
                          {"residual", p.residual},     {"jxy", p.jxy},
                          {"peak_force", p.peak_force}, {"min_opening", p.min_opening},
                          {"hub5", p.hub5},             {"z_r", p.z_r},
                          {"psi", p.psi},               {"force", p.force},
                          {"piston_velocity", p.piston_velocity}, {"opening", p.opening},
                          {"outputs", p.outputs},       {"exit_code", p.exit_code}};
  };
  nlohmann::json pts = nlohmann::json::array();
  for (const auto& p : r.points) pts.push_back(point(p));
  return {{"reference", point(r.reference)}, {"points", pts}, {"stopped", r.stopped},
          {"wall_s", r.wall_s}, {"threads", r.threads}};
}

void SweepPointsFromJson(const nlohmann::json& j, SweepResult& r) {
  auto point = [](const nlohmann::json& q) {
    SweepPointResult p;
    p.index = q.at("index").get<std::size_t>();
    p.values = q.at("values").get<std::vector<double>>();
    p.feasible = q.at("feasible").get<bool>();
    p.computed = q.at("computed").get<bool>();
    p.converged = q.at("converged").get<bool>();
    p.revolutions = q.at("revolutions").get<int>();
    p.residual = q.at("residual").get<double>();
    p.jxy = q.at("jxy").get<double>();
    p.peak_force = q.at("peak_force").get<double>();
    p.min_opening = q.at("min_opening").get<double>();
    for (int l = 0; l < 6; ++l) p.hub5[l] = q.at("hub5").at(l).get<double>();
    for (int l = 0; l < 4; ++l) p.z_r[l] = q.at("z_r").at(l).get<double>();
    p.psi = q.at("psi").get<std::vector<double>>();
    p.force = q.at("force").get<std::vector<double>>();
    p.piston_velocity = q.at("piston_velocity").get<std::vector<double>>();
    p.opening = q.at("opening").get<std::vector<double>>();
    p.outputs = q.at("outputs");
    p.exit_code = q.at("exit_code").get<int>();
    return p;
  };
  r.reference = point(j.at("reference"));
  r.points.clear();
  for (const auto& q : j.at("points")) r.points.push_back(point(q));
  r.stopped = j.at("stopped").get<bool>();
  r.wall_s = j.at("wall_s").get<double>();
  r.threads = j.at("threads").get<int>();
}

SweepResult MergeSweepResults(const SweepSpec& sp, std::vector<SweepResult> parts) {
  SweepResult m;
  if (parts.empty()) return m;
  m.reference = parts.front().reference;
  m.threads = 0;
  for (auto& p : parts) {
    m.wall_s = std::max(m.wall_s, p.wall_s);
    m.threads += p.threads;
    for (auto& q : p.points) m.points.push_back(std::move(q));
  }
  std::sort(m.points.begin(), m.points.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
  m.stopped = m.points.size() < SweepPointCount(sp);
  return m;
}

namespace {

double Normalized(double v, double ref_v) { return ref_v != 0 ? v / ref_v : Nan(); }

// sweep.csv of the grid analysis: each grid point normalized by the reference.
void WriteAnalysisCsv(const std::string& dir, const SweepSpec& sp, const SweepResult& r) {
  const SweepPointResult& ref = r.reference;
  const std::string path = (fs::path(dir) / "sweep.csv").string();
  std::ofstream f(path);
  for (const auto& ax : sp.axes) f << ax.column << ",";
  f << "feasible,J_XY,F_peak,F_X,F_Y,F_Z,M_X,M_Y,M_Z,converged,revolutions,residual,min_opening,J_XY_abs_N,F_peak_abs_N\n";
  for (const auto& p : r.points) {
    for (double v : p.values) f << fmt::format("{:.17g},", v);
    f << (p.feasible ? 1 : 0) << ",";
    if (p.computed) {
      f << fmt::format("{:.10g},{:.10g}", Normalized(p.jxy, ref.jxy), Normalized(p.peak_force, ref.peak_force));
      for (int l = 0; l < 6; ++l) f << fmt::format(",{:.10g}", Normalized(p.hub5[l], ref.hub5[l]));
      f << fmt::format(",{},{},{:.6g},{:.10g},{:.10g},{:.10g}\n", p.converged ? 1 : 0, p.revolutions, p.residual,
                       p.min_opening, p.jxy, p.peak_force);
    } else {
      f << "nan,nan,nan,nan,nan,nan,nan,nan,0,0,nan,nan,nan,nan\n";
    }
  }
  f.close();
  if (!f) throw std::runtime_error(fmt::format("{}: error writing the sweep table", path));
}

nlohmann::json ReferenceValues(const SweepSpec& sp) {
  nlohmann::json refv = nlohmann::json::object();
  for (const auto& [k, v] : sp.reference) refv[k] = v;
  return refv;
}

// sweep.json's grid, reference, bound, counts, timing and stop.
nlohmann::json AnalysisHeader(const SweepSpec& sp, const SweepResult& r) {
  const SweepPointResult& ref = r.reference;
  nlohmann::json j;
  j["sweep_file"] = sp.path;
  j["scenario_file"] = sp.scenario_path;
  nlohmann::json grid = nlohmann::json::array();
  for (const auto& ax : sp.axes)
    grid.push_back({{"key", ax.key}, {"column", ax.column}, {"from", ax.from}, {"to", ax.to}, {"points", ax.points}});
  j["grid"] = grid;
  nlohmann::json hub = nlohmann::json::object();
  for (int l = 0; l < 6; ++l) hub[kHubLoadNames[l]] = ref.hub5[l];
  j["reference"] = {{"values", ReferenceValues(sp)},  {"J_XY_N", ref.jxy},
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
  return j;
}

// The points O, S, N, R of seed 001 Fig. 11 (N the reference).
struct SpecialPoints {
  static constexpr const char* kNames[4] = {"O", "S", "N", "R"};
  const SweepPointResult* pts[4] = {nullptr, nullptr, nullptr, nullptr};
  bool r_fallback = false;  // no feasible point has F_peak < 1: R is the fallback
};

SpecialPoints FindSpecialPoints(const SweepSpec& sp, const SweepResult& r) {
  const SweepPointResult& ref = r.reference;
  SpecialPoints s;
  auto& pts = s.pts;
  pts[2] = &ref;
  for (const auto& p : r.points) {
    if (!p.computed || !p.feasible) continue;
    const double jn = p.jxy / ref.jxy, fn = p.peak_force / ref.peak_force;
    if (!pts[0] || jn < pts[0]->jxy / ref.jxy) pts[0] = &p;
    if (fn <= sp.peak_force_bound && (!pts[1] || jn < pts[1]->jxy / ref.jxy)) pts[1] = &p;
    if (fn < 1.0 && (!pts[3] || jn > pts[3]->jxy / ref.jxy)) pts[3] = &p;
  }
  // No feasible point with a lower peak force than N: R is the point with J_XY > 1 of least F_peak.
  if (!pts[3]) {
    for (const auto& p : r.points) {
      if (!p.computed || !p.feasible || p.jxy <= ref.jxy) continue;
      if (!pts[3] || p.peak_force < pts[3]->peak_force) pts[3] = &p;
    }
    s.r_fallback = pts[3] != nullptr;
  }
  return s;
}

nlohmann::json SpecialPointsJson(const SweepSpec& sp, const SweepResult& r, const SpecialPoints& sps) {
  const SweepPointResult& ref = r.reference;
  const char* meaning[4] = {"least J_XY on the feasible grid", "least J_XY with F_peak <= peak_force_bound",
                            "reference (passive)",
                            sps.r_fallback ? "no feasible point has F_peak < 1: the point with J_XY > 1 of least F_peak"
                                           : "largest J_XY with F_peak < 1"};
  nlohmann::json special = nlohmann::json::object();
  for (int i = 0; i < 4; ++i) {
    if (!sps.pts[i]) {
      special[SpecialPoints::kNames[i]] = nullptr;
      continue;
    }
    const auto& p = *sps.pts[i];
    nlohmann::json v = nlohmann::json::object();
    if (i == 2) {
      v = ReferenceValues(sp);
    } else {
      for (std::size_t a = 0; a < sp.axes.size(); ++a) v[sp.axes[a].key] = p.values[a];
    }
    nlohmann::json hn = nlohmann::json::object();
    for (int l = 0; l < 6; ++l) hn[kHubLoadNames[l]] = Normalized(p.hub5[l], ref.hub5[l]);
    special[SpecialPoints::kNames[i]] = {{"meaning", meaning[i]},       {"values", v},
                                         {"J_XY", p.jxy / ref.jxy},     {"F_peak", p.peak_force / ref.peak_force},
                                         {"hub_5rev", hn},              {"min_opening", p.min_opening},
                                         {"J_XY_abs_N", p.jxy},         {"F_peak_abs_N", p.peak_force}};
  }
  return special;
}

// Sensitivity at the reference by central differences over the grid spacing (two-axis grids).
nlohmann::json SensitivityJson(const SweepSpec& sp, const SweepResult& r) {
  const SweepPointResult& ref = r.reference;
  nlohmann::json sens;
  sens["method"] = "central differences over the grid spacing at the reference grid point";
  if (sp.axes.size() != 2) {
    sens["note"] = "computed for two-axis grids only";
    return sens;
  }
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
  if (!(on_grid && nb[0] && nb[1] && nb[2] && nb[3])) {
    sens["note"] = "the reference is not an interior grid point with computed neighbours";
    return sens;
  }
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
  return sens;
}

// points.h5: azimuth histories of O, S, N, R normalized by N's max |.| (seed 001 Fig. 12).
void WritePointsHdf5(const std::string& dir, const SweepResult& r, const SpecialPoints& sps) {
  const SweepPointResult& ref = r.reference;
  if (!ref.computed || ref.psi.empty()) return;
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
    const SweepPointResult* p = sps.pts[i];
    if (!p || p->psi.size() != n) continue;
    const std::string pn = SpecialPoints::kNames[i];
    chans.push_back({rec.Add(pn + "_F_D", "1", "damper force / max |F_D(N)|"), &p->force});
    scale.push_back(nf);
    chans.push_back({rec.Add(pn + "_v_P", "1", "piston velocity / max |v_P(N)|"), &p->piston_velocity});
    scale.push_back(nv);
    chans.push_back({rec.Add(pn + "_x_V", "1", "restrictor opening x_V,norm / max |x_V(N)|"), &p->opening});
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

}  // namespace

nlohmann::json WriteSweep(const std::string& dir, const SweepSpec& sp, const SweepResult& r) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot create the output directory: {}", dir, ec.message()));
  if (sp.generic) return WriteGenericSweep(dir, sp, r);
  WriteAnalysisCsv(dir, sp, r);
  nlohmann::json j = AnalysisHeader(sp, r);
  const SpecialPoints sps = FindSpecialPoints(sp, r);
  j["points"] = SpecialPointsJson(sp, r, sps);
  j["sensitivity"] = SensitivityJson(sp, r);
  WritePointsHdf5(dir, r, sps);
  const std::string jp = (fs::path(dir) / "sweep.json").string();
  std::ofstream f(jp);
  f << j.dump(2) << "\n";
  f.close();
  if (!f) throw std::runtime_error(fmt::format("{}: error writing the sweep analysis", jp));
  return j;
}

}  // namespace rths::scenario
