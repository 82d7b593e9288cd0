// rths hybrid: the semi-active chains (loop_parts.h, SemiActive) — what sets the damper current.
//
// ControllerChain: a controller of control/ (seed 002's clipped-optimal, passive, ODBD …) on the
//   measurements y = [the substructure's sensors, the measured damper force F_m (specimen side)];
//   its output is the current command held over the next step (the damper's own coil model, or
//   the lab's current driver, follows it). Channels i_cmd, f_des.
// SkyhookChain: seed 003 Sec. 4 — accelerometer → skyhook (control/skyhook.h, Eq. 20) → inverse
//   model (inverse/inverse_model.h) → current loop (control/fuzzy_pi_current.h):
//     a_m = ÿ_c + noise (the substructure's first sensor is the carbody acceleration);
//     F_d = −C_sky ŷ_c' from a_m (vehicle side), asked of the damper as the rod force
//     F_d,rod = ToSpecimenForce(−F_d) = −F_d / s (the carbody feels −s × the rod force);
//     i_cmd = inverse(F_d,rod, i_coil, F_m, ẋ_m); the current loop advances over the next step
//     with i_cmd held and the lab gets the step's trapezoidal mean (i_k + i_{k+1})/2.
//   Its samples show the chain's values that acted over the step ending at the sample (the
//   command computed from the acceleration at t_k is recorded at t_{k+1}, with i_coil(t_{k+1})).
//   Channels v_c_hat, a_m, f_desired, i_cmd, i_coil, f_desired_vehicle.
// Update allocates nothing, takes no lock and never throws.
#pragma once

#include <atomic>
#include <memory>
#include <vector>

#include "rths/actuators/sensors.h"
#include "rths/control/controller.h"
#include "rths/control/fuzzy_pi_current.h"
#include "rths/control/skyhook.h"
#include "rths/hybrid/loop_parts.h"
#include "rths/inverse/inverse_model.h"

namespace rths::hybrid {

class ControllerChain final : public SemiActive {
 public:
  // n_sensed: the substructure's sensor count. Throws std::invalid_argument for a null controller.
  ControllerChain(std::unique_ptr<control::Controller> controller, int n_sensed);
  void DeclareChannels(Recording& rec) override;
  void Reset(std::span<const double> y, const LabReading& lab) override;
  void Update(std::span<const double> y, const LabReading& lab) noexcept override;
  double lab_current() const noexcept override { return current_; }
  void Override(double current) noexcept override { current_ = current; }
  void SetCurrentScale(const std::atomic<double>* scale) noexcept override { scale_ = scale; }
  void Record(Recording& rec) const noexcept override;
  control::Controller& controller() { return *controller_; }

 private:
  std::unique_ptr<control::Controller> controller_;
  std::vector<double> y_;
  const std::atomic<double>* scale_ = nullptr;
  double current_ = 0.0, desired_ = 0.0;
  int ch_i_ = -1, ch_f_ = -1;
};

struct SkyhookChainParts {
  std::unique_ptr<actuators::DisplacementSensor> accelerometer;  // null: ideal (noise in m/s²)
  std::unique_ptr<control::Skyhook> skyhook;                     // required
  std::unique_ptr<inverse::InverseModel> inverse;                // required
  std::unique_ptr<control::CurrentLoop> current_loop;            // null: ideal (i = i_cmd)
  InterfaceScaling scaling;  // the loop's: the desired carbody force as a rod force
};

class SkyhookChain final : public SemiActive {
 public:
  explicit SkyhookChain(SkyhookChainParts parts);  // throws std::invalid_argument for a missing part
  void DeclareChannels(Recording& rec) override;
  void Reset(std::span<const double> y, const LabReading& lab) override;
  void Update(std::span<const double> y, const LabReading& lab) noexcept override;
  double lab_current() const noexcept override { return lab_current_; }
  void Override(double current) noexcept override { lab_current_ = shown_.i_cmd = current; }
  void Record(Recording& rec) const noexcept override;
  const SkyhookChainParts& parts() const { return p_; }

 private:
  SkyhookChainParts p_;
  double a_meas_ = 0, f_des_ = 0, f_des_vehicle_ = 0, i_cmd_ = 0, i_coil_ = 0, lab_current_ = 0;
  struct Shown {
    double v_hat = 0, a_meas = 0, f_des = 0, i_cmd = 0, i_coil = 0, f_des_vehicle = 0;
  } shown_;
  struct Channels {
    int v_hat = -1, a_meas = -1, f_des = -1, i_cmd = -1, i_coil = -1, f_des_vehicle = -1;
  } ch_;
};

}  // namespace rths::hybrid
