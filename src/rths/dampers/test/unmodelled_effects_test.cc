#include "rths/dampers/unmodelled_effects.h"

#include <gtest/gtest.h>

#include <cmath>

#include "rths/core/error.h"
#include "rths/core/testing/limit_malloc.h"
#include "rths/dampers/linear_viscous.h"

namespace rths::dampers {
namespace unmodelled_effects_test {

// A base whose force is its command, to observe the field lag directly.
class CommandEcho final : public Damper {
 public:
  std::string_view name() const override { return "echo"; }
  void Reset() override { f_ = 0; }
  void Advance(double, const Motion&, const Motion&, double u) noexcept override { f_ = u; }
  double force() const noexcept override { return f_; }
  bool healthy() const noexcept override { return true; }

 private:
  double f_ = 0;
};

TEST(UnmodelledEffects, FieldLagIsTheExactFirstOrderResponse) {
  UnmodelledEffects e;
  e.field_lag_s = 0.02;
  e.substeps = 3;
  WithUnmodelledEffects d(std::make_unique<CommandEcho>(), e);
  const Motion rest{};
  const double h = 1e-3;
  for (int k = 1; k <= 100; ++k) {
    d.Advance(h, rest, rest, 1.0);
    EXPECT_NEAR(d.field_command(), 1.0 - std::exp(-k * h / 0.02), 1e-12) << k;
  }
  // The base sees the mean over the last substep of the exact response.
  const double t1 = 100 * h, t0 = t1 - h / 3;
  const double mean = 1.0 - (0.02 / (h / 3)) * (std::exp(-t0 / 0.02) - std::exp(-t1 / 0.02));
  EXPECT_NEAR(d.force(), mean, 1e-12);
}

TEST(UnmodelledEffects, DahlFrictionAtConstantSpeedFollowsItsClosedForm) {
  UnmodelledEffects e;
  e.dahl_stiffness = 2e5;
  e.dahl_force = 40.0;
  WithUnmodelledEffects d(std::make_unique<LinearViscous>(LinearViscousParams{100.0, 0.0}), e);
  const double v = 0.01, h = 1e-3;
  double x = 0;
  for (int k = 1; k <= 50; ++k) {
    const Motion a{x, v, 0}, b{x + v * h, v, 0};
    d.Advance(h, a, b, 0.0);
    x += v * h;
    // dF/dx = σ (1 − F/F_s): F = F_s (1 − e^{−σ x / F_s}); plus the viscous base c v.
    EXPECT_NEAR(d.force(), 100.0 * v + 40.0 * (1 - std::exp(-2e5 * x / 40.0)), 1e-9) << k;
  }
}

TEST(UnmodelledEffects, InertiaAndBadInput) {
  UnmodelledEffects e;
  e.moving_mass_kg = 2.5;
  WithUnmodelledEffects d(std::make_unique<LinearViscous>(LinearViscousParams{0.0, 0.0}), e);
  d.Advance(1e-3, Motion{0, 0, 1.0}, Motion{0, 0, 3.0}, 0.0);
  EXPECT_DOUBLE_EQ(d.force(), 7.5);
  testing::AllocationCounter counter;
  d.Advance(1e-3, Motion{0, 0, 3.0}, Motion{0, 0, 4.0}, 0.0);
  EXPECT_EQ(counter.count(), 0u);
  UnmodelledEffects bad;
  bad.dahl_stiffness = 1e5;
  try {
    bad.Validate("x.toml", "truth");
    FAIL();
  } catch (const ConfigError& err) {
    EXPECT_NE(std::string(err.what()).find("truth.dahl_force"), std::string::npos) << err.what();
  }
  bad = {};
  bad.field_lag_s = -1;
  EXPECT_THROW(bad.Validate(), ConfigError);
}

}  // namespace unmodelled_effects_test
}  // namespace rths::dampers
