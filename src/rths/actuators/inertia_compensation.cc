#include "rths/actuators/inertia_compensation.h"

#include <cmath>
#include <string>

#include "rths/core/error.h"

namespace rths::actuators {

namespace {
void CheckSensor(std::string_view file, const std::string& prefix, const SensorParams& s) {
  if (!(s.noise_sigma >= 0.0) || !std::isfinite(s.noise_sigma)) {
    throw ConfigError::At(file, prefix + ".noise", std::to_string(s.noise_sigma),
                          "noise standard deviation must be >= 0", "a finite value >= 0");
  }
  if (s.adc_bits < 0 || s.adc_bits > 32) {
    throw ConfigError::At(file, prefix + ".adc_bits", std::to_string(s.adc_bits),
                          "ADC resolution out of range", "0 (off) to 32");
  }
  if (s.adc_bits > 0 && !(s.adc_range > 0.0 && std::isfinite(s.adc_range))) {
    throw ConfigError::At(file, prefix + ".adc_range", std::to_string(s.adc_range),
                          "ADC range must be positive", "a finite value > 0");
  }
}
const InertiaCompensationParams& Validated(const InertiaCompensationParams& p) {
  p.Validate();
  return p;
}
}  // namespace

void InertiaCompensationParams::Validate(std::string_view file, std::string_view prefix) const {
  const std::string p(prefix);
  if (!(yoke_mass >= 0.0) || !std::isfinite(yoke_mass)) {
    throw ConfigError::At(file, p + ".yoke_mass_kg", std::to_string(yoke_mass),
                          "mass must be >= 0", "a finite value >= 0 (kg)");
  }
  if (!std::isfinite(k_lc)) {
    throw ConfigError::At(file, p + ".k_lc_kg", std::to_string(k_lc), "must be finite");
  }
  CheckSensor(file, p + ".force", force_sensor);
  CheckSensor(file, p + ".accelerometer", accelerometer);
}

InertiaCompensatedLoadCell::InertiaCompensatedLoadCell(const InertiaCompensationParams& p)
    : p_(Validated(p)),
      force_adc_(p.force_sensor.adc_bits, p.force_sensor.adc_range),
      accel_adc_(p.accelerometer.adc_bits, p.accelerometer.adc_range),
      force_noise_(p.force_sensor.seed),
      accel_noise_(p.accelerometer.seed) {}

void InertiaCompensatedLoadCell::Reset() noexcept {
  force_noise_.Seed(p_.force_sensor.seed);
  accel_noise_.Seed(p_.accelerometer.seed);
  raw_ = a_lc_ = 0.0;
}

double InertiaCompensatedLoadCell::Measure(double damper_force, double piston_accel) noexcept {
  // Load cell: the damper force plus the yoke's inertia force, noise, ADC.
  double f = damper_force + p_.yoke_mass * piston_accel;
  if (p_.force_sensor.noise_sigma > 0.0) f += p_.force_sensor.noise_sigma * force_noise_.Next();
  raw_ = force_adc_.Apply(f);
  // Accelerometer of the Dynacell.
  double a = piston_accel;
  if (p_.accelerometer.noise_sigma > 0.0) a += p_.accelerometer.noise_sigma * accel_noise_.Next();
  a_lc_ = accel_adc_.Apply(a);
  return p_.compensate ? raw_ - p_.k_lc * a_lc_ : raw_;
}

double InertiaCompensatedLoadCell::AutoTune(const std::vector<double>& piston_accel) {
  Reset();
  double sfa = 0.0, saa = 0.0;
  for (double a : piston_accel) {
    Measure(0.0, a);  // specimen-free: only the yoke's inertia force
    sfa += raw_ * a_lc_;
    saa += a_lc_ * a_lc_;
  }
  if (!(saa > 0.0) || !std::isfinite(sfa)) {
    throw ConfigError::At("", "load_cell.auto_tune", std::to_string(piston_accel.size()) +
                                                         " samples",
                          "the tuning run has no acceleration", "a moving specimen-free run");
  }
  p_.k_lc = sfa / saa;
  Reset();
  return p_.k_lc;
}

}  // namespace rths::actuators
