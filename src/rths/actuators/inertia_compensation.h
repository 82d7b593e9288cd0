// rths actuators: load cell with the Dynacell's inertia compensation (seed 000 Sec. 2.2, Eq. (16)).
//
// The yoke (mass m_yoke) between the load cell and the damper is accelerated with the piston, so
// the load cell reads its inertia force as well as the damper's:
//   F_raw = F_damper + m_yoke a_piston                        (+ load-cell noise, ADC)
// The Instron Dynacell carries an axial accelerometer a_lc = a_piston + n_a (accelerometer noise,
// optional ADC) and subtracts k_lc a_lc:
//   F_cell = F_raw - k_lc a_lc  = F_damper + (m_yoke - k_lc) a_piston - k_lc n_a + n_F   (Eq. 16)
// so with k_lc = m_yoke the reading is the damper force to the noise level,
//   std(F_cell - F_damper) = sqrt((k_lc sigma_a)^2 + sigma_F^2).
// Auto-tuning k_lc (the Dynacell tunes it automatically; done here as a least-squares fit): a
// specimen-free run (yoke attached, damper disconnected, F_damper = 0) with a given piston
// acceleration history; k_lc = sum F_raw a_lc / sum a_lc^2. With accelerometer noise this is
// biased low by the errors-in-variables factor, E[k_lc] = m_yoke S_a / (S_a + N sigma_a^2),
// S_a = sum a_piston^2: use an excitation whose acceleration is large against sigma_a (the test
// uses a 20 Hz, 2 mm sine: 32 m/s^2 peak against 0.05 m/s^2 noise, bias 5e-6 relative).
// compensate = false gives F_raw (the distorted reading). Measure is allocation-free and
// never throws.
#pragma once

#include <string_view>
#include <vector>

#include "rths/actuators/sensors.h"

namespace rths::actuators {

struct InertiaCompensationParams {
  double yoke_mass = 6.0;         // m_yoke, kg (representative; see rig_actuator.h)
  double k_lc = 6.0;              // compensation factor, kg (set by AutoTune or given)
  bool compensate = true;         // subtract k_lc a_lc
  SensorParams force_sensor{};    // load-cell noise/ADC (N)
  SensorParams accelerometer{0.0, 0, 0.0, 2};  // a_lc noise/ADC (m/s^2); its own seed
  // Throws rths::ConfigError naming "<prefix>.<key>".
  void Validate(std::string_view file = {}, std::string_view prefix = "load_cell") const;
};

class InertiaCompensatedLoadCell {
 public:
  explicit InertiaCompensatedLoadCell(const InertiaCompensationParams& p);
  void Reset() noexcept;  // restarts both noise sequences
  // damper_force: the specimen's force on the yoke (N); piston_accel: true piston acceleration.
  double Measure(double damper_force, double piston_accel) noexcept;
  void set_compensation(bool on) noexcept { p_.compensate = on; }
  bool compensation() const noexcept { return p_.compensate; }
  double compensation_factor() const noexcept { return p_.k_lc; }
  void set_compensation_factor(double k) noexcept { p_.k_lc = k; }
  // The last raw (uncompensated) force and accelerometer readings.
  double last_raw_force() const noexcept { return raw_; }
  double last_acceleration() const noexcept { return a_lc_; }
  // Specimen-free tuning run over the piston accelerations given (m/s^2): sets and returns
  // k_lc (least squares above), then Reset(). Throws rths::ConfigError for an empty or all-zero
  // history.
  double AutoTune(const std::vector<double>& piston_accel);
  const InertiaCompensationParams& params() const { return p_; }

 private:
  InertiaCompensationParams p_;
  Quantizer force_adc_, accel_adc_;
  NormalSource force_noise_, accel_noise_;
  double raw_ = 0.0, a_lc_ = 0.0;
};

}  // namespace rths::actuators
