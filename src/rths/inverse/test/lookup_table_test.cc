#include "rths/inverse/lookup_table.h"

#include <gtest/gtest.h>

#include <cmath>

#include "rths/core/error.h"
#include "rths/core/testing/limit_malloc.h"
#include "rths/dampers/hyperbolic_tangent.h"
#include "rths/dampers/bmm_damper.h"
#include "rths/scenario/damper_params.h"
#include "rths/core/random.h"

namespace rths::inverse {
namespace lookup_table_test {

// F = a + b v + (c + d v) I: bilinear in (v, I), monotone in I with the sign of v when c = 0.
double Bilinear(double v, double i) { return 30.0 * v + (900.0 * v + 4000.0 * v) * i + 15000.0 * v; }

ForceTable BilinearTable() {
  ForceTable t;
  t.velocity = {-0.12, -0.05, -0.01, 0.01, 0.03, 0.12};  // non-uniform
  t.current = {0.0, 0.15, 0.4, 0.7, 1.0};
  t.force.resize(6, 5);
  for (int j = 0; j < 6; ++j)
    for (int k = 0; k < 5; ++k) t.force(j, k) = Bilinear(t.velocity[j], t.current[k]);
  return t;
}

TEST(LookupTable, InterpolationIsExactOnBilinearData) {
  // Any bilinear function is reproduced exactly by the bilinear interpolant on any grid.
  auto t = BilinearTable();
  auto f = [](double v, double i) { return 12.0 - 3.0 * v + 7.0 * i + 50.0 * v * i; };
  for (int j = 0; j < 6; ++j)
    for (int k = 0; k < 5; ++k) t.force(j, k) = f(t.velocity[j], t.current[k]);
  Xoshiro256StarStar rng(3);
  for (int n = 0; n < 200; ++n) {
    const double v = -0.12 + 0.24 * rng.NextUniformOpenClosed(), i = rng.NextUniformOpenClosed();
    EXPECT_NEAR(t.Interpolate(v, i), f(v, i), 1e-12 * (1 + std::abs(f(v, i))));
  }
  // Clamped outside the grid (no extrapolation).
  EXPECT_DOUBLE_EQ(t.Interpolate(0.5, 2.0), f(0.12, 1.0));
}

TEST(LookupTable, InversionIsExactOnBilinearDataAndAllocatesNothing) {
  LookupTableInverse inv(BilinearTable());
  Xoshiro256StarStar rng(5);
  for (int n = 0; n < 500; ++n) {
    double v = -0.12 + 0.24 * rng.NextUniformOpenClosed();
    if (std::abs(v) < 0.01) continue;  // between -0.01 and 0.01 the rows are mixed (see header)
    const double i = rng.NextUniformOpenClosed();
    const double fd = Bilinear(v, i);
    testing::AllocationCounter c;
    const double got = inv.Current(fd, 0.0, 0.0, v);
    EXPECT_EQ(c.count(), 0u);
    EXPECT_NEAR(got, i, 1e-10) << "v " << v;
  }
  // Between v = -0.01 and 0.01 the bilinear data are still linear in I at fixed v (F = v (...)),
  // so the inverse is exact there too except at v = 0 where every current gives 0.
  EXPECT_NEAR(inv.Current(Bilinear(0.004, 0.3), 0, 0, 0.004), 0.3, 1e-10);
}

TEST(LookupTable, SaturatesOutsideTheForceRange) {
  LookupTableInverse inv(BilinearTable());
  const double v = 0.05;
  EXPECT_EQ(inv.Current(1e6, 0, 0, v), 1.0);          // more than the damper gives: I_max
  EXPECT_EQ(inv.Current(Bilinear(v, 0) * 0.5, 0, 0, v), 0.0);  // less than at 0 A: I_min
  EXPECT_EQ(inv.Current(-500.0, 0, 0, v), 0.0);       // wrong sign for this velocity: I_min
  EXPECT_EQ(inv.Current(-1e6, 0, 0, -v), 1.0);
  EXPECT_EQ(inv.Current(std::nan(""), 0, 0, v), 0.0);
}

TEST(LookupTable, RejectsBadTables) {
  auto t = BilinearTable();
  t.force(4, 2) = t.force(4, 1) - 1.0;  // v = 0.03 > 0 row decreasing somewhere
  try {
    t.Validate("table.json");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("table.json: key 'force_N[4]'"), std::string::npos) << e.what();
  }
  t = BilinearTable();
  t.current = {0.0, 0.5, 0.4, 0.7, 1.0};
  EXPECT_THROW(t.Validate(), ConfigError);
  t = BilinearTable();
  t.force.resize(5, 5);
  EXPECT_THROW(t.Validate(), ConfigError);
}

// The characterization recovers the closed-form steady force of the hyperbolic-tangent model,
// F = k2 y + c2 β + f0 tanh(β/v0), β = k1 v/(k1 + k2) (hyperbolic_tangent.h), which the table code
// does not know: with k2 = 0 the steady force is exactly c2 β + f0 tanh(β/v0).
TEST(LookupTable, CharacterizationMatchesTheSteadyForceOfTheTanhModel) {
  dampers::MrTanhParams p;
  p.k1 = dampers::ConstantPolynomial(1e7);
  p.c1 = dampers::ConstantPolynomial(1e4);
  p.k2 = dampers::ConstantPolynomial(1e-6);
  p.c2 = {{1500, 2500, 0, 0, 0}, dampers::Monotonicity::kNonDecreasing};
  p.m = dampers::ConstantPolynomial(0.2);
  p.f0 = {{50, 1050, 0, 0, 0}, dampers::Monotonicity::kNonDecreasing};
  p.v0 = dampers::ConstantPolynomial(0.002);
  p.driver.i_max = 1.0;
  p.driver.supply_voltage = 24;
  p.driver.resistance = 5;
  p.driver.inductance = 0.05;
  p.driver.kp = 50;
  p.driver.ki = 5000;
  p.driver.field_time_constant = 0.01;
  dampers::HyperbolicTangentDamper d(p);
  ForceTableSpec spec;
  spec.speeds = {0.005, 0.05};
  spec.currents = {0.0, 0.4, 1.0};
  auto t = CharacterizeForceTable(d, spec);
  for (std::size_t j = 0; j < t.velocity.size(); ++j) {
    for (std::size_t k = 0; k < t.current.size(); ++k) {
      const auto c = p.CoefficientsAt(t.current[k]);
      const double v = t.velocity[j], beta = c.k1 * v / (c.k1 + c.k2);
      const double expect = c.c2 * beta + c.f0 * std::tanh(beta / c.v0);
      EXPECT_NEAR(t.force(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(k)), expect, 2e-3 * std::abs(expect))
          << v << " m/s " << t.current[k] << " A";
    }
  }
}

}  // namespace lookup_table_test
}  // namespace rths::inverse

