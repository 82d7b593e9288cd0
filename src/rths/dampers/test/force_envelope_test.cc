#include "rths/dampers/force_envelope.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "rths/dampers/bmm_damper.h"
#include "rths/dampers/linear_viscous.h"

namespace rths::dampers {
namespace force_envelope_test {

// A damper whose force is (c0 + c1 i) v: its envelope between i = 0 and 1 is known in closed
// form, [c0 v, (c0 + c1) v] ordered, and linear interpolation on the grid is exact for it.
class CurrentViscous final : public Damper {
 public:
  std::string_view name() const override { return "current_viscous"; }
  void Reset() override { f_ = 0; }
  void Advance(double, const Motion&, const Motion& m1, double i) noexcept override { f_ = (100.0 + 900.0 * i) * m1.v; }
  double force() const noexcept override { return f_; }
  bool healthy() const noexcept override { return true; }

 private:
  double f_ = 0;
};

TEST(ForceEnvelope, ClosedFormForAForceLinearInVelocityAndCurrent) {
  CurrentViscous d;
  const auto e = MakeForceEnvelope(d, 0.1, 11, 0.0, 1.0, 1e-3, 0.01);
  ASSERT_EQ(e.velocity.size(), 11u);
  for (double v : {-0.1, -0.037, 0.0, 0.021, 0.1, 0.3}) {
    const double vc = std::clamp(v, -0.1, 0.1);
    const auto [lo, hi] = e.At(v);
    EXPECT_NEAR(lo, std::min(100.0 * vc, 1000.0 * vc), 1e-9) << v;
    EXPECT_NEAR(hi, std::max(100.0 * vc, 1000.0 * vc), 1e-9) << v;
  }
  // The linear viscous damper with a spring k: after settle_s at v the force is c v + k v settle_s.
  LinearViscous lv(LinearViscousParams{2000.0, 5000.0});
  EXPECT_NEAR(SteadyVelocityForce(lv, 0.02, 0.0, 1e-3, 0.2), 2000.0 * 0.02 + 5000.0 * 0.02 * 0.2, 1e-6);
}

// The BMM MR damper: dissipative at both commands (force with the sign of v), stronger at 1 A
// than at 0 A at every non-zero rate, and odd up to its small correction force F_c.
TEST(ForceEnvelope, BmmEnvelopeIsDissipativeAndOrderedByCurrent) {
  BmmDamper d(Seed003BmmParams());
  const auto e = MakeForceEnvelope(d, 0.05, 5, 0.0, 1.0, 1e-4, 0.1);
  for (std::size_t i = 0; i < e.velocity.size(); ++i) {
    const double v = e.velocity[i];
    if (v == 0.0) continue;
    const double fc = Seed003BmmParams().correction_force;
    EXPECT_GT((e.force_low[i] - fc) * v, 0.0) << v;
    EXPECT_GT(std::abs(e.force_high[i] - fc), std::abs(e.force_low[i] - fc)) << v;
  }
}

}  // namespace force_envelope_test
}  // namespace rths::dampers
