#include "rths/identification/bmm_calibration.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "rths/core/error.h"

namespace rths::identification {

TriangularSteadyForce SimulateTriangularSteadyForce(const dampers::BmmParams& p, const Fig9OperatingPoint& op) {
  if (!(op.amplitude_m > 0) || !(op.velocity_m_s > 0) || !(op.rate_hz >= 10) || op.cycles < 1 ||
      !(op.settle_fraction >= 0 && op.settle_fraction < 0.95))
    throw ConfigError(fmt::format("Fig. 9 operating point: amplitude {} m, velocity {} m/s, rate {} Hz, cycles {}, "
                                  "settle fraction {}: need positive amplitude and velocity, rate >= 10 Hz, "
                                  "cycles >= 1, settle fraction in [0, 0.95)",
                                  op.amplitude_m, op.velocity_m_s, op.rate_hz, op.cycles, op.settle_fraction));
  dampers::BmmDamper d(p);
  d.Reset();
  const double X = op.amplitude_m, f = op.velocity_m_s / (4.0 * X), period = 1.0 / f;
  const auto steps = static_cast<long>(std::llround(op.cycles / f * op.rate_hz));
  const double dt = 1.0 / op.rate_hz, t_end = static_cast<double>(steps) / op.rate_hz;
  // Same motion and sample selection as scenario/characterization.cc (motion = "triangular").
  auto motion = [&](double t) {
    const double ph = t * f - std::floor(t * f), v = 4.0 * X * f;
    if (ph < 0.25) return Motion{4.0 * X * ph, v, 0.0};
    if (ph < 0.75) return Motion{X * (2.0 - 4.0 * ph), -v, 0.0};
    return Motion{X * (4.0 * ph - 4.0), v, 0.0};
  };
  TriangularSteadyForce out;
  double sum = 0, up = 0, down = 0;
  long nu = 0, nd = 0;
  Motion m0 = motion(0.0);
  for (long k = 1; k <= steps; ++k) {
    const double t = static_cast<double>(k) / op.rate_hz;
    const Motion m1 = motion(t);
    d.Advance(dt, m0, m1, op.current_A);
    m0 = m1;
    const double F = d.force();
    if (!d.healthy() || !std::isfinite(F)) {
      out.healthy = false;
      break;
    }
    const double u = (t - 0.25 * period) / (0.5 * period);
    const double start = u < 0 ? 0.0 : 0.25 * period + std::floor(u) * 0.5 * period;
    const double len = std::min(u < 0 ? 0.25 * period : 0.5 * period, t_end - start);
    if (!(t - start >= op.settle_fraction * len && t - start < len * (1 - 1e-9))) continue;
    sum += std::abs(F);
    ++out.samples;
    if (m1.v > 0) {
      up += F;
      ++nu;
    } else {
      down -= F;
      ++nd;
    }
  }
  if (d.newton_failures() > 0) out.healthy = false;
  out.mean_abs_N = out.samples ? sum / static_cast<double>(out.samples) : 0.0;
  out.up_N = nu ? up / static_cast<double>(nu) : 0.0;
  out.down_N = nd ? down / static_cast<double>(nd) : 0.0;
  return out;
}

dampers::BmmParams ScaleYieldStress(const dampers::BmmParams& p, double s) {
  dampers::BmmParams q = p;
  for (double& a : q.yield_stress_cubic) a *= s;
  return q;
}

YieldScaleCalibration CalibrateYieldStressScale(const dampers::BmmParams& base, const Fig9OperatingPoint& op,
                                                const YieldScaleCalibrationOptions& o) {
  if (!(o.initial_scale > 0) || !(o.max_scale > o.initial_scale) || o.max_evaluations < 2 ||
      !(o.force_tolerance_N > 0))
    throw ConfigError(fmt::format("τ1 scale calibration: initial scale {}, max scale {}, max evaluations {}, "
                                  "tolerance {} N: need 0 < initial < max, at least 2 evaluations, tolerance > 0",
                                  o.initial_scale, o.max_scale, o.max_evaluations, o.force_tolerance_N));
  if (!(op.target_force_N > 0)) throw ConfigError(fmt::format("τ1 scale calibration: target force {} N must be > 0", op.target_force_N));
  base.Validate({}, "bmm");
  YieldScaleCalibration r;
  auto eval = [&](double s) {
    const TriangularSteadyForce f = SimulateTriangularSteadyForce(ScaleYieldStress(base, s), op);
    ++r.evaluations;
    r.history.emplace_back(s, f.mean_abs_N);
    if (!f.healthy)
      throw ConfigError(fmt::format("τ1 scale calibration: the BMM with the τ1 cubic ×{} failed (non-finite state or "
                                    "Newton failures) at {} A, {} m/s",
                                    s, op.current_A, op.velocity_m_s));
    return f;
  };
  auto finish = [&](double s, const TriangularSteadyForce& f) {
    r.scale = s;
    r.force = f;
    r.converged = std::abs(f.mean_abs_N - op.target_force_N) <= o.force_tolerance_N;
    r.params = ScaleYieldStress(base, s);
    return r;
  };
  // Bracket: g(s) = F(s) − F_target, increasing in s; geometric steps by ×4 (in log s).
  double a = o.initial_scale;
  TriangularSteadyForce fa = eval(a);
  double ga = fa.mean_abs_N - op.target_force_N;
  if (std::abs(ga) <= o.force_tolerance_N) {
    r.bracketed = true;
    return finish(a, fa);
  }
  if (ga > 0) return finish(a, fa);  // already above the target at the smallest scale: report, not converged
  double b = a;
  TriangularSteadyForce fb = fa;
  double gb = ga;
  while (gb < 0) {
    if (b >= o.max_scale || r.evaluations >= o.max_evaluations) return finish(b, fb);  // target not reached
    a = b;
    fa = fb;
    ga = gb;
    b = std::min(4.0 * b, o.max_scale);
    fb = eval(b);
    gb = fb.mean_abs_N - op.target_force_N;
  }
  r.bracketed = true;
  if (std::abs(gb) <= o.force_tolerance_N) return finish(b, fb);
  // Illinois regula falsi in log s on [a, b] with g(a) < 0 < g(b).
  double la = std::log(a), lb = std::log(b);
  int side = 0;
  double best_s = std::abs(ga) < std::abs(gb) ? a : b;
  TriangularSteadyForce best = std::abs(ga) < std::abs(gb) ? fa : fb;
  while (r.evaluations < o.max_evaluations) {
    const double lc = (la * gb - lb * ga) / (gb - ga);
    const double c = std::exp(lc);
    const TriangularSteadyForce fc = eval(c);
    const double gc = fc.mean_abs_N - op.target_force_N;
    if (std::abs(gc) < std::abs(best.mean_abs_N - op.target_force_N)) {
      best = fc;
      best_s = c;
    }
    if (std::abs(gc) <= o.force_tolerance_N) break;
    if (gc < 0) {
      la = lc;
      ga = gc;
      if (side == -1) gb *= 0.5;
      side = -1;
    } else {
      lb = lc;
      gb = gc;
      if (side == 1) ga *= 0.5;
      side = 1;
    }
  }
  return finish(best_s, best);
}

}  // namespace rths::identification
