// rths hybrid: seed 000's rotor blade as a numerical substructure — the modal blade in its
// rotating frame (structures/rotor_blade.h, Eq. 1 and 15) with the damper between hub and blade.
//
//   Predict: one classical RK4 step of [φ; φ̇] (integrators/rk4.h's scheme) with the fed-back
//            damper force held (RotorBlade::Derivative, exact or small-angle modal forcing);
//   target:  from the kinematics at t_{k+1}, ψ = Ω t_{k+1} (Eq. 8-13): z = L_D − L_D0 (the
//            damper length change, L_D0 = L_D at t = 0 with the blade at rest), ż = V_d (the
//            piston velocity of Eq. 10), z̈ = (ż_{k+1} − ż_k)/dt;
//   Correct: holds the damper force for the next step;
//   response: |z| (NaN once the blade state is not finite).
// Channels psi, phi1..phi8.
#pragma once

#include <memory>

#include "rths/core/time.h"
#include "rths/hybrid/loop_parts.h"
#include "rths/structures/rotor_blade.h"

namespace rths::hybrid {

class RotorSubstructure final : public Substructure {
 public:
  // Throws std::invalid_argument for a null blade.
  RotorSubstructure(std::unique_ptr<structures::RotorBlade> blade, structures::DamperForcing forcing, TimeBase time);

  void DeclareChannels(Recording& rec) override;
  void Reset() override;
  void Predict(Tick k) noexcept override;
  Motion target() const noexcept override { return target_; }
  void Correct(Tick k, double force) noexcept override { force_ = force; }
  double response() const noexcept override;
  void Record(Recording& rec, Tick k) const noexcept override;

  const structures::RotorBlade& blade() const { return *blade_; }
  structures::DamperForcing forcing() const { return forcing_; }
  double reference_length() const { return l0_; }
  const structures::ModalState& state() const { return y_; }

 private:
  std::unique_ptr<structures::RotorBlade> blade_;
  structures::DamperForcing forcing_;
  TimeBase time_;
  structures::ModalState y_, k1_, k2_, k3_, k4_, stage_;
  structures::DamperKinematics kin_;
  double l0_ = 0.0, force_ = 0.0;
  Motion target_;
  int ch_psi_ = -1;
  int ch_phi_[structures::kBladeModes] = {};
};

}  // namespace rths::hybrid
