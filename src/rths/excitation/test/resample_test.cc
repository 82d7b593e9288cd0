#include "rths/excitation/resample.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "rths/core/units.h"
#include "rths/excitation/record_reader.h"
#include "rths/excitation/synthetic.h"
#include "rths/excitation/test/test_util.h"

namespace rths::excitation {
namespace resample_test {

using test::CommittedRecord;
using test::ExpectConfigError;
using test::TempDir;
using test::WriteFile;

// Fixed non-uniform knots on [0, 3]: spacing varies by a factor of ~4.
std::vector<double> NonUniformKnots(int n) {
  std::vector<double> x(n);
  Xoshiro256StarStar rng(7);
  double t = 0.0;
  for (int i = 0; i < n; ++i) {
    x[i] = t;
    t += 0.05 + 0.15 * rng.NextUniformOpenClosed();
  }
  return x;
}

double Cubic(double t) { return 0.3 - 1.1 * t + 0.7 * t * t - 0.25 * t * t * t; }

TEST(CubicSpline, NotAKnotReproducesACubicPolynomial) {
  for (int n : {4, 5, 9, 40}) {
    SCOPED_TRACE(n);
    const std::vector<double> x = NonUniformKnots(n);
    std::vector<double> y(n);
    for (int i = 0; i < n; ++i) y[i] = Cubic(x[i]);
    const CubicSpline s(x, y, SplineBoundary::kNotAKnot);
    double worst = 0.0;
    for (int k = 0; k <= 1000; ++k) {
      const double t = x.front() + (x.back() - x.front()) * k / 1000.0;
      worst = std::max(worst, std::abs(s(t) - Cubic(t)));
    }
    EXPECT_LT(worst, 1e-12);
    // y'' = 1.4 - 1.5 t at the knots.
    for (int i = 0; i < n; ++i) EXPECT_NEAR(s.moments()[i], 1.4 - 1.5 * x[i], 1e-10);
  }
}

TEST(CubicSpline, ThreeAndTwoPointSpecialCases) {
  // Not-a-knot through 3 points is the parabola; through 2 the line.
  const std::vector<double> x{0.0, 0.3, 1.0};
  std::vector<double> y;
  for (double t : x) y.push_back(2.0 - t + 3.0 * t * t);
  const CubicSpline p(x, y, SplineBoundary::kNotAKnot);
  for (double t : {0.1, 0.5, 0.9}) EXPECT_NEAR(p(t), 2.0 - t + 3.0 * t * t, 1e-13);
  const CubicSpline line({1.0, 2.0}, {3.0, 5.0}, SplineBoundary::kNatural);
  EXPECT_DOUBLE_EQ(line(1.25), 3.5);
}

// A C2 piecewise cubic with knots at the data points and zero curvature at both ends is itself
// the natural spline through its knot values, so the natural spline must reproduce it:
//   p(t) = c0 + c1 t + c2 t^2 + c3 t^3 + sum_j e_j (t - x_j)_+^3,  p''(x_0) = p''(x_{n-1}) = 0.
TEST(CubicSpline, NaturalReproducesAPiecewiseCubicWithZeroEndCurvature) {
  const std::vector<double> x = NonUniformKnots(25);
  const std::size_t n = x.size();
  std::vector<double> e(n, 0.0);
  for (std::size_t j = 1; j + 1 < n; ++j) e[j] = std::sin(1.7 * static_cast<double>(j));
  const double c3 = 0.4;
  const double c2 = -3.0 * c3 * x[0];  // p''(x_0) = 2 c2 + 6 c3 x_0 = 0
  // p''(x_end) = 2 c2 + 6 c3 x_end + 6 sum e_j (x_end - x_j) = 0 -> solve for e[n-2].
  double rest = 2.0 * c2 + 6.0 * c3 * x[n - 1];
  for (std::size_t j = 1; j + 2 < n; ++j) rest += 6.0 * e[j] * (x[n - 1] - x[j]);
  e[n - 2] = -rest / (6.0 * (x[n - 1] - x[n - 2]));
  auto p = [&](double t) {
    double v = 0.5 - 0.2 * t + c2 * t * t + c3 * t * t * t;
    for (std::size_t j = 1; j + 1 < n; ++j) {
      if (t > x[j]) v += e[j] * std::pow(t - x[j], 3);
    }
    return v;
  };
  std::vector<double> y(n);
  for (std::size_t i = 0; i < n; ++i) y[i] = p(x[i]);
  const CubicSpline s(x, y, SplineBoundary::kNatural);
  EXPECT_NEAR(s.moments().front(), 0.0, 1e-15);
  EXPECT_NEAR(s.moments().back(), 0.0, 1e-15);
  double worst = 0.0;
  for (int k = 0; k <= 2000; ++k) {
    const double t = x.front() + (x.back() - x.front()) * k / 2000.0;
    worst = std::max(worst, std::abs(s(t) - p(t)));
  }
  EXPECT_LT(worst, 1e-11);
  // The same data through ResampleUniform on a fine grid.
  const std::vector<double> r =
      ResampleUniform(x, y, 1e-3, x.back(), ResampleMethod::kCubicNatural);
  worst = 0.0;
  for (std::size_t k = 0; k < r.size(); ++k) {
    const double t = static_cast<double>(k) * 1e-3;
    if (t <= x.back()) worst = std::max(worst, std::abs(r[k] - p(t)));
  }
  EXPECT_LT(worst, 1e-11);
}

// Max error of resampling f(t) = sin(3t) + 0.5 cos(7t) on [0, 3] from n + 1 uniform knots, over
// t in [lo, hi], evaluated on a 1e-3 s grid (never on the knots only).
double ResampleError(int n, ResampleMethod method, double lo, double hi) {
  auto f = [](double t) { return std::sin(3.0 * t) + 0.5 * std::cos(7.0 * t); };
  std::vector<double> x(n + 1), y(n + 1);
  for (int i = 0; i <= n; ++i) {
    x[i] = 3.0 * i / n;
    y[i] = f(x[i]);
  }
  const double dt = 1.0 / 1024.0;
  const std::vector<double> r = ResampleUniform(x, y, dt, 3.0, method);
  double worst = 0.0;
  for (std::size_t k = 0; k < r.size(); ++k) {
    const double t = static_cast<double>(k) * dt;
    if (t >= lo && t <= hi) worst = std::max(worst, std::abs(r[k] - f(t)));
  }
  return worst;
}

TEST(ResampleUniform, ConvergenceOrders) {
  struct Case {
    ResampleMethod method;
    double lo, hi, order;
  };
  for (const Case& c : {Case{ResampleMethod::kCubic, 0.0, 3.0, 4.0},
                        Case{ResampleMethod::kCubicNatural, 0.75, 2.25, 4.0},
                        Case{ResampleMethod::kLinear, 0.0, 3.0, 2.0}}) {
    SCOPED_TRACE(ToString(c.method));
    const double e1 = ResampleError(60, c.method, c.lo, c.hi);
    const double e2 = ResampleError(120, c.method, c.lo, c.hi);
    const double e3 = ResampleError(240, c.method, c.lo, c.hi);
    const double p1 = std::log2(e1 / e2);
    const double p2 = std::log2(e2 / e3);
    RecordProperty(std::string(ToString(c.method)) + "_order", fmt::format("{:.3f}", p2));
    EXPECT_NEAR(p1, c.order, 0.25) << e1 << " " << e2;
    EXPECT_NEAR(p2, c.order, 0.15) << e2 << " " << e3;
  }
  // The natural end condition costs accuracy at the ends: O(h^2) there.
  const double n1 = ResampleError(120, ResampleMethod::kCubicNatural, 0.0, 3.0);
  const double n2 = ResampleError(240, ResampleMethod::kCubicNatural, 0.0, 3.0);
  EXPECT_NEAR(std::log2(n1 / n2), 2.0, 0.3);
}

TEST(ResampleUniform, ZeroOutsideTheRecordAndExactAtKnots) {
  const std::vector<double> x{0.5, 1.0, 1.5, 2.0, 2.5};
  const std::vector<double> y{1.0, -2.0, 3.0, 0.5, 4.0};
  for (ResampleMethod m :
       {ResampleMethod::kCubic, ResampleMethod::kCubicNatural, ResampleMethod::kLinear}) {
    SCOPED_TRACE(ToString(m));
    const std::vector<double> r = ResampleUniform(x, y, 0.25, 4.0, m);
    ASSERT_EQ(r.size(), 17u);
    EXPECT_EQ(r[0], 0.0);  // t = 0 and 0.25: before the record
    EXPECT_EQ(r[1], 0.0);
    for (int i = 0; i < 5; ++i) EXPECT_NEAR(r[2 + 2 * i], y[i], 1e-14);
    for (int k = 11; k < 17; ++k) EXPECT_EQ(r[k], 0.0);  // t > 2.5: after the record
  }
  // duration 0: the single sample at t = 0.
  EXPECT_EQ(ResampleUniform({0.0, 1.0}, {2.0, 3.0}, 0.1, 0.0).size(), 1u);
}

TEST(ResampleUniform, RecordEndingOnTheGridKeepsItsLastSample) {
  // 2687 * 0.02 is not exactly 53.74 in floating point; the last sample must not be dropped.
  std::vector<double> x(2688), y(2688, 1.0);
  for (int i = 0; i < 2688; ++i) x[i] = i * 0.02;
  x.back() = 53.74;
  const std::vector<double> r = ResampleUniform(x, y, 0.02, 53.74, ResampleMethod::kLinear);
  ASSERT_EQ(r.size(), 2688u);
  EXPECT_DOUBLE_EQ(r.back(), 1.0);
}

// Runs the scipy reference script; fails the test (not skip) if python/scipy is unavailable.
std::vector<std::array<double, 4>> Scipy(const std::string& input, double dt_out, double duration) {
  static int calls = 0;
  const std::string out = (TempDir() / fmt::format("scipy_{}.txt", ++calls)).string();
  const std::string cmd = fmt::format("{} {}/scipy_reference.py {} {:.17g} {:.17g} {}", RTHS_PYTHON,
                                      RTHS_EXCITATION_TEST_DIR, input, dt_out, duration, out);
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << "the scipy reference failed (needs " << RTHS_PYTHON
                   << " with numpy and scipy): " << cmd;
  std::vector<std::array<double, 4>> rows;
  std::ifstream in(out);
  std::array<double, 4> row{};
  while (in >> row[0] >> row[1] >> row[2] >> row[3]) rows.push_back(row);
  return rows;
}

TEST(ResampleUniform, MatchesScipyOnNonUniformKnots) {
  const std::vector<double> x = NonUniformKnots(60);
  std::vector<double> y(x.size());
  Xoshiro256StarStar rng(11);
  std::string text = "# random data on non-uniform knots\n";
  for (std::size_t i = 0; i < x.size(); ++i) {
    y[i] = 2.0 * rng.NextUniformOpenClosed() - 1.0;
    text += fmt::format("{:.17g} {:.17g}\n", x[i], y[i]);
  }
  const std::string input = WriteFile("knots.txt", text);
  const double dt = 1.0 / 1024.0;
  const double duration = x.back() + 0.5;  // runs past the end: zeros
  const auto ref = Scipy(input, dt, duration);
  const auto cubic = ResampleUniform(x, y, dt, duration, ResampleMethod::kCubic);
  const auto natural = ResampleUniform(x, y, dt, duration, ResampleMethod::kCubicNatural);
  const auto linear = ResampleUniform(x, y, dt, duration, ResampleMethod::kLinear);
  ASSERT_EQ(ref.size(), cubic.size());
  double e_cubic = 0.0, e_natural = 0.0, e_linear = 0.0, diff_bc = 0.0;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    e_cubic = std::max(e_cubic, std::abs(cubic[k] - ref[k][1]));
    e_natural = std::max(e_natural, std::abs(natural[k] - ref[k][2]));
    e_linear = std::max(e_linear, std::abs(linear[k] - ref[k][3]));
    diff_bc = std::max(diff_bc, std::abs(cubic[k] - natural[k]));
  }
  EXPECT_LT(e_cubic, 1e-12);
  EXPECT_LT(e_natural, 1e-12);
  EXPECT_LT(e_linear, 1e-14);
  EXPECT_GT(diff_bc, 1e-3);  // the comparison can tell the two end conditions apart
}

// The benchmark input: El Centro (dt 0.02 s, in g) to 1/1024 s over 53.74 s.
TEST(ResampleUniform, ElCentroTo1024HzMatchesScipyNotAKnot) {
  const std::string path = CommittedRecord("elcentro_ns_1940.txt");
  ASSERT_TRUE(std::filesystem::is_regular_file(path));
  RecordSpec spec;
  spec.path = path;
  spec.units = AccelUnits::kMetersPerSecond2;  // keep the file's numbers (g) for comparison
  const GroundMotion m = ReadGroundMotion(spec);
  const double dt = 1.0 / 1024.0;
  const auto ref = Scipy(path, dt, 53.74);
  const auto cubic = ResampleUniform(m.times, m.accel, dt, 53.74, ResampleMethod::kCubic);
  const auto natural = ResampleUniform(m.times, m.accel, dt, 53.74, ResampleMethod::kCubicNatural);
  ASSERT_EQ(cubic.size(), 55031u);
  ASSERT_EQ(ref.size(), cubic.size());
  double e_cubic = 0.0, e_natural = 0.0, bc_max = 0.0, bc_inner = 0.0;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    const double t = static_cast<double>(k) * dt;
    e_cubic = std::max(e_cubic, std::abs(cubic[k] - ref[k][1]));
    e_natural = std::max(e_natural, std::abs(natural[k] - ref[k][2]));
    const double d = std::abs(cubic[k] - natural[k]);
    bc_max = std::max(bc_max, d);
    if (t >= 0.12 && t <= 53.74 - 0.06) bc_inner = std::max(bc_inner, d);
  }
  RecordProperty("max_abs_diff_vs_scipy_not_a_knot_g", fmt::format("{:.3g}", e_cubic));
  RecordProperty("max_abs_diff_not_a_knot_vs_natural_g", fmt::format("{:.3g}", bc_max));
  EXPECT_LT(e_cubic, 1e-13);
  EXPECT_LT(e_natural, 1e-13);
  // The documented size of the end-condition effect (resample.h).
  EXPECT_LT(bc_max, 1.2e-3);
  EXPECT_GT(bc_max, 0.9e-3);
  EXPECT_LT(bc_inner, 1e-6);
  // Past the end (55030/1024 = 53.7402 s > 53.74 s) the ground is at rest.
  EXPECT_EQ(cubic.back(), 0.0);
}

