#include "rths/dampers/hyperbolic_tangent.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "rths/core/error.h"
#include "rths/dampers/sdirk2.h"

namespace rths::dampers {
namespace {

constexpr std::string_view kTanhPrefix = "hyperbolic_tangent";

std::string Coefficients(const CurrentPolynomial& p) {
  return fmt::format("[{}, {}, {}, {}, {}]", p.a[0], p.a[1], p.a[2], p.a[3], p.a[4]);
}

}  // namespace


void CurrentPolynomial::Validate(std::string_view file, std::string_view key, double i_max) const {
  for (double c : a) {
    if (!std::isfinite(c)) {
      throw ConfigError::At(file, key, Coefficients(*this), "coefficients must be finite",
                            "finite a0..a4 (SI)");
    }
  }
  const bool up = monotonicity == Monotonicity::kNonDecreasing;
  const double sign = up ? 1.0 : -1.0;
  // The extreme slope on [0, i_max] is at an end or at a root of p''(i) = 2a2 + 6a3 i + 12a4 i^2.
  double candidates[4] = {0.0, i_max, -1.0, -1.0};
  const double qa = 12.0 * a[4], qb = 6.0 * a[3], qc = 2.0 * a[2];
  if (qa != 0.0) {
    const double disc = qb * qb - 4.0 * qa * qc;
    if (disc >= 0.0) {
      const double sq = std::sqrt(disc);
      const double q = -0.5 * (qb + std::copysign(sq, qb));
      candidates[2] = q / qa;
      if (q != 0.0) candidates[3] = qc / q;
    }
  } else if (qb != 0.0) {
    candidates[2] = -qc / qb;
  }
  const double scale = std::abs(a[1]) + 2.0 * std::abs(a[2]) * i_max +
                       3.0 * std::abs(a[3]) * i_max * i_max +
                       4.0 * std::abs(a[4]) * i_max * i_max * i_max;
  for (double i : candidates) {
    if (!(i >= 0.0 && i <= i_max)) continue;
    const double slope = Derivative(i);
    if (sign * slope < -1e-12 * scale) {
      throw ConfigError::At(
          file, key, Coefficients(*this),
          fmt::format("declared {} but its slope is {:.4g} per A at |i_f| = {:.4g} A",
                      up ? "non-decreasing" : "non-increasing", slope, i),
          fmt::format("a 4th-order polynomial in |i_f| that is positive and {} on [0, {}] A",
                      up ? "non-decreasing" : "non-increasing", i_max));
    }
  }
  // Monotone, so the minimum is at an end.
  for (double i : {0.0, i_max}) {
    const double value = Evaluate(i);
    if (!(value > 0.0)) {
      throw ConfigError::At(
          file, key, Coefficients(*this),
          fmt::format("not positive: p({:.4g} A) = {:.4g}", i, value),
          fmt::format("a 4th-order polynomial in |i_f| that is positive on [0, {}] A", i_max));
    }
  }
}

void MrTanhParams::Validate(std::string_view file) const {
  driver.Validate(file, fmt::format("{}.driver", kTanhPrefix));
  const double i_max = driver.i_max;
  const std::pair<const char*, const CurrentPolynomial*> polys[] = {
      {"k1", &k1}, {"c1", &c1}, {"k2", &k2}, {"c2", &c2}, {"m", &m}, {"f0", &f0}, {"v0", &v0}};
  for (const auto& [name, p] : polys) {
    p->Validate(file, fmt::format("{}.{}", kTanhPrefix, name), i_max);
  }
  if (substeps < 1 || substeps > 1024) {
    throw ConfigError::At(file, fmt::format("{}.substeps", kTanhPrefix),
                          fmt::format("{}", substeps), "out of range", "integer 1..1024");
  }
  if (newton_max_iterations < 2 || newton_max_iterations > 200) {
    throw ConfigError::At(file, fmt::format("{}.newton_max_iterations", kTanhPrefix),
                          fmt::format("{}", newton_max_iterations), "out of range",
                          "integer 2..200");
  }
  if (!(newton_tolerance > 0.0 && newton_tolerance <= 1e-3)) {
    throw ConfigError::At(file, fmt::format("{}.newton_tolerance", kTanhPrefix),
                          fmt::format("{}", newton_tolerance), "out of range", "(0, 1e-3]");
  }
}

// lo + (hi - lo) * g(i / i_max) with g(s) = 1 - (1 - s)^4 = 4s - 6s^2 + 4s^3 - s^4: rises
// steeply at low current and flattens at i_max (g'(1) = 0), like the MR yield stress that
// saturates with the field. Monotone on [0, i_max] for hi >= lo.
CurrentPolynomial SaturatingPolynomial(double lo, double hi, double i_max) {
  const double d = hi - lo;
  CurrentPolynomial p;
  p.a = {lo, 4.0 * d / i_max, -6.0 * d / (i_max * i_max), 4.0 * d / (i_max * i_max * i_max),
         -d / (i_max * i_max * i_max * i_max)};
  p.monotonicity = d >= 0.0 ? Monotonicity::kNonDecreasing : Monotonicity::kNonIncreasing;
  return p;
}

CurrentPolynomial ConstantPolynomial(double value) {
  CurrentPolynomial p;
  p.a = {value, 0.0, 0.0, 0.0, 0.0};
  return p;
}


TanhCoefficients MrTanhParams::CoefficientsAt(double i_f) const noexcept {
  const double i = std::abs(i_f);
  return {k1.Evaluate(i), c1.Evaluate(i), k2.Evaluate(i), c2.Evaluate(i),
          m.Evaluate(i),  f0.Evaluate(i), v0.Evaluate(i)};
}

// Engineering estimate for the Lord 200 kN MR damper (seed 002). Current-dependent parameters
// use the saturating shape lo + (hi - lo) g(|i_f|/7.5 A), g(s) = 1 - (1-s)^4, so g(2.5/7.5) =
// 0.8025 (the 2.5 A nominal level sits on the knee, 7.5 A over-driving still adds a little).
//  - f0 (yield force): 14 kN at 0 A, 150 kN at 2.5 A (hi = 183.5 kN at 7.5 A).
//  - c2 (post-yield damping): 100 kN s/m at 0 A (passive-off: 14 + 100*0.15 ~ 30 kN at
//    0.15 m/s), 360 kN s/m at 2.5 A, so F(2.5 A, 50 mm/s) ~ 150 + 18 = 168 kN (seed 002 Fig. 7
//    text) and F(2.5 A, 0.2 m/s) ~ 222 kN ("forces of about 225 kN").
//  - k1 (pre-yield stiffness): 40 -> 120 kN/mm: the pre-yield deflection at 168 kN is ~2 mm,
//    small against the +-292 mm stroke and the benchmark's ~20-30 mm damper strokes.
//  - c1 (pre-yield damping): 0.5 -> 2 MN s/m (c1/k1 ~ 12-17 ms: rounded force reversals).
//  - k2 (accumulator gas spring): 50 kN/m constant (15 kN at the full 292 mm stroke).
//  - m (fluid + piston inertia): 100 kg constant.
//  - v0 (tanh velocity scale): 4 -> 6 mm/s (the force is ~fully developed above ~15 mm/s).
MrTanhParams Mr200kNInitialGuess() {
  MrTanhParams p;
  const double i_max = p.driver.i_max;
  const double g25 = 1.0 - std::pow(1.0 - 2.5 / i_max, 4);
  const auto through = [&](double at0, double at25) {
    return SaturatingPolynomial(at0, at0 + (at25 - at0) / g25, i_max);
  };
  p.f0 = through(14e3, 150e3);
  p.c2 = through(1.0e5, 3.6e5);
  p.k1 = through(4.0e7, 1.2e8);
  p.c1 = through(5.0e5, 2.0e6);
  p.k2 = ConstantPolynomial(5.0e4);
  p.m = ConstantPolynomial(100.0);
  p.v0 = through(4e-3, 6e-3);
  return p;
}

HyperbolicTangentDamper::HyperbolicTangentDamper(const MrTanhParams& params)
    : params_((params.Validate(), params)), driver_(params_.driver), saved_driver_(params_.driver) {
  Reset();
}

void HyperbolicTangentDamper::Reset() {
  driver_.Reset();
  y_ = 0.0;
  w_ = 0.0;
  force_ = 0.0;
  healthy_ = true;
  newton_failures_ = 0;
}

void HyperbolicTangentDamper::SolveStage(double a, double by, double bw, double x, double xd,
                                         const TanhCoefficients& c, double* y,
                                         double* w_out) noexcept {
  // With y = by + a w, the w-row times m reads phi(w) = 0 with
  //   phi(w) = D w - R0 + a f0 tanh(w / v0),
  //   D  = m + a (c1 + c2) + a^2 (k1 + k2),   R0 = m bw + a [k1 (x - by) + c1 xd - k2 by],
  // strictly increasing, and its root lies in [(R0 - a f0)/D, (R0 + a f0)/D].
  const double d = c.m + a * (c.c1 + c.c2) + a * a * (c.k1 + c.k2);
  const double r0 = c.m * bw + a * (c.k1 * (x - by) + c.c1 * xd - c.k2 * by);
  const double af0 = a * c.f0;
  double lo = (r0 - af0) / d;
  double hi = (r0 + af0) / d;
  const auto phi = [&](double w) { return d * w - r0 + af0 * std::tanh(w / c.v0); };
  // Start from the better of "stuck" (tanh linearized at 0) and "sliding" (tanh = +-1).
  double w = r0 / (d + af0 / c.v0);
  const double w_slide = r0 > 0.0 ? lo : hi;
  if (std::abs(phi(w_slide)) < std::abs(phi(w))) w = w_slide;
  bool converged = false;
  for (int it = 0; it < params_.newton_max_iterations; ++it) {
    const double t = std::tanh(w / c.v0);
    const double f = d * w - r0 + af0 * t;
    if (f == 0.0) {
      converged = true;
      break;
    }
    if (f > 0.0) {
      hi = std::min(hi, w);
    } else {
      lo = std::max(lo, w);
    }
    const double df = d + af0 / c.v0 * (1.0 - t * t);
    double wn = w - f / df;
    if (!(wn >= lo && wn <= hi)) wn = 0.5 * (lo + hi);
    const double dw = wn - w;
    w = wn;
    if (std::abs(dw) <= params_.newton_tolerance * (std::abs(w) + c.v0)) {
      converged = true;
      break;
    }
  }
  if (!converged) ++newton_failures_;
  *w_out = w;
  *y = by + a * w;
}

void HyperbolicTangentDamper::Substep(double h, double x0, double xd0, double x1, double xd1,
                                      double i_f0, double i_f1) noexcept {
  const double a = h * kSdirk2Gamma;
  // Stage 1 at t_n + gamma h.
  const TanhCoefficients c1 = params_.CoefficientsAt(i_f0 + kSdirk2Gamma * (i_f1 - i_f0));
  double y1, w1;
  SolveStage(a, y_, w_, x0 + kSdirk2Gamma * (x1 - x0), xd0 + kSdirk2Gamma * (xd1 - xd0), c1, &y1,
             &w1);
  const double k1y = (y1 - y_) / a;
  const double k1w = (w1 - w_) / a;
  // Stage 2 at t_n + h; stiffly accurate: the new state is the stage value.
  const TanhCoefficients c2 = params_.CoefficientsAt(i_f1);
  const double b = h * (1.0 - kSdirk2Gamma);
  double y2, w2;
  SolveStage(a, y_ + b * k1y, w_ + b * k1w, x1, xd1, c2, &y2, &w2);
  y_ = y2;
  w_ = w2;
  force_ = c2.k1 * (x1 - y2) + c2.c1 * (xd1 - w2);
}

void HyperbolicTangentDamper::Advance(double h, const Motion& m0, const Motion& m1,
                                      double command) noexcept {
  if (!healthy_ || !(h > 0.0) || !std::isfinite(h)) return;
  const int n = params_.substeps;
  const double hs = h / n;
  for (int k = 0; k < n; ++k) {
    const double s0 = static_cast<double>(k) / n;
    const double s1 = static_cast<double>(k + 1) / n;
    const double i_f0 = driver_.field_current();
    driver_.Advance(hs, command);
    const double i_f1 = driver_.field_current();
    Substep(hs, m0.x + s0 * (m1.x - m0.x), m0.v + s0 * (m1.v - m0.v), m0.x + s1 * (m1.x - m0.x),
            m0.v + s1 * (m1.v - m0.v), i_f0, i_f1);
  }
  if (!(std::isfinite(y_) && std::isfinite(w_) && std::isfinite(force_))) healthy_ = false;
}

}  // namespace rths::dampers
