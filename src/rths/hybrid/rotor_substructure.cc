#include "rths/hybrid/rotor_substructure.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rths::hybrid {

using structures::kBladeModes;

RotorSubstructure::RotorSubstructure(std::unique_ptr<structures::RotorBlade> blade, structures::DamperForcing forcing,
                                     TimeBase time)
    : blade_(std::move(blade)), forcing_(forcing), time_(time) {
  if (!blade_) throw std::invalid_argument("RotorSubstructure: the blade is required");
}

void RotorSubstructure::DeclareChannels(Recording& rec) {
  ch_psi_ = rec.Add("psi", "rad", "azimuth Omega t");
  static const char* const kNames[kBladeModes] = {"phi1", "phi2", "phi3", "phi4", "phi5", "phi6", "phi7", "phi8"};
  for (int i = 0; i < kBladeModes; ++i)
    ch_phi_[i] = rec.Add(kNames[i], "-", "modal coordinate " + blade_->params().modes[i].name);
}

void RotorSubstructure::Reset() {
  y_.setZero();
  force_ = 0.0;
  blade_->Kinematics(0.0, y_.head<kBladeModes>(), y_.tail<kBladeModes>(), kin_);
  l0_ = kin_.length;
  target_ = {0.0, kin_.piston_velocity, 0.0};
}

void RotorSubstructure::Predict(Tick k) noexcept {
  const double dt = time_.dt();
  const double t0 = time_.TimeOf(k), t1 = time_.TimeOf(k + 1);
  auto derivative = [this](double t, const structures::ModalState& y, structures::ModalState& dy) {
    blade_->Derivative(t, y, force_, forcing_, dy);
  };
  derivative(t0, y_, k1_);
  stage_ = y_ + 0.5 * dt * k1_;
  derivative(t0 + 0.5 * dt, stage_, k2_);
  stage_ = y_ + 0.5 * dt * k2_;
  derivative(t0 + 0.5 * dt, stage_, k3_);
  stage_ = y_ + dt * k3_;
  derivative(t1, stage_, k4_);
  y_ += (dt / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
  blade_->Kinematics(blade_->rotor_speed() * t1, y_.head<kBladeModes>(), y_.tail<kBladeModes>(), kin_);
  const double v_prev = target_.v;
  target_ = {kin_.length - l0_, kin_.piston_velocity, (kin_.piston_velocity - v_prev) / dt};
}

double RotorSubstructure::response() const noexcept { return y_.allFinite() ? std::abs(target_.x) : std::nan(""); }

void RotorSubstructure::Record(Recording& rec, Tick k) const noexcept {
  rec.Set(ch_psi_, blade_->rotor_speed() * time_.TimeOf(k));
  for (int i = 0; i < kBladeModes; ++i) rec.Set(ch_phi_[i], y_(i));
}

}  // namespace rths::hybrid
