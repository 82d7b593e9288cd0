// rths actuators: capacity utilization of a valve-controlled actuator against its performance
// envelope (seed 000 Sec. 3.3, Fig. 9; the rule of Sec. 2.2: stay below about 75 % of capacity).
//
// Envelope (the generic valve-limited actuator the seed's Fig. 9 is based on): a servo-valve at
// full opening passes Q = Q_max sqrt((P_s - |p_L|) / P_s) (square-root flow law, critical-centre
// valve), so with the load force F = A p_L and the velocity v = Q / A,
//   v_max(F) = v_max sqrt(1 - |F| / F_max),   F_max = A P_s (stall force), v_max = Q_max / A,
// and the attainable region is  |F| / F_max + (v / v_max)^2 <= 1  (a parabola in the F-v plane).
// Utilization of an operating point: U(F, v) = |F| / F_max + (v / v_max)^2, 1 on the boundary,
// 0 at rest, unbounded outside. The seed 000 rig: F_max = 50 kN, v_max = 500 mm/s (two Moog valves
// in parallel, 200 bar); RigActuator (rig_actuator.h) has exactly this envelope at full spool.
// EnvelopeMonitor accumulates U over a test: the peak, the time fraction above the limit and
// the mean; allocation-free, never throws.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace rths::actuators {

struct PerformanceEnvelope {
  double force_N = 50e3;      // F_max (stall force at full supply pressure)
  double velocity_mps = 0.5;  // v_max (no-load velocity at full valve opening)
  double limit = 0.75;        // the utilization the test should stay below (seed 000 Sec. 2.2)
  double Utilization(double f, double v) const noexcept {
    const double r = v / velocity_mps;
    return std::abs(f) / force_N + r * r;
  }
  // Largest velocity attainable against force f (0 beyond the stall force).
  double MaxVelocity(double f) const noexcept {
    return velocity_mps * std::sqrt(std::max(0.0, 1.0 - std::abs(f) / force_N));
  }
  bool Exceeds(double f, double v) const noexcept { return Utilization(f, v) > limit; }
};

class EnvelopeMonitor {
 public:
  explicit EnvelopeMonitor(const PerformanceEnvelope& e = {}) : e_(e) {}
  void Reset() noexcept { *this = EnvelopeMonitor(e_); }
  // Adds one sample; returns its utilization.
  double Add(double f, double v) noexcept {
    const double u = e_.Utilization(f, v);
    ++n_;
    sum_ += u;
    if (u > e_.limit) ++above_;
    if (u > peak_) {
      peak_ = u;
      peak_index_ = n_ - 1;
    }
    return u;
  }
  double peak() const noexcept { return peak_; }
  std::int64_t peak_index() const noexcept { return peak_index_; }  // sample of the peak
  double mean() const noexcept { return n_ ? sum_ / static_cast<double>(n_) : 0.0; }
  double fraction_above_limit() const noexcept {
    return n_ ? static_cast<double>(above_) / static_cast<double>(n_) : 0.0;
  }
  std::int64_t samples() const noexcept { return n_; }
  const PerformanceEnvelope& envelope() const noexcept { return e_; }

 private:
  PerformanceEnvelope e_;
  std::int64_t n_ = 0, above_ = 0, peak_index_ = -1;
  double sum_ = 0.0, peak_ = 0.0;
};

}  // namespace rths::actuators