TEST(ResampleGroundMotion, RecomputesPgaOnTheNewGrid) {
  GroundMotion m;
  m.times = {0.0, 0.1, 0.2, 0.3};
  m.accel = {0.0, 1.0, -2.0, 0.0};
  const GroundMotion r = ResampleGroundMotion(m, 0.05, ResampleMethod::kLinear, 0.5);
  ASSERT_EQ(r.size(), 11u);
  EXPECT_DOUBLE_EQ(r.dt, 0.05);
  EXPECT_DOUBLE_EQ(r.accel[3], -0.5);  // halfway between 1 and -2
  EXPECT_DOUBLE_EQ(r.pga, 2.0);
  EXPECT_DOUBLE_EQ(r.pga_time, 0.2);
  EXPECT_EQ(r.accel[10], 0.0);
}

TEST(ResampleErrors, BadInputs) {
  ExpectConfigError([] { ResampleUniform({0.0, 1.0}, {1.0}, 0.1, 1.0); }, {"differ in length"});
  ExpectConfigError([] { ResampleUniform({0.0}, {1.0}, 0.1, 1.0); }, {"at least 2 points"});
  ExpectConfigError(
      [] {
        ResampleUniform({0.0, 1.0, 1.0}, {1.0, 2.0, 3.0}, 0.1, 1.0);
      },
      {"t[2] = 1 after t[1] = 1", "strictly increasing"});
  ExpectConfigError([] { ResampleUniform({0.0, 1.0}, {1.0, NAN}, 0.1, 1.0); }, {"non-finite"});
  ExpectConfigError(
      [] {
        ResampleUniform({0.0, 1.0}, {1.0, 2.0}, 0.0, 1.0);
      },
      {"'dt_out' = 0", "positive"});
  ExpectConfigError(
      [] {
        ResampleUniform({0.0, 1.0}, {1.0, 2.0}, 0.1, -1.0);
      },
      {"'duration' = -1"});
  EXPECT_EQ(ParseResampleMethod("cubic"), ResampleMethod::kCubic);
  EXPECT_EQ(ParseResampleMethod("cubic_natural"), ResampleMethod::kCubicNatural);
  EXPECT_EQ(ParseResampleMethod("linear"), ResampleMethod::kLinear);
  ExpectConfigError([] { ParseResampleMethod("spline", "s.toml"); },
                    {"s.toml", "'resample' = \"spline\"", "cubic", "cubic_natural", "linear"});
}

}  // namespace resample_test
}  // namespace rths::excitation
