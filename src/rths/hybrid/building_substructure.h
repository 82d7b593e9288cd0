// rths hybrid: the building of seed 002 as a numerical substructure — a linear MDOF structure
// (structures/linear_mdof.h) under a ground-acceleration record, stepped by a structural
// integrator (integrators/structural_integrator.h) in predict/correct halves.
//
//   Predict: p_k = G f_k − M L x''_g,k and p̂_{k+1} = G f_k − M L x''_g,k+1 (schemes with an
//            explicit displacement predict from the state alone and take neither);
//   target:  the interface displacement −Gᵀ x_{k+1} (model units; the loop scales it and takes
//            the velocity and acceleration from its backward differences);
//   Correct: p_{k+1} = G f_{k+1} − M L x''_g,k+1, then the absolute floor accelerations;
//   sensors: [x''_abs (n floors), −Gᵀ x] — the measurements of seed 002's controllers, to which
//            the semi-active chain appends the measured damper force;
//   response: the largest floor displacement (NaN once not finite).
// Channels: ag, x1..n, drift1..n, v1..n, aabs1..n.
#pragma once

#include <Eigen/Dense>

#include <memory>
#include <vector>

#include "rths/hybrid/loop_parts.h"
#include "rths/integrators/structural_integrator.h"
#include "rths/structures/linear_mdof.h"

namespace rths::hybrid {

class BuildingSubstructure final : public Substructure {
 public:
  // ground_accel: m/s² at t_k, k = 0..steps. Throws std::invalid_argument for a null part.
  BuildingSubstructure(std::unique_ptr<structures::LinearMdof> structure,
                       std::unique_ptr<integrators::StructuralIntegrator> integrator, std::vector<double> ground_accel);

  void DeclareChannels(Recording& rec) override;
  void Reset() override;
  Tick excitation_steps() const noexcept override { return static_cast<Tick>(ground_accel_.size()) - 1; }
  void Predict(Tick k) noexcept override;
  Motion target() const noexcept override { return {target_, 0.0, 0.0}; }
  bool differentiate_target() const noexcept override { return true; }
  void Correct(Tick k, double force) noexcept override;
  int n_sensed() const noexcept override { return n_ + 1; }
  void Sense(std::span<double> y) const noexcept override;
  double response() const noexcept override;
  void Record(Recording& rec, Tick k) const noexcept override;

  const structures::LinearMdof& structure() const { return *structure_; }
  const integrators::StructuralIntegrator& integrator() const { return *integrator_; }
  const std::vector<double>& ground_accel() const { return ground_accel_; }
  const Eigen::VectorXd& absolute_acceleration() const { return aabs_; }

 private:
  std::unique_ptr<structures::LinearMdof> structure_;
  std::unique_ptr<integrators::StructuralIntegrator> integrator_;
  std::vector<double> ground_accel_;
  int n_ = 0;
  double force_ = 0.0;   // model-side interface force held over the step
  double target_ = 0.0;  // interface displacement at t_{k+1} after Predict
  Eigen::VectorXd p_k_, p_est_, p_next_, aabs_;
  struct Channels {
    int ag = -1;
    std::vector<int> x, drift, v, aabs;
  } ch_{};
};

}  // namespace rths::hybrid
