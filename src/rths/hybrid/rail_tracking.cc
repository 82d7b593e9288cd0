#include "rths/hybrid/rail_tracking.h"

#include <cmath>
#include <algorithm>
#include <limits>
#include <stdexcept>

namespace rths::hybrid {

ForceTracking TrackingIndex(std::span<const double> measured, std::span<const double> desired,
                            std::size_t i0) {
  ForceTracking r;
  const std::size_t n = std::min(measured.size(), desired.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (n < i0 + 2) {
    r.kappa = r.rmse = nan;
    return r;
  }
  r.samples = n - i0;
  double mean = 0;
  for (std::size_t i = i0; i < n; ++i) mean += measured[i];
  mean /= static_cast<double>(r.samples);
  double se = 0, sv = 0;
  for (std::size_t i = i0; i < n; ++i) {
    const double e = measured[i] - desired[i];
    const double d = measured[i] - mean;
    se += e * e;
    sv += d * d;
  }
  r.rmse = std::sqrt(se / static_cast<double>(r.samples));
  r.kappa = sv > 0 ? 1.0 - se / sv : nan;
  return r;
}


}  // namespace rths::hybrid
