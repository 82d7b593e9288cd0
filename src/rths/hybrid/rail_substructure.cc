#include "rths/hybrid/rail_substructure.h"

#include <cmath>
#include <stdexcept>

namespace rths::hybrid {

RailSubstructure::RailSubstructure(std::unique_ptr<structures::RailVehicleLateral> vehicle, std::vector<double> track)
    : vehicle_(std::move(vehicle)), track_(std::move(track)) {
  if (!vehicle_) throw std::invalid_argument("RailSubstructure: the vehicle model is required");
  if (track_.empty()) throw std::invalid_argument("RailSubstructure: the track record is empty");
}

void RailSubstructure::DeclareChannels(Recording& rec) {
  ch_.y_r = rec.Add("y_r", "m", "track lateral input");
  ch_.y_c = rec.Add("y_c", "m", "carbody lateral displacement (model)");
  ch_.y_f = rec.Add("y_f", "m", "frame lateral displacement (model)");
  ch_.v_c = rec.Add("v_c", "m/s", "carbody lateral velocity (model, true)");
  ch_.a_c = rec.Add("a_c", "m/s^2", "carbody lateral acceleration (model, true)");
  ch_.f_vehicle = rec.Add("f_vehicle", "N", "damper force held on the carbody over the step ending here: -s f_measured of the sample before (vehicle side)");
}

void RailSubstructure::Reset() {
  vehicle_->Reset();
  force_ = carbody_force_ = 0.0;
}

void RailSubstructure::Predict(Tick k) noexcept {
  const auto i = static_cast<std::size_t>(k);
  carbody_force_ = -force_;
  vehicle_->Step(track_[i], track_[i + 1], carbody_force_, carbody_force_);
}

Motion RailSubstructure::target() const noexcept {
  return {vehicle_->DamperElongation(), vehicle_->DamperElongationRate(), 0.0};
}

void RailSubstructure::Sense(std::span<double> y) const noexcept {
  y[0] = vehicle_->carbody_acceleration();
  y[1] = vehicle_->DamperElongation();
}

bool RailSubstructure::healthy() const noexcept { return std::isfinite(vehicle_->carbody_displacement()); }

void RailSubstructure::Record(Recording& rec, Tick k) const noexcept {
  const auto& st = vehicle_->state();
  const auto i = static_cast<std::size_t>(k);
  rec.Set(ch_.y_r, i < track_.size() ? track_[i] : 0.0);
  rec.Set(ch_.y_c, st.y(0));
  rec.Set(ch_.y_f, st.y(1));
  rec.Set(ch_.v_c, vehicle_->carbody_velocity());
  rec.Set(ch_.a_c, vehicle_->carbody_acceleration());
  rec.Set(ch_.f_vehicle, carbody_force_);
}

}  // namespace rths::hybrid
