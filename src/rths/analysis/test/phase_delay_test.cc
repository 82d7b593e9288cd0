#include "rths/analysis/phase_delay.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "rths/core/error.h"

namespace rths::analysis {
namespace phase_delay_test {

// A first-order lag G = g/(s + p) behind the first-order inverse of a mismatched pole,
// C = (s + a)/b: C G = (g/b)(s + a)/(s + p), whose phase is atan(w/a) - atan(w/p), so the
// residual delay is (atan(w/p) - atan(w/a))/w + d in closed form. Seed 000's Eq. (17) rig with
// the Eq. (20) inverse, and a pole far from the plant's, at 3.5 Hz and at frequencies where the
// lag is large; zero for the exact inverse; the added delay adds.
TEST(ResidualDelay, FirstOrderLagWithAMismatchedInverseMatchesTheClosedForm) {
  struct Case {
    double g, p, a, b;
  };
  for (const Case& c : {Case{166.5, 169.3, 245.0, 241.0}, Case{166.5, 169.3, 2126.0, 2091.0},
                        Case{100.0, 50.0, 20.0, 40.0}}) {
    const TransferFunction plant{{c.g}, {1.0, c.p}};
    const TransferFunction comp{{1.0, c.a}, {c.b}};
    for (double w : {2 * std::numbers::pi * 3.5, 100.0, 295.0, 2000.0}) {
      for (double d : {0.0, 1.5e-3}) {
        const double closed = (std::atan(w / c.p) - std::atan(w / c.a)) / w + d;
        SCOPED_TRACE(::testing::Message() << "p=" << c.p << " a=" << c.a << " w=" << w << " d=" << d);
        EXPECT_NEAR(ResidualDelay(comp, plant, w, d), closed, 1e-12 * (1.0 + std::abs(closed) * 1e3));
      }
    }
    // The exact inverse (a = p, b = g) leaves no delay at any frequency.
    EXPECT_NEAR(ResidualDelay({{1.0, c.p}, {c.g}}, plant, 321.0), 0.0, 1e-15);
  }
  // Seed 000 Sec. 4: at 3.5 Hz the Eq. (20) inverse on the Eq. (17) rig leaves 1.8 ms.
  EXPECT_NEAR(ResidualDelay({{1.0, 245.0}, {241.0}}, {{166.5}, {1.0, 169.3}}, 2 * std::numbers::pi * 3.5),
              1.80e-3, 0.005e-3);
}

// The phases are unwrapped: a fourth-order lag at w = 10/s (phase -4 atan 10, beyond -pi).
TEST(ResidualDelay, UnwrappedForHighOrderPlantsAndRejectsBadFrequencies) {
  const TransferFunction lag4{{1.0}, {1.0, 4.0, 6.0, 4.0, 1.0}};  // 1/(s + 1)^4
  const TransferFunction unit{{1.0}, {1.0}};
  EXPECT_NEAR(ResidualDelay(unit, lag4, 10.0), 4.0 * std::atan(10.0) / 10.0, 1e-12);
  EXPECT_THROW(ResidualDelay(unit, lag4, 0.0), ConfigError);
  EXPECT_THROW(ResidualDelay(unit, lag4, std::nan("")), ConfigError);
}

}  // namespace phase_delay_test
}  // namespace rths::analysis
