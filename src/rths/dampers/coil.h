// rths dampers: MR damper coil driven by a voltage, and the force's lag behind the coil current
// (seed 003 Eq. 16).
//
// Coil (series R–L):      L i' = V − R i.
// For V held over a step h the exact solution is
//   i(t + h) = i_∞ + (i(t) − i_∞) e^{−h R / L},   i_∞ = V / R.
// Representative parameters (documented engineering values, not measured on the seed's damper,
// which the seed does not give): R = 5 Ω (the coil resistance of the small Lord RD-8040/8041
// dampers at room temperature), L = 0.1 H (τ_L = L/R = 20 ms: slow enough that a current loop
// with voltage headroom is needed to reach the seed's Fig. 9 response).
//
// FieldLag: the seed identifies the damping force's response to the *measured* current as a
// first-order lag with a pure delay, with unit steady-state gain,
//   H(s) = e^{−T_d s} / (τ s + 1),   τ = 0.00956 s, T_d = 0.005 s        (seed 003 Eq. 16),
// the effect of the coil's back-EMF and eddy currents on the field. FieldLag applies H to a
// sampled current: the delay is a whole number of steps, round(T_d / dt) (exact at dt = 1 ms or
// 0.1 ms), kept in a ring buffer allocated at construction; the lag is integrated exactly with a
// first-order hold on the delayed samples. Its output i_eff is the "effective" current that sets
// the MR yield stress; a damper law evaluated at i_eff then lags the current as in Fig. 9.
#pragma once

#include <cstddef>
#include <string_view>
#include <vector>

namespace rths::dampers {

struct CoilParams {
  double resistance = 5.0;   // R (ohm)
  double inductance = 0.1;   // L (H)
  // Throws rths::ConfigError naming `prefix.<field>`: both finite and > 0.
  void Validate(std::string_view file = {}, std::string_view prefix = "coil") const;
};

class Coil {
 public:
  explicit Coil(const CoilParams& params);  // validates
  void Reset() noexcept { i_ = 0.0; }
  // Exact over h with the voltage V held. Allocation-free, never throws.
  void Advance(double h, double voltage) noexcept;
  double current() const { return i_; }
  const CoilParams& params() const { return params_; }

 private:
  CoilParams params_;
  double i_ = 0.0;
  double cached_h_ = -1.0, cached_decay_ = 0.0;
};

struct FieldLagParams {
  double time_constant = 0.00956;  // τ (s), seed 003 Eq. (16); >= 0 (0: no lag)
  double delay = 0.005;            // T_d (s), seed 003 Eq. (16); >= 0
  void Validate(std::string_view file = {}, std::string_view prefix = "field_lag") const;
};

class FieldLag {
 public:
  // dt: the step at which Advance is called (s), > 0.
  FieldLag(const FieldLagParams& params, double dt);
  void Reset() noexcept;
  // Takes the current at the end of the step (A), returns i_eff there. Allocation-free.
  double Advance(double current) noexcept;
  double output() const { return y_; }
  std::size_t delay_steps() const { return buffer_.size() - 1; }

 private:
  FieldLagParams params_;
  double decay_ = 0.0, w0_ = 0.0, w1_ = 0.0;  // y+ = decay y + w0 u_k + w1 u_{k+1}
  std::vector<double> buffer_;               // delay_steps + 1 samples
  std::size_t oldest_ = 0;
  double y_ = 0.0;
};

}  // namespace rths::dampers
