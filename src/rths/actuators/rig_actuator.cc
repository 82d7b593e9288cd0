#include "rths/actuators/rig_actuator.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "rths/core/error.h"
#include "rths/dampers/damper.h"

namespace rths::actuators {

namespace {

std::string Num(double v) { return std::to_string(v); }

// value_si shown in the key's units (value_si * to_key).
void Check(bool ok, std::string_view file, const std::string& prefix, const char* key,
           double value_si, double to_key, const char* allowed) {
  if (!ok) {
    throw ConfigError::At(file, prefix.empty() ? std::string(key) : prefix + "." + key,
                          Num(value_si * to_key), "out of range", allowed);
  }
}
bool Pos(double v) { return v > 0.0 && std::isfinite(v); }
bool NonNeg(double v) { return v >= 0.0 && std::isfinite(v); }

}  // namespace

void RigActuatorParams::Validate(std::string_view file, std::string_view prefix) const {
  const std::string p(prefix);
  Check(std::isfinite(p_gain_db), file, p, "p_db", p_gain_db, 1, "a finite gain in dB");
  Check(NonNeg(i_gain_per_s), file, p, "i_per_s", i_gain_per_s, 1, ">= 0");
  Check(NonNeg(d_time_s), file, p, "d_ms", d_time_s, 1e3, ">= 0");
  Check(Pos(full_scale_m), file, p, "full_scale_mm", full_scale_m, 1e3, "> 0");
  Check(valves >= 1 && valves <= 16, file, p, "valves", valves, 1, "1 to 16");
  Check(Pos(valve_flow_m3s), file, p, "valve_flow_lpm", valve_flow_m3s, 6e4, "> 0");
  Check(Pos(valve_time_constant_s), file, p, "valve_time_constant_ms", valve_time_constant_s,
        1e3, "> 0");
  Check(Pos(supply_pressure_pa), file, p, "supply_bar", supply_pressure_pa, 1e-5, "> 0");
  Check(NonNeg(leakage_m3_per_s_pa), file, p, "leakage_m3_per_s_pa", leakage_m3_per_s_pa, 1,
        ">= 0");
  Check(Pos(area_m2), file, p, "area_cm2", area_m2, 1e4, "> 0");
  Check(Pos(bulk_modulus_pa), file, p, "bulk_modulus_MPa", bulk_modulus_pa, 1e-6, "> 0");
  Check(Pos(stroke_m), file, p, "stroke_mm", stroke_m, 1e3, "> 0");
  Check(Pos(oil_volume_m3) && oil_volume_m3 > 2.0 * area_m2 * stroke_m * 1.05, file, p,
        "oil_volume_l", oil_volume_m3, 1e3,
        "> 1.05 x the swept volume 2 A stroke (both chambers keep oil at the stops)");
  Check(Pos(piston_mass_kg), file, p, "piston_mass_kg", piston_mass_kg, 1, "> 0");
  Check(NonNeg(yoke_mass_kg), file, p, "yoke_mass_kg", yoke_mass_kg, 1, ">= 0");
  Check(NonNeg(viscous_friction), file, p, "viscous_friction_N_s_per_m", viscous_friction, 1,
        ">= 0");
  Check(NonNeg(coulomb_friction_n), file, p, "coulomb_friction_N", coulomb_friction_n, 1, ">= 0");
  Check(NonNeg(breakaway_friction_n) && breakaway_friction_n >= coulomb_friction_n, file, p,
        "breakaway_friction_N", breakaway_friction_n, 1, ">= coulomb_friction_N");
  Check(Pos(stribeck_velocity), file, p, "stribeck_velocity_mm_s", stribeck_velocity, 1e3, "> 0");
  Check(NonNeg(specimen_damping), file, p, "specimen_damping_N_s_per_m", specimen_damping, 1,
        ">= 0");
  Check(Pos(max_substep), file, p, "max_substep_s", max_substep, 1, "> 0");
}

double RigActuatorParams::proportional_gain() const {
  return std::pow(10.0, p_gain_db / 20.0) / full_scale_m;
}

void RigActuatorParams::SetRating(double force_n, double velocity_mps) {
  if (!Pos(force_n)) {
    throw ConfigError::At("", "actuator.force_kN", Num(force_n * 1e-3), "rating must be > 0");
  }
  if (!Pos(velocity_mps)) {
    throw ConfigError::At("", "actuator.velocity_mm_s", Num(velocity_mps * 1e3),
                          "rating must be > 0");
  }
  area_m2 = force_n / supply_pressure_pa;
  valve_flow_m3s = velocity_mps * area_m2 / valves;
}

ServoHydraulicParams RigActuatorParams::LinearEquivalent() const {
  ServoHydraulicParams q;
  const double k = proportional_gain();
  q.kp = k;
  q.ki = k * i_gain_per_s;
  q.kd = k * d_time_s;
  q.tau_v = valve_time_constant_s;
  q.kq = valves * valve_flow_m3s;
  q.kc = leakage_m3_per_s_pa;
  q.area = area_m2;
  q.volume = oil_volume_m3;
  q.beta = bulk_modulus_pa;
  q.mass = moving_mass();
  q.damping = viscous_friction;
  q.specimen_damping0 = specimen_damping;
  q.specimen_damping_per_amp = 0.0;
  q.estimate_tangent = false;
  q.max_substep = max_substep;
  return q;
}

RigActuatorParams InstronRigParams() { return RigActuatorParams{}; }

RigActuator::RigActuator(const RigActuatorParams& p, double dt) : p_(p) {
  p_.Validate();
  if (!Pos(dt)) throw ConfigError::At("", "dt", Num(dt), "loop step must be > 0");
  gain_ = p_.proportional_gain();
  qmax_ = p_.valves * p_.valve_flow_m3s;
  dt_sq_ = std::pow(0.01 * p_.supply_pressure_pa, 2);
  phi_ps_ = p_.supply_pressure_pa / std::sqrt(std::sqrt(p_.supply_pressure_pa *
                                                         p_.supply_pressure_pa + dt_sq_));
  friction_ = p_.breakaway_friction_n > 0.0 || p_.coulomb_friction_n > 0.0;
  // Fastest rates: specimen and seal damping, the oil column (stiffest at the stops).
  const double m = p_.moving_mass();
  const double v_min = 0.5 * p_.oil_volume_m3 - p_.area_m2 * p_.stroke_m;
  const double k_oil = p_.bulk_modulus_pa * p_.area_m2 * p_.area_m2 *
                       (1.0 / v_min + 1.0 / (0.5 * p_.oil_volume_m3 + p_.area_m2 * p_.stroke_m));
  rate_ = (p_.specimen_damping + p_.viscous_friction) / m + std::sqrt(k_oil / m);
  Reset();
}

void RigActuator::Reset() {
  std::fill(std::begin(y_), std::end(y_), 0.0);
  accel_ = drive_ = 0.0;
  hold_ = Hold::kFree;
  stop_sign_ = 0.0;
  held_whole_step_ = false;
  last_substeps_ = 0;
  if (specimen_) specimen_->Reset();
}

void RigActuator::Derivative(const double* y, const Inputs& in, double* dy) const noexcept {
  const double x = y[0], v = y[1], p = y[2], s = y[3], z = y[4];
  // PID (anti-windup: no integration while the drive saturates in the error's direction).
  const double e = in.r - x;
  const double u = gain_ * (e + p_.i_gain_per_s * z - p_.d_time_s * v);
  dy[4] = (std::abs(u) >= 1.0 && u * e > 0.0) ? 0.0 : e;
  dy[3] = (std::clamp(u, -1.0, 1.0) - s) / p_.valve_time_constant_s;
  // Valve flow, square-root law, and leakage.
  const double d = p_.supply_pressure_pa - (s >= 0.0 ? p : -p);
  const double phi = d / std::sqrt(std::sqrt(d * d + dt_sq_));
  const double q = qmax_ * s * phi / phi_ps_ - p_.leakage_m3_per_s_pa * p;
  const double v1 = 0.5 * p_.oil_volume_m3 + p_.area_m2 * x;
  const double v2 = 0.5 * p_.oil_volume_m3 - p_.area_m2 * x;
  dy[2] = p_.bulk_modulus_pa * (1.0 / v1 + 1.0 / v2) * (q - p_.area_m2 * v);
  // Piston and yoke.
  if (hold_ != Hold::kFree) {
    dy[0] = dy[1] = 0.0;
    return;
  }
  const double fd = p_.area_m2 * p - (in.f0 + p_.specimen_damping * (v - in.v0));
  double ff;
  if (v != 0.0) {
    const double w = v / p_.stribeck_velocity;
    ff = p_.viscous_friction * v +
         std::copysign(p_.coulomb_friction_n +
                           (p_.breakaway_friction_n - p_.coulomb_friction_n) * std::exp(-w * w),
                       v);
  } else {
    ff = std::clamp(fd, -p_.breakaway_friction_n, p_.breakaway_friction_n);
  }
  dy[0] = v;
  dy[1] = (fd - ff) / p_.moving_mass();
}

void RigActuator::Advance(double h, double command, double specimen_force,
                          double current) noexcept {
  if (!(h > 0.0)) return;
  Inputs in{command, std::isfinite(specimen_force) ? specimen_force : 0.0, y_[1]};
  const double n_accuracy = std::ceil(h / p_.max_substep - 1e-9);
  const double n_stiff = std::ceil(h * rate_ / 2.0);
  const int n = static_cast<int>(std::clamp(std::max(n_accuracy, n_stiff), 1.0, 4096.0));
  last_substeps_ = n;
  const double hs = h / n;
  held_whole_step_ = hold_ != Hold::kFree;
  double k1[5], k2[5], k3[5], k4[5], t[5];
  for (int step = 0; step < n; ++step) {
    const double x_before = y_[0], v_before = y_[1];
    if (specimen_) {  // co-simulation: exchange the force every substep
      in.f0 = specimen_->force();
      in.v0 = v_before;
    }
    Derivative(y_, in, k1);
    for (int i = 0; i < 5; ++i) t[i] = y_[i] + 0.5 * hs * k1[i];
    Derivative(t, in, k2);
    for (int i = 0; i < 5; ++i) t[i] = y_[i] + 0.5 * hs * k2[i];
    Derivative(t, in, k3);
    for (int i = 0; i < 5; ++i) t[i] = y_[i] + hs * k3[i];
    Derivative(t, in, k4);
    for (int i = 0; i < 5; ++i) y_[i] += hs / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    // Stick-slip and end-stop events at the substep end.
    const double fd = p_.area_m2 * y_[2] - (in.f0 + p_.specimen_damping * (y_[1] - in.v0));
    switch (hold_) {
      case Hold::kFree:
        if (std::abs(y_[0]) >= p_.stroke_m) {
          stop_sign_ = y_[0] > 0.0 ? 1.0 : -1.0;
          y_[0] = stop_sign_ * p_.stroke_m;
          y_[1] = 0.0;
          hold_ = Hold::kAtStop;
        } else if (friction_ && v_before != 0.0 && v_before * y_[1] <= 0.0) {
          y_[1] = 0.0;
          if (std::abs(fd) <= p_.breakaway_friction_n) hold_ = Hold::kStuck;
        }
        break;
      case Hold::kStuck:
        if (std::abs(fd) > p_.breakaway_friction_n) hold_ = Hold::kFree;
        break;
      case Hold::kAtStop:
        if (fd * stop_sign_ < -p_.breakaway_friction_n) hold_ = Hold::kFree;
        break;
    }
    if (hold_ == Hold::kFree) held_whole_step_ = false;
    if (specimen_) {
      const double a = (y_[1] - v_before) / hs;
      specimen_->Advance(hs, {x_before, v_before, a}, {y_[0], y_[1], a}, specimen_command_);
    }
  }
  if (specimen_) {
    in.f0 = specimen_->force();
    in.v0 = y_[1];
  }
  Derivative(y_, in, k1);
  accel_ = k1[1];
  const double e = command - y_[0];
  drive_ = std::clamp(gain_ * (e + p_.i_gain_per_s * y_[4] - p_.d_time_s * y_[1]), -1.0, 1.0);
}

std::unique_ptr<Actuator> MakeRigActuator(const RigActuatorParams& p, double dt) {
  return std::make_unique<RigActuator>(p, dt);
}

}  // namespace rths::actuators
