#include "rths/dampers/linear_viscous.h"

#include <gtest/gtest.h>

#include <cmath>

#include "rths/core/error.h"

namespace rths::dampers {
namespace linear_viscous_test {

TEST(LinearViscous, DissipatesPiCOmegaXSquaredPerCycle) {
  const double c = 2.0e5, k = 1.0e5, X = 0.01, f = 2.0, w = 2 * M_PI * f;
  LinearViscous d({c, k});
  const int n = 4096;
  const double h = 1.0 / (f * n);
  double work = 0;
  Motion m0{0, X * w};
  d.Advance(h, m0, m0, 0);
  double f_prev = d.force();
  for (int j = 1; j <= n; ++j) {
    Motion m1{X * std::sin(w * j * h), X * w * std::cos(w * j * h)};
    d.Advance(h, m0, m1, 0);
    work += 0.5 * (f_prev + d.force()) * (m1.x - m0.x);  // trapezoid on ∮F dx
    f_prev = d.force();
    m0 = m1;
  }
  EXPECT_NEAR(work, M_PI * c * w * X * X, 1e-5 * M_PI * c * w * X * X);
}

TEST(LinearViscous, RejectsNegativeDamping) {
  EXPECT_THROW(LinearViscous({-1.0, 0.0}), ConfigError);
  EXPECT_THROW(LinearViscous({1.0, NAN}), ConfigError);
}

}  // namespace linear_viscous_test
}  // namespace rths::dampers
