// rths hybrid: seed 003's half rail vehicle as a numerical substructure — the lateral model of
// Eq. 19 (structures/rail_vehicle.h) on its track, with the MR damper in the secondary lateral
// suspension between carbody and frame.
//
//   Predict: one exact step with the track input y_r linear between t_k and t_{k+1} and the
//            damper force held (zero-order hold, as the simulator's D/A and A/D do);
//   target:  the secondary-suspension elongation d = y_c − y_f, its rate, and no acceleration
//            (what the servo motor is commanded);
//   force:   the model-side force is the damper's rod force at vehicle scale (s × the measured
//            rod force, applied by the loop's InterfaceScaling); the rod resists the elongation,
//            so the carbody feels F_sd = −(that force) (dampers/damper.h convention);
//   sensors: [ÿ_c, d] — the carbody acceleration (the skyhook's accelerometer reads it) and the
//            elongation;
//   healthy: while the carbody displacement is finite.
// Channels y_r, y_c, y_f, v_c, a_c, f_vehicle.
#pragma once

#include <memory>
#include <vector>

#include "rths/hybrid/loop_parts.h"
#include "rths/structures/rail_vehicle.h"

namespace rths::hybrid {

class RailSubstructure final : public Substructure {
 public:
  // track: y_r at t_n (m). Throws std::invalid_argument for a null vehicle or an empty track.
  RailSubstructure(std::unique_ptr<structures::RailVehicleLateral> vehicle, std::vector<double> track);

  void DeclareChannels(Recording& rec) override;
  void Reset() override;
  Tick excitation_steps() const noexcept override { return static_cast<Tick>(track_.size()) - 1; }
  void Predict(Tick k) noexcept override;
  Motion target() const noexcept override;
  void Correct(Tick k, double force) noexcept override { force_ = force; }
  int n_sensed() const noexcept override { return 2; }
  void Sense(std::span<double> y) const noexcept override;
  bool healthy() const noexcept override;
  void Record(Recording& rec, Tick k) const noexcept override;

  const structures::RailVehicleLateral& vehicle() const { return *vehicle_; }
  const std::vector<double>& track() const { return track_; }

 private:
  std::unique_ptr<structures::RailVehicleLateral> vehicle_;
  std::vector<double> track_;
  double force_ = 0.0;          // model-side rod force held over the next step
  double carbody_force_ = 0.0;  // F_sd applied over the last step (vehicle side)
  struct Channels {
    int y_r = -1, y_c = -1, y_f = -1, v_c = -1, a_c = -1, f_vehicle = -1;
  } ch_;
};

}  // namespace rths::hybrid
