// rths control: linear skyhook, seed 003 Eq. (20), with the carbody velocity estimated from an
// accelerometer as on the seed's rig ("velocity cannot be directly measured ... and must be
// calculated through acceleration integration"), never read from the model state.
//
//   F_d = −C_sky ŷ_c'                          (seed 003 Eq. 20; C_sky = 7e4 N s/m)
//
// F_d is a VEHICLE-SIDE force: the force on the carbody in the convention of seed 003 Eq. (19),
// and C_sky a vehicle-side gain ("emulating an ideal wall" for the carbody). The damper-side rod
// force to ask of the specimen (and of an inverse model) is the HIL loop's business
// (hybrid/semi_active_chain.h SkyhookChain: −F_d through the interface scale, F_rod = C_sky ŷ_c' / 6 in the seed);
// this class applies no scale. max_force clamps |F_d|, on the vehicle side too.
//
// Velocity estimate with drift control: integrating the measured acceleration a_m = y_c'' + b
// (b: accelerometer bias) turns any bias into a ramp b t. The integrator is therefore high-passed
// at f_c (ω_c = 2π f_c), order 1 or 2 (Butterworth):
//   order 1 (leaky integrator):   V̂(s) = A_m(s) / (s + ω_c)
//                                 = H1(s) V(s),   H1 = s / (s + ω_c);
//                                 a bias gives a bounded offset b / ω_c;
//   order 2:                      V̂(s) = s A_m(s) / (s² + √2 ω_c s + ω_c²)
//                                 = H2(s) V(s),   H2 = s² / (s² + √2 ω_c s + ω_c²);
//                                 a bias gives (b/ω_d) e^{−ω_c t/√2} sin(ω_d t), ω_d = ω_c/√2,
//                                 which decays to 0 (no offset, no drift).
// Above the corner V̂ follows V with |H| → 1 and a phase lead of about √2 f_c/f (order 2) or
// f_c/f (order 1) rad: at f = 10 f_c, 8.1° (order 2) or 5.7° (order 1). Default: order 2 at
// 0.05 Hz, a decade and more below the carbody sway mode (0.62 Hz with seed 003's values) and the
// 1.5–2 Hz sweep of the seed's HIL test. The filter states are advanced by the exact
// discretization with a first-order hold on the acceleration samples (integrators/
// exact_discretization.h), so a ramp between samples is integrated exactly.
//
// Update() is called once per loop step; allocation-free, never throws. A non-finite
// acceleration sample is held at the last finite value (the fault is counted, not thrown).
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <complex>
#include <cstdint>
#include <string_view>

#include "rths/integrators/exact_discretization.h"

namespace rths::control {

struct SkyhookParams {
  double c_sky = 7e4;           // C_sky (N s/m), seed 003
  double highpass_hz = 0.05;    // f_c of the drift control (Hz), > 0
  int highpass_order = 2;       // 1 (leaky integrator) or 2
  double max_force = 0.0;       // |F_d| clamp (N); 0: none

  // Throws rths::ConfigError naming `prefix.<field>`, its value and the allowed range.
  void Validate(std::string_view file = {}, std::string_view prefix = "skyhook") const;
};

class Skyhook {
 public:
  // dt: the loop step (s); f_c must be below Nyquist.
  Skyhook(const SkyhookParams& params, double dt);

  void Reset() noexcept;

  // a_measured: carbody acceleration from the accelerometer at t_k (m/s^2). Advances the
  // velocity estimate from t_{k−1} to t_k (the first call after Reset only stores the sample)
  // and returns F_d at t_k (N).
  double Update(double a_measured) noexcept;

  const SkyhookParams& params() const { return params_; }
  // A live C_sky (N s/m) read once per Update (relaxed load; NaN or negative reads as
  // params().c_sky); nullptr: params().c_sky. Configure time only.
  void BindGain(const std::atomic<double>* c_sky) noexcept { c_sky_source_ = c_sky; }
  double c_sky() const noexcept {
    if (!c_sky_source_) return params_.c_sky;
    const double c = c_sky_source_->load(std::memory_order_relaxed);
    return c >= 0.0 ? c : params_.c_sky;  // false for NaN
  }
  double velocity_estimate() const { return v_hat_; }            // ŷ_c' (m/s)
  double desired_force() const { return f_d_; }                   // F_d of Eq. (20) (N, vehicle side)
  std::uint64_t rejected_samples() const { return rejected_; }    // non-finite inputs held

  // The filter's frequency response V̂/V at f (Hz), for documentation and tests.
  std::complex<double> VelocityResponse(double f_hz) const;

 private:
  SkyhookParams params_;
  integrators::ExactDiscretization disc_;
  Eigen::VectorXd x_, u_prev_, u_now_;
  Eigen::RowVectorXd c_out_;
  bool primed_ = false;
  double a_prev_ = 0.0;
  double v_hat_ = 0.0;
  double f_d_ = 0.0;
  std::uint64_t rejected_ = 0;
  const std::atomic<double>* c_sky_source_ = nullptr;
};

}  // namespace rths::control
