#include "rths/hybrid/semi_active_chain.h"

#include <algorithm>
#include <stdexcept>

namespace rths::hybrid {

ControllerChain::ControllerChain(std::unique_ptr<control::Controller> controller, int n_sensed)
    : controller_(std::move(controller)), y_(static_cast<std::size_t>(n_sensed + 1), 0.0) {
  if (!controller_) throw std::invalid_argument("ControllerChain: the controller is required");
}

void ControllerChain::DeclareChannels(Recording& rec) {
  ch_i_ = rec.Add("i_cmd", "A", "commanded damper current");
  ch_f_ = rec.Add("f_des", "N", "controller desired damper force (specimen scale)");
}

// At rest every sensor reads zero.
void ControllerChain::Reset(std::span<const double>, const LabReading&) {
  controller_->Reset();
  std::fill(y_.begin(), y_.end(), 0.0);
  current_ = controller_->Update(y_);
  desired_ = controller_->desired_force();
}

void ControllerChain::Update(std::span<const double> y, const LabReading& lab) noexcept {
  std::copy(y.begin(), y.end(), y_.begin());
  y_.back() = lab.force_N;
  current_ = controller_->Update(y_);
  if (scale_) current_ *= scale_->load(std::memory_order_relaxed);
  desired_ = controller_->desired_force();
}

void ControllerChain::Record(Recording& rec) const noexcept {
  rec.Set(ch_i_, current_);
  rec.Set(ch_f_, desired_);
}

SkyhookChain::SkyhookChain(SkyhookChainParts parts) : p_(std::move(parts)) {
  if (!p_.skyhook) throw std::invalid_argument("SkyhookChain: the skyhook controller is required");
  if (!p_.inverse) throw std::invalid_argument("SkyhookChain: the inverse model is required");
}

void SkyhookChain::DeclareChannels(Recording& rec) {
  ch_.v_hat = rec.Add("v_c_hat", "m/s", "carbody velocity estimated from the accelerometer (skyhook)");
  ch_.a_meas = rec.Add("a_m", "m/s^2", "carbody acceleration measured by the accelerometer");
  ch_.f_des = rec.Add("f_desired", "N", "desired damper rod force C_sky v_c_hat / s (damper side)");
  ch_.i_cmd = rec.Add("i_cmd", "A", "current command of the inverse model");
  ch_.i_coil = rec.Add("i_coil", "A", "coil current (current loop)");
  ch_.f_des_vehicle = rec.Add("f_desired_vehicle", "N", "skyhook desired carbody force -C_sky v_c_hat (vehicle side)");
}

void SkyhookChain::Reset(std::span<const double> y, const LabReading& lab) {
  if (p_.accelerometer) p_.accelerometer->Reset();
  p_.skyhook->Reset();
  p_.inverse->Reset();
  if (p_.current_loop) p_.current_loop->Reset();
  a_meas_ = f_des_ = f_des_vehicle_ = i_cmd_ = i_coil_ = lab_current_ = 0;
  Update(y, lab);
}

void SkyhookChain::Update(std::span<const double> y, const LabReading& lab) noexcept {
  shown_ = {p_.skyhook->velocity_estimate(), a_meas_, f_des_, i_cmd_, i_coil_, f_des_vehicle_};
  const double a_true = y[0];
  a_meas_ = p_.accelerometer ? p_.accelerometer->Measure(a_true) : a_true;
  p_.skyhook->Update(a_meas_);
  f_des_vehicle_ = p_.skyhook->desired_force();
  f_des_ = p_.scaling.ToSpecimenForce(-f_des_vehicle_);
  i_cmd_ = p_.inverse->Current(f_des_, i_coil_, lab.force_N, lab.velocity_m_s);
  const double i0 = i_coil_;
  i_coil_ = p_.current_loop ? p_.current_loop->Advance(i_cmd_) : i_cmd_;
  lab_current_ = 0.5 * (i0 + i_coil_);
}

void SkyhookChain::Record(Recording& rec) const noexcept {
  rec.Set(ch_.v_hat, shown_.v_hat);
  rec.Set(ch_.a_meas, shown_.a_meas);
  rec.Set(ch_.f_des, shown_.f_des);
  rec.Set(ch_.i_cmd, shown_.i_cmd);
  rec.Set(ch_.i_coil, shown_.i_coil);
  rec.Set(ch_.f_des_vehicle, shown_.f_des_vehicle);
}

}  // namespace rths::hybrid
