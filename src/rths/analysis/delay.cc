#include "rths/analysis/delay.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "rths/analysis/validate.h"
#include "rths/core/error.h"

namespace rths::analysis {
namespace {

constexpr std::string_view kEstimateDelayFn = "rths::analysis::EstimateDelay";

// rho(m) over the overlap; 0 when either overlapping part is identically zero.
double Correlation(std::span<const double> xt, std::span<const double> xm, long m) {
  const long n_total = static_cast<long>(xt.size());
  const long n0 = m >= 0 ? 0 : -m;
  const long n1 = m >= 0 ? n_total - m : n_total;
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (long n = n0; n < n1; ++n) {
    const double a = xt[n];
    const double b = xm[n + m];
    sxy += a * b;
    sxx += a * a;
    syy += b * b;
  }
  const double den = std::sqrt(sxx * syy);
  return den > 0.0 ? sxy / den : 0.0;
}

}  // namespace

DelayEstimate EstimateDelay(std::span<const double> target, std::span<const double> measured,
                            double dt, double min_lag_s, double max_lag_s) {
  internal::RequireSamples(kEstimateDelayFn, "target", target, 3);
  internal::RequireSameLength(kEstimateDelayFn, "target", target, "measured", measured);
  internal::RequirePositive(kEstimateDelayFn, "dt", dt);
  if (!(std::isfinite(min_lag_s) && std::isfinite(max_lag_s) && min_lag_s <= max_lag_s)) {
    throw ConfigError::At(kEstimateDelayFn, "lag range",
                          fmt::format("[{}, {}] s", min_lag_s, max_lag_s),
                          "empty or non-finite lag range", "finite min_lag_s <= max_lag_s");
  }
  // A small tolerance so that 0.050 s / (1/1000 s) = 50 is not floored to 49 by rounding.
  constexpr double kTol = 1e-9;
  const long m_lo = static_cast<long>(std::ceil(min_lag_s / dt - kTol));
  const long m_hi = static_cast<long>(std::floor(max_lag_s / dt + kTol));
  const long n = static_cast<long>(target.size());
  if (m_lo > m_hi || m_hi > n - 2 || m_lo < -(n - 2)) {
    throw ConfigError::At(
        kEstimateDelayFn, "lag range", fmt::format("[{}, {}] samples", m_lo, m_hi),
        "no whole lag in range, or the range leaves < 2 overlapping samples",
        fmt::format("lags within [-{}, {}] samples at dt = {} s", n - 2, n - 2, dt));
  }
  // Sample-resolution search.
  long best = m_lo;
  double best_rho = -std::numeric_limits<double>::infinity();
  bool any_nonzero = false;
  for (long m = m_lo; m <= m_hi; ++m) {
    const double rho = Correlation(target, measured, m);
    if (rho != 0.0) any_nonzero = true;
    if (rho > best_rho) {
      best_rho = rho;
      best = m;
    }
  }
  if (!any_nonzero) {
    throw ConfigError::At(kEstimateDelayFn, "target/measured", "identically zero over the overlap",
                          "correlation undefined", "signals with non-zero energy");
  }
  DelayEstimate est;
  est.lag_samples = best;
  est.correlation = best_rho;
  est.lag_s = static_cast<double>(best) * dt;
  if (best == m_lo || best == m_hi) {
    est.at_bound = true;
    return est;
  }
  // Parabolic refinement of the correlation peak.
  const double rm = Correlation(target, measured, best - 1);
  const double rp = Correlation(target, measured, best + 1);
  const double curvature = rm - 2.0 * best_rho + rp;
  if (curvature < 0.0) {
    double delta = 0.5 * (rm - rp) / curvature;
    delta = std::clamp(delta, -0.5, 0.5);
    est.lag_s = (static_cast<double>(best) + delta) * dt;
  }
  return est;
}

}  // namespace rths::analysis
