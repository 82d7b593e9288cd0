#include "rths/inverse/lookup_table.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "rths/core/error.h"

namespace rths::inverse {
namespace {

std::string Key(std::string_view prefix, std::string_view key) { return std::string(prefix) + std::string(key); }

void CheckGrid(const std::vector<double>& g, std::string_view file, const std::string& key, double min) {
  if (g.size() < 2) {
    throw ConfigError::At(file, key, fmt::format("{} values", g.size()), "needs at least 2 grid values");
  }
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (!std::isfinite(g[i]) || g[i] < min) {
      throw ConfigError::At(file, fmt::format("{}[{}]", key, i), fmt::format("{}", g[i]),
                            fmt::format("must be a finite number >= {}", min));
    }
    if (i > 0 && !(g[i] > g[i - 1])) {
      throw ConfigError::At(file, fmt::format("{}[{}]", key, i), fmt::format("{}", g[i]),
                            "the grid must be strictly increasing");
    }
  }
}

// Index j with g[j] <= x <= g[j+1] (x clamped) and the fraction s in [0, 1].
void Locate(const std::vector<double>& g, double x, std::size_t* j, double* s) noexcept {
  const std::size_t n = g.size();
  if (!(x > g.front())) {
    *j = 0;
    *s = 0.0;
    return;
  }
  if (x >= g.back()) {
    *j = n - 2;
    *s = 1.0;
    return;
  }
  const auto it = std::upper_bound(g.begin(), g.end(), x);
  *j = static_cast<std::size_t>(it - g.begin()) - 1;
  *s = (x - g[*j]) / (g[*j + 1] - g[*j]);
}

}  // namespace

void ForceTable::Validate(std::string_view file, std::string_view prefix) const {
  CheckGrid(velocity, file, Key(prefix, "velocity_m_s"), -1e300);
  CheckGrid(current, file, Key(prefix, "current_A"), 0.0);
  const std::string fk = Key(prefix, "force_N");
  if (force.rows() != static_cast<Eigen::Index>(velocity.size()) ||
      force.cols() != static_cast<Eigen::Index>(current.size())) {
    throw ConfigError::At(file, fk, fmt::format("{}x{}", force.rows(), force.cols()),
                          fmt::format("must be {}x{} (velocity x current)", velocity.size(), current.size()));
  }
  for (Eigen::Index j = 0; j < force.rows(); ++j) {
    for (Eigen::Index k = 0; k < force.cols(); ++k) {
      if (!std::isfinite(force(j, k))) {
        throw ConfigError::At(file, fmt::format("{}[{}][{}]", fk, j, k), fmt::format("{}", force(j, k)),
                              "must be a finite number");
      }
    }
    const double v = velocity[static_cast<std::size_t>(j)];
    bool up = true, down = true;
    for (Eigen::Index k = 1; k < force.cols(); ++k) {
      up = up && force(j, k) >= force(j, k - 1);
      down = down && force(j, k) <= force(j, k - 1);
    }
    const bool ok = v > 0 ? up : (v < 0 ? down : (up || down));
    if (!ok) {
      throw ConfigError::At(file, fmt::format("{}[{}]", fk, j), fmt::format("row at {} m/s", v),
                            "the force must be monotone in current",
                            "non-decreasing for v > 0, non-increasing for v < 0");
    }
  }
}

double ForceTable::Interpolate(double v, double i) const noexcept {
  std::size_t j = 0, k = 0;
  double s = 0, r = 0;
  Locate(velocity, v, &j, &s);
  Locate(current, i, &k, &r);
  const auto J = static_cast<Eigen::Index>(j), K = static_cast<Eigen::Index>(k);
  return (1 - s) * (1 - r) * force(J, K) + s * (1 - r) * force(J + 1, K) + (1 - s) * r * force(J, K + 1) +
         s * r * force(J + 1, K + 1);
}

void ForceTableSpec::Validate(std::string_view file, std::string_view prefix) const {
  std::vector<double> sp = speeds;
  CheckGrid(sp, file, Key(prefix, "speeds_m_s"), 1e-9);
  CheckGrid(currents, file, Key(prefix, "currents_A"), 0.0);
  if (!(frequency_hz > 0 && frequency_hz <= 100)) {
    throw ConfigError::At(file, Key(prefix, "frequency_hz"), fmt::format("{}", frequency_hz), "must be in (0, 100]");
  }
  if (cycles < 2 || cycles > 100) {
    throw ConfigError::At(file, Key(prefix, "cycles"), fmt::format("{}", cycles), "must be an integer in [2, 100]");
  }
  if (!(dt > 0 && dt * frequency_hz < 0.01)) {
    throw ConfigError::At(file, Key(prefix, "dt"), fmt::format("{}", dt), "needs at least 100 steps per cycle");
  }
  if (substeps < 1 || substeps > 1024) {
    throw ConfigError::At(file, Key(prefix, "substeps"), fmt::format("{}", substeps), "must be in [1, 1024]");
  }
  if (!(min_amplitude_m >= 0 && min_amplitude_m <= 1.0)) {
    throw ConfigError::At(file, Key(prefix, "min_amplitude_m"), fmt::format("{}", min_amplitude_m),
                          "must be in [0, 1] m");
  }
}

