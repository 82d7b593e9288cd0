// rths hybrid: the force-tracking index of seed 003 Eq. (21) for the rail HIL test.
#pragma once

#include <cstddef>
#include <span>

namespace rths::hybrid {

// Tracking index of seed 003 Eq. (21) (an R²): κ = 1 − Σ(F_m − F_d)² / Σ(F_m − mean F_m)², over
// samples [i0, n). Also the RMSE √(Σ(F_m − F_d)²/N). NaN when fewer than 2 samples or F_m constant.
struct ForceTracking {
  double kappa = 0.0, rmse = 0.0;
  std::size_t samples = 0;
};
ForceTracking TrackingIndex(std::span<const double> measured, std::span<const double> desired,
                            std::size_t i0 = 0);

}  // namespace rths::hybrid
