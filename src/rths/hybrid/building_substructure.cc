#include "rths/hybrid/building_substructure.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace rths::hybrid {

BuildingSubstructure::BuildingSubstructure(std::unique_ptr<structures::LinearMdof> structure,
                                           std::unique_ptr<integrators::StructuralIntegrator> integrator,
                                           std::vector<double> ground_accel)
    : structure_(std::move(structure)), integrator_(std::move(integrator)), ground_accel_(std::move(ground_accel)) {
  if (!structure_ || !integrator_) throw std::invalid_argument("BuildingSubstructure: structure and integrator are required");
  if (ground_accel_.empty()) throw std::invalid_argument("BuildingSubstructure: no ground-acceleration samples");
  n_ = structure_->n();
  p_k_.setZero(n_);
  p_est_.setZero(n_);
  p_next_.setZero(n_);
  aabs_.setZero(n_);
}

void BuildingSubstructure::DeclareChannels(Recording& rec) {
  ch_.ag = rec.Add("ag", "m/s^2", "ground acceleration");
  for (int i = 0; i < n_; ++i) ch_.x.push_back(rec.Add(fmt::format("x{}", i + 1), "m", fmt::format("floor {} displacement relative to the ground", i + 1)));
  for (int i = 0; i < n_; ++i) ch_.drift.push_back(rec.Add(fmt::format("drift{}", i + 1), "m", fmt::format("inter-storey drift {}", i + 1)));
  for (int i = 0; i < n_; ++i) ch_.v.push_back(rec.Add(fmt::format("v{}", i + 1), "m/s", fmt::format("floor {} velocity relative to the ground", i + 1)));
  for (int i = 0; i < n_; ++i) ch_.aabs.push_back(rec.Add(fmt::format("aabs{}", i + 1), "m/s^2", fmt::format("floor {} absolute acceleration", i + 1)));
}

void BuildingSubstructure::Reset() {
  force_ = 0.0;
  target_ = 0.0;
  aabs_.setZero();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n_);
  structure_->Load(0.0, ground_accel_[0], p_k_);
  integrator_->Initialize(zero, zero, p_k_);
}

void BuildingSubstructure::Predict(Tick k) noexcept {
  const auto i = static_cast<std::size_t>(k);
  if (!integrator_->explicit_displacement()) {  // CR and KR-α predict from the state alone
    structure_->Load(force_, ground_accel_[i], p_k_);
    structure_->Load(force_, ground_accel_[i + 1], p_est_);
  }
  integrator_->Predict(p_k_, p_est_);
  target_ = structure_->InterfaceDisplacement(integrator_->displacement_next());
}

void BuildingSubstructure::Correct(Tick k, double force) noexcept {
  force_ = force;
  structure_->Load(force_, ground_accel_[static_cast<std::size_t>(k + 1)], p_next_);
  integrator_->Correct(p_next_);
  structure_->AbsoluteAcceleration(integrator_->x(), integrator_->v(), force_, aabs_);
}

void BuildingSubstructure::Sense(std::span<double> y) const noexcept {
  for (int i = 0; i < n_; ++i) y[static_cast<std::size_t>(i)] = aabs_(i);
  y[static_cast<std::size_t>(n_)] = structure_->InterfaceDisplacement(integrator_->x());
}

double BuildingSubstructure::response() const noexcept {
  const Eigen::VectorXd& x = integrator_->x();
  double resp = 0.0, sum = 0.0;  // the sum only tells whether every x_i is finite
  for (int i = 0; i < n_; ++i) {
    resp = std::max(resp, std::abs(x(i)));
    sum += x(i);
  }
  return std::isfinite(sum) ? resp : std::nan("");
}

void BuildingSubstructure::Record(Recording& rec, Tick k) const noexcept {
  const Eigen::VectorXd& x = integrator_->x();
  const Eigen::VectorXd& v = integrator_->v();
  // A safe ramp that begins near the end runs past the last ground sample: the ground is then
  // at rest.
  const auto i = static_cast<std::size_t>(k);
  rec.Set(ch_.ag, i < ground_accel_.size() ? ground_accel_[i] : 0.0);
  double below = 0.0;
  for (int j = 0; j < n_; ++j) {
    rec.Set(ch_.x[j], x(j));
    rec.Set(ch_.drift[j], x(j) - below);
    below = x(j);
    rec.Set(ch_.v[j], v(j));
    rec.Set(ch_.aabs[j], aabs_(j));
  }
}

}  // namespace rths::hybrid