double ForceTableSpec::FrequencyFor(double speed) const {
  if (min_amplitude_m <= 0) return frequency_hz;
  return std::min(frequency_hz, speed / (4.0 * min_amplitude_m));
}

ForceTable CharacterizeForceTable(dampers::Damper& damper, const ForceTableSpec& spec) {
  spec.Validate();
  const std::size_t ns = spec.speeds.size(), nc = spec.currents.size();
  ForceTable t;
  t.current = spec.currents;
  t.velocity.resize(2 * ns);
  for (std::size_t j = 0; j < ns; ++j) {
    t.velocity[ns - 1 - j] = -spec.speeds[j];
    t.velocity[ns + j] = spec.speeds[j];
  }
  t.force.resize(static_cast<Eigen::Index>(2 * ns), static_cast<Eigen::Index>(nc));
  for (std::size_t j = 0; j < ns; ++j) {
    const double speed = spec.speeds[j], f = spec.FrequencyFor(speed), period = 1.0 / f, amp = speed / (4 * f);
    const long steps = std::lround(spec.cycles * period / spec.dt);
    // Triangle starting at x = 0 moving up: x(t) = amp * tri(t), velocity ±speed.
    auto motion = [&](double time) {
      double ph = std::fmod(time * f, 1.0);  // phase in [0, 1)
      if (ph < 0.25) return Motion{4 * amp * ph, speed, 0};
      if (ph < 0.75) return Motion{amp * (2 - 4 * ph), -speed, 0};
      return Motion{amp * (4 * ph - 4), speed, 0};
    };
    for (std::size_t k = 0; k < nc; ++k) {
      damper.Reset();
      double sum_pos = 0, sum_neg = 0;
      long n_pos = 0, n_neg = 0;
      Motion m0 = motion(0.0);
      for (long n = 1; n <= steps; ++n) {
        const double t1 = n * spec.dt;
        const Motion m1 = motion(t1);
        for (int q = 1; q <= spec.substeps; ++q) {
          damper.Advance(spec.dt / spec.substeps, Lerp(m0, m1, double(q - 1) / spec.substeps),
                         Lerp(m0, m1, double(q) / spec.substeps), spec.currents[k]);
        }
        m0 = m1;
        if (t1 < period) continue;
        // Second half of each constant-velocity phase: up phase [0.75, 1.25) (mod 1), second half
        // [1.0, 1.25) i.e. phase [0, 0.25); down phase [0.25, 0.75), second half [0.5, 0.75).
        const double ph = std::fmod(t1 * f, 1.0);
        if (ph > 0.02 && ph < 0.23) {
          sum_pos += damper.force();
          ++n_pos;
        } else if (ph > 0.52 && ph < 0.73) {
          sum_neg += damper.force();
          ++n_neg;
        }
      }
      t.force(static_cast<Eigen::Index>(ns + j), static_cast<Eigen::Index>(k)) = sum_pos / std::max(1L, n_pos);
      t.force(static_cast<Eigen::Index>(ns - 1 - j), static_cast<Eigen::Index>(k)) = sum_neg / std::max(1L, n_neg);
    }
  }
  damper.Reset();
  t.Validate("CharacterizeForceTable");
  return t;
}

LookupTableInverse::LookupTableInverse(ForceTable table) : table_(std::move(table)) {
  table_.Validate();
  row_.resize(table_.current.size());
}

double LookupTableInverse::InvertAt(double v, double fd) noexcept {
  const auto& I = table_.current;
  if (!std::isfinite(v) || !std::isfinite(fd)) return I.front();
  std::size_t j = 0;
  double s = 0;
  Locate(table_.velocity, v, &j, &s);
  const auto J = static_cast<Eigen::Index>(j);
  const std::size_t n = I.size();
  for (std::size_t k = 0; k < n; ++k) {
    const auto K = static_cast<Eigen::Index>(k);
    row_[k] = (1 - s) * table_.force(J, K) + s * table_.force(J + 1, K);
  }
  // First crossing from the low-current end.
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double a = row_[k], b = row_[k + 1];
    if (fd == a) return I[k];
    if ((fd > a && fd <= b) || (fd < a && fd >= b)) return I[k] + (fd - a) / (b - a) * (I[k + 1] - I[k]);
  }
  // Out of range: the nearest node (ties: the lower current).
  std::size_t best = 0;
  for (std::size_t k = 1; k < n; ++k) {
    if (std::abs(row_[k] - fd) < std::abs(row_[best] - fd)) best = k;
  }
  return I[best];
}

double LookupTableInverse::Current(double desired_force, double, double, double velocity) noexcept {
  return InvertAt(velocity, desired_force);
}

}  // namespace rths::inverse
