#include "rths/dampers/coil.h"

#include <gtest/gtest.h>

#include <cmath>

#include "rths/core/error.h"
#include "rths/core/testing/limit_malloc.h"

namespace rths::dampers {
namespace coil_test {

// Seed 003 Eq. (16) step response: 0 before T_d, then 1 − e^{−(t − T_d)/τ}; and a ramp input
// (which the first-order hold integrates exactly): u = t → y = (t − T_d) − τ (1 − e^{−(t−T_d)/τ}).
TEST(FieldLag, MatchesTheClosedFormOfEquation16) {
  for (double dt : {1e-3, 1e-4}) {
    FieldLag lag(FieldLagParams{}, dt);
    EXPECT_EQ(lag.delay_steps(), static_cast<std::size_t>(std::llround(0.005 / dt)));
    const double tau = 0.00956, td = 0.005;
    double max_err_ramp = 0.0;
    for (int k = 1; k <= static_cast<int>(0.1 / dt); ++k) {
      const double t = k * dt;
      const double y = lag.Advance(t);
      const double s = t - td;
      const double ref = s <= 0 ? 0.0 : s - tau * (1 - std::exp(-s / tau));
      max_err_ramp = std::max(max_err_ramp, std::abs(y - ref));
    }
    EXPECT_LT(max_err_ramp, 1e-12) << dt;
    lag.Reset();
    // Step at t = 0 (sampled: the hold ramps it over the first step, so compare after 2 steps).
    double t95 = -1.0;
    for (int k = 1; k <= static_cast<int>(0.1 / dt); ++k) {
      const double y = lag.Advance(1.0);
      if (t95 < 0 && y >= 0.95) t95 = k * dt;
    }
    EXPECT_NEAR(t95, td + tau * std::log(20.0) + 0.5 * dt, dt) << dt;
  }
}

TEST(Coil, ExactRlResponseAndErrors) {
  Coil coil(CoilParams{});
  for (int k = 1; k <= 100; ++k) {
    coil.Advance(1e-3, 12.0);
    EXPECT_NEAR(coil.current(), 12.0 / 5.0 * (1 - std::exp(-k * 1e-3 / 0.02)), 1e-12);
  }
  testing::AllocationCounter counter;
  coil.Advance(1e-3, 0.0);
  EXPECT_EQ(counter.count(), 0u);
  FieldLagParams f;
  f.delay = -1.0;
  try {
    f.Validate("rail.toml", "field_lag");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("field_lag.delay"), std::string::npos);
  }
}

}  // namespace coil_test
}  // namespace rths::dampers
