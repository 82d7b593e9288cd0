#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "rths/analysis/phase_delay.h"
#include "rths/compensation/first_order_inverse.h"
#include "rths/core/error.h"
#include "rths/core/testing/limit_malloc.h"

namespace rths::compensation {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDt = 1e-3;
const identification::FirstOrderModel kEq17{166.5, 169.3};  // seed 000 Eq. (17)

Motion Sine(double t, double amp, double w) {
  return {amp * std::sin(w * t), amp * w * std::cos(w * t), -amp * w * w * std::sin(w * t)};
}

// Projection of a sampled sequence y_k (at t_k = k dt, k in [k0, k0 + n)) on e^{i w t}:
// returns Y with y ~ Re(Y e^{i w t}) = Re(Y) cos - Im(Y) sin.
std::complex<double> Phasor(const std::vector<double>& y, int k0, int n, double w) {
  double ss = 0, sc = 0, cc = 0, ys = 0, yc = 0;
  for (int k = k0; k < k0 + n; ++k) {
    const double s = std::sin(w * k * kDt), c = std::cos(w * k * kDt);
    ss += s * s;
    sc += s * c;
    cc += c * c;
    ys += y[k] * s;
    yc += y[k] * c;
  }
  const double det = ss * cc - sc * sc;
  const double bs = (ys * cc - yc * sc) / det, bc = (yc * ss - ys * sc) / det;
  return {bc, -bs};
}

TEST(FirstOrderInverse, CommandIsTheExactInverse) {
  FirstOrderInverse inv(kEq17);
  EXPECT_EQ(inv.name(), "first_order_inverse");
  const Motion t{0.004, 0.2, -3.0};
  EXPECT_DOUBLE_EQ(inv.Command(t, 1.0, 2.0), (0.2 + 169.3 * 0.004) / 166.5);
}

// Plant: the exact ZOH discretization of g/(s + p) (the command held over each step). The
// compensated loop's steady response to z = A sin(w t) is then, in closed form (target and
// command sampled at t_k+1, x_k+1 = a x_k + b u_k):
//   X/Z = b (i w + p) / (g (1 - a e^{-i w T})),   a = e^{-pT}, b = (g/p)(1 - a),
// which tends to 1 as T -> 0; |X/Z - 1| is the hold's error, ~ w T / 2.
TEST(FirstOrderInverse, TracksSineWithTheHoldErrorOnly) {
  FirstOrderInverse inv(kEq17);
  const double g = kEq17.gain, p = kEq17.pole;
  const double a = std::exp(-p * kDt), b = g / p * (1 - a);
  const double w = 2 * kPi * 3.5, amp = 5e-3;
  const int n = 4000;
  std::vector<double> x(n + 1, 0.0), xu(n + 1, 0.0);
  for (int k = 0; k < n; ++k) {
    const Motion target = Sine((k + 1) * kDt, amp, w);
    x[k + 1] = a * x[k] + b * inv.Command(target, x[k], 0.0);
    xu[k + 1] = a * xu[k] + b * target.x;  // no compensation
  }
  const std::complex<double> i(0, 1);
  const std::complex<double> h = b * (i * w + p) / (g * (1.0 - a * std::exp(-i * w * kDt)));
  double max_dev = 0, max_err = 0, max_err_u = 0;
  for (int k = 2000; k <= n; ++k) {  // after 2 s: the e^{-pt} transient is gone (e^{-338})
    const double t = k * kDt;
    const double z = amp * std::sin(w * t);
    const double predicted = std::real(h * amp * std::exp(i * (w * t - kPi / 2)));
    max_dev = std::max(max_dev, std::abs(x[k] - predicted));
    max_err = std::max(max_err, std::abs(x[k] - z));
    max_err_u = std::max(max_err_u, std::abs(xu[k] - z));
  }
  EXPECT_LT(max_dev, 1e-12);
  // The hold's error: |X/Z - 1| A = 53.4 um, to first order in T the (w T / 2) A = 55 um of the
  // dt/2 lead (measured 10.686e-3 against w T / 2 = 10.996e-3: the O(p T) = 0.17 next term).
  EXPECT_NEAR(max_err, std::abs(h - 1.0) * amp, 1e-9);
  EXPECT_NEAR(std::abs(h - 1.0), w * kDt / 2, 0.05 * w * kDt / 2);
  // Without compensation the 5.9 ms lag of G_n costs ~ w tau A = 0.65 mm.
  EXPECT_GT(max_err_u, 10 * max_err);
}

TEST(FirstOrderInverse, PhaseLeadEqualsPhaseDelayOfTheInverseTransferFunction) {
  const double w = 2 * kPi * 3.5;
  struct Case {
    identification::FirstOrderModel m;
    double lead_ms;  // seed 000 Sec. 4
  };
  for (const Case& c : {Case{kEq17, 5.87}, Case{{241.0, 245.0}, 4.07}}) {
    FirstOrderInverse inv(c.m);
    // Command and target sequences through a 3.5 Hz sine, 7 whole periods (2000 samples).
    std::vector<double> u(2000), z(2000);
    for (int k = 0; k < 2000; ++k) {
      const Motion t = Sine(k * kDt, 1e-3, w);
      u[k] = inv.Command(t, 0.0, 0.0);
      z[k] = t.x;
    }
    const std::complex<double> ratio = Phasor(u, 0, 2000, w) / Phasor(z, 0, 2000, w);
    const double lead_sim = std::arg(ratio) / w;
    const analysis::TransferFunction tf{{1.0, c.m.pole}, {c.m.gain}};  // (s + p) / g
    const double lead_tf = -analysis::PhaseDelay(tf, w);
    EXPECT_NEAR(lead_sim, lead_tf, 1e-12);
    EXPECT_NEAR(inv.PhaseLead(3.5), lead_tf, 1e-15);
    EXPECT_NEAR(std::abs(ratio), std::abs(std::complex<double>(c.m.pole, w)) / c.m.gain, 1e-9);
    EXPECT_NEAR(lead_tf * 1e3, c.lead_ms, 0.005);
  }
  // Eq. (20) as the scaled nominal model: lambda = 245 / 169.3 keeps the DC gain.
  const auto reduced = kEq17.Scaled(245.0 / 169.3);
  EXPECT_NEAR(reduced.gain, 241.0, 0.1);
}

TEST(FirstOrderInverse, RejectsBadModelsAndAllocatesNothing) {
  EXPECT_THROW(FirstOrderInverse({0.0, 169.3}), ConfigError);
  EXPECT_THROW(FirstOrderInverse({166.5, -1.0}), ConfigError);
  EXPECT_THROW(FirstOrderInverse({std::nan(""), 1.0}), ConfigError);
  FirstOrderInverse inv(kEq17);
  double sum = 0;
  rths::testing::AllocationCounter counter;
  for (int k = 0; k < 1000; ++k) sum += inv.Command(Sine(k * kDt, 1e-3, 20.0), 0.0, 0.0);
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace rths::compensation