namespace rths::inverse {
namespace lookup_table_test {

// The Fig. 9-calibrated BMM (data/dampers/bmm_seed003_fig9.toml) at 5 mm/s: at 1 Hz the stroke
// (1.25 mm) is taken by the Maxwell spring before the gap yields at high current, so the "steady"
// force depends on the stroke and the table is not monotone in current; at a 10 mm stroke
// (min_amplitude_m) the gap yields and the force is the steady yield force, rising with current.
TEST(LookupTable, MinimumAmplitudeKeepsAStrongDamperYielding) {
  const auto p = scenario::ReadBmmParams(std::string(RTHS_SOURCE_DIR) + "/data/dampers/bmm_seed003_fig9.toml");
  dampers::BmmDamper d(p);
  ForceTableSpec spec;
  spec.speeds = {0.005, 0.05};
  spec.currents = {0.0, 0.5, 0.8, 1.0};
  EXPECT_THROW(CharacterizeForceTable(d, spec), ConfigError);
  spec.min_amplitude_m = 0.01;
  EXPECT_DOUBLE_EQ(spec.FrequencyFor(0.005), 0.125);
  EXPECT_DOUBLE_EQ(spec.FrequencyFor(0.12), 1.0);
  const ForceTable t = CharacterizeForceTable(d, spec);
  // Positive-velocity row: F_f tanh(c v) + F_c + yield force, rising with current.
  for (Eigen::Index k = 1; k < 4; ++k) EXPECT_GT(t.force(2, k), t.force(2, k - 1) + 50.0) << k;  // row 2: +0.005 m/s
  spec.min_amplitude_m = -1;
  EXPECT_THROW(spec.Validate(), ConfigError);
}

}  // namespace lookup_table_test
}  // namespace rths::inverse
