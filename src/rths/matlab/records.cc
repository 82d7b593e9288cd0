#include "rths/matlab/records.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include "rths/core/error.h"
#include "rths/core/units.h"
#include "rths/matlab/mat_file.h"

namespace rths::matlab {
namespace {

// dt of a strictly increasing time vector when uniform (to 1e-6 of a step), else 0.
double UniformStep(const MatFile& f, const std::string& name, const std::string& what, const std::vector<double>& t) {
  for (std::size_t k = 1; k < t.size(); ++k)
    if (!(t[k] > t[k - 1]))
      f.Fail(name, what, fmt::format("is not strictly increasing: element {} = {} after {}", k + 1, t[k], t[k - 1]));
  const double mean = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  for (std::size_t k = 1; k < t.size(); ++k)
    if (std::abs((t[k] - t[k - 1]) - mean) > 1e-6 * mean) return 0.0;
  return mean;
}

}  // namespace

excitation::GroundMotion ReadGroundMotionMat(const MatGroundMotionSpec& spec) {
  const std::string& p = spec.key_prefix;
  if (!std::isfinite(spec.scale) || spec.scale == 0.0)
    throw ConfigError::At(spec.path, p + ".scale", fmt::format("{}", spec.scale), "must be finite and non-zero");
  MatFile f(spec.path);
  const std::string what = p + ".variable";
  const std::string hint = fmt::format("expected an N×2 [t a] or an N×1 with dt ({0}.dt) or a time variable ({0}.time_variable)", p);
  const MatMatrix m = f.Matrix(spec.variable, what);
  std::vector<double> t, a;
  if (!m.is_vector()) {
    if (m.cols != 2 || m.rows < 2)
      f.Fail(spec.variable, what, fmt::format("is {}x{}; {}", m.rows, m.cols, hint));
    if (spec.dt > 0 || !spec.time_variable.empty())
      f.Fail(spec.variable, what,
             fmt::format("is an N×2 [t a] matrix, which carries its own time; leave {0}.dt and {0}.time_variable unset", p));
    for (std::size_t k = 0; k < m.rows; ++k) {
      t.push_back(m.at(k, 0));
      a.push_back(m.at(k, 1));
    }
  } else {
    a = m.data;
    if (a.size() < 2) f.Fail(spec.variable, what, fmt::format("has {} sample(s); a record needs at least 2", a.size()));
    if (!spec.time_variable.empty()) {
      if (spec.dt > 0)
        throw ConfigError::At(spec.path, p + ".dt", fmt::format("{}", spec.dt),
                              fmt::format("give either {0}.dt or {0}.time_variable, not both", p));
      t = f.Vector(spec.time_variable, p + ".time_variable", 2);
      if (t.size() != a.size())
        f.Fail(spec.time_variable, p + ".time_variable",
               fmt::format("has {} element(s) but '{}' has {}; they must have the same length", t.size(), spec.variable,
                           a.size()));
    } else if (spec.dt > 0 && std::isfinite(spec.dt)) {
      for (std::size_t k = 0; k < a.size(); ++k) t.push_back(static_cast<double>(k) * spec.dt);
    } else {
      f.Fail(spec.variable, what, fmt::format("is a {}x{} vector without a time step; {}", m.rows, m.cols, hint));
    }
  }
  const std::string tname = m.is_vector() ? spec.time_variable : spec.variable;
  double dt = spec.dt > 0 && m.is_vector() && spec.time_variable.empty() ? spec.dt : UniformStep(f, tname, what, t);
  excitation::GroundMotion g;
  const double factor = spec.scale * (spec.units == excitation::AccelUnits::kG ? units::kStandardGravity : 1.0);
  g.start_time = t.front();
  g.times.resize(t.size());
  g.accel.resize(a.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    g.times[k] = t[k] - g.start_time;
    g.accel[k] = factor * a[k];
  }
  g.dt = dt;
  std::size_t peak = 0;
  for (std::size_t k = 1; k < g.accel.size(); ++k)
    if (std::abs(g.accel[k]) > std::abs(g.accel[peak])) peak = k;
  g.pga = std::abs(g.accel[peak]);
  g.pga_time = g.times[peak];
  g.source = fmt::format("{} (format mat, variable {}{}, units {}, scale {}, {} samples)", spec.path, spec.variable,
                         spec.time_variable.empty() ? "" : ", time " + spec.time_variable,
                         excitation::ToString(spec.units), spec.scale, g.accel.size());
  return g;
}

std::vector<identification::ForceRecord> ReadMeasuredDamperMat(const MeasuredDamperSpec& spec) {
  MatFile f(spec.path);
  const MatMatrix x = f.Matrix(spec.displacement, "displacement, m");
  const MatMatrix F = f.Matrix(spec.force, "force, N");
  // A vector is one record (N×1 or 1×N); a matrix is one record per column.
  auto shape = [](const MatMatrix& m) {
    return m.is_vector() ? std::pair<std::size_t, std::size_t>{m.length(), 1} : std::pair{m.rows, m.cols};
  };
  const auto [n, k] = shape(x);
  if (n < 2) f.Fail(spec.displacement, "displacement, m", fmt::format("has {} sample(s); expected at least 2", n));
  auto same = [&](const MatMatrix& m, const std::string& name, const std::string& what) {
    if (shape(m) != std::pair{n, k})
      f.Fail(name, what, fmt::format("is {}x{}; expected the shape of '{}' ({}x{}: N samples × K records)", m.rows,
                                     m.cols, spec.displacement, x.rows, x.cols));
  };
  same(F, spec.force, "force, N");
  std::optional<MatMatrix> v, I;
  if (!spec.velocity.empty()) {
    v = f.Matrix(spec.velocity, "velocity, m/s");
    same(*v, spec.velocity, "velocity, m/s");
  }
  if (!spec.current.empty()) {
    I = f.Matrix(spec.current, "current, A");
    const bool per_record = I->length() == k && (I->rows == 1 || k == 1 ? true : I->is_vector());
    if (!per_record && shape(*I) != std::pair{n, k})
      f.Fail(spec.current, "current, A",
             fmt::format("is {}x{}; expected the shape of '{}' ({}x{}), or 1x{} (one constant current per record)",
                         I->rows, I->cols, spec.displacement, x.rows, x.cols, k));
  }
  double dt = spec.dt;
  if (dt <= 0 && !spec.dt_variable.empty()) {
    dt = f.Scalar(spec.dt_variable, "time step, s");
    if (!(dt > 0)) f.Fail(spec.dt_variable, "time step, s", fmt::format("is {}; expected a positive time step", dt));
  }
  if (dt <= 0 && !spec.time_variable.empty()) {
    const auto t = f.Vector(spec.time_variable, "time, s", 2);
    if (t.size() != n)
      f.Fail(spec.time_variable, "time, s", fmt::format("has {} element(s); expected {} (one per sample)", t.size(), n));
    dt = UniformStep(f, spec.time_variable, "time, s", t);
    if (dt <= 0) f.Fail(spec.time_variable, "time, s", "is not uniformly spaced; force records need a constant time step");
  }
  if (dt <= 0)
    throw ConfigError(fmt::format("{}: no time step: give dt, a scalar dt variable or a time vector variable", spec.path));
  auto col = [&](const MatMatrix& m, std::size_t j) {
    std::vector<double> c(n);
    for (std::size_t i = 0; i < n; ++i) c[i] = m.is_vector() ? m.data[i] : m.at(i, j);
    return c;
  };
  const std::string stem = std::filesystem::path(spec.path).stem().string();
  std::vector<identification::ForceRecord> out;
  for (std::size_t j = 0; j < k; ++j) {
    identification::ForceRecord r;
    r.name = k == 1 ? stem : fmt::format("{}:{}", stem, j + 1);
    r.dt = dt;
    r.x = col(x, j);
    r.force = col(F, j);
    if (v) {
      r.v = col(*v, j);
    } else {
      r.v.resize(n);
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 == n ? n - 1 : i + 1;
        r.v[i] = (r.x[b] - r.x[a]) / ((b - a) * dt);
      }
    }
    if (!I) {
      r.command.assign(n, 0.0);
    } else if (I->length() == k && !(k == 1 && I->length() == n && n > 1)) {
      r.command.assign(n, I->data[j]);
    } else {
      r.command = col(*I, j);
    }
    r.Validate();
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace rths::matlab
