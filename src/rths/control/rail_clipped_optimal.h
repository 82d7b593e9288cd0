// rths control: clipped-optimal control (seed 002 Eq. 19-26: LQG desired force + clipping) for the
// half rail-vehicle lateral model of seed 003 Eq. (19) (structures/rail_vehicle.h) with one
// semi-active damper in its secondary lateral suspension — the rail analogue of lqg.h /
// semi_active.h, for the composition "seed-003 vehicle + seed-002 200 kN tanh damper through
// the Lehigh transfer system".
//
// Sides and signs (hybrid/rail_substructure.h, hybrid/loop_parts.h InterfaceScaling): the design's control input is the VEHICLE-side
// force F_sd on the carbody (reaction on the frame), Eq. (19); the damper's rod force F_rod
// (dampers/damper.h: positive resisting the elongation d = y_c − y_f) gives F_sd = −s F_rod with
// s = force_scale (vehicle force per damper force). desired_force() and the clipping law are on
// the DAMPER side: F_rod,d = −F_d / s = K ẑ / s (hybrid/rail_substructure.h: the carbody feels −s × the rod force; InterfaceScaling::ToSpecimenForce), at specimen scale as
// controller.h requires.
//
// Design model: z = [y_c, y_f, y_w, y_c', y_f', y_w', y_r, η] — Eq. (19) augmented with a
// shaping filter of the track alignment y_r = w / ((s + ω_min)(s + ω_c)), η = y_r' + ω_min y_r,
// w white of intensity W = π k A_a ω_c² v, ω_c = v Ω_c, ω_min = 2π v / λ_max (FRA alignment
// form, excitation/track_irregularity.h): its one-sided PSD equals the FRA PSD above ω_min.
//   z' = A z + b_f F_sd + b_w w;  b_f = [0; 0; 0; 1/m_c; −1/m_f; 0; 0; 0],  b_w = e_8.
// Measurements y_meas = [a_c, d] = C_meas z + d_meas F_sd: a_c = ÿ_c = (−k_s (y_c − y_f) + F_sd)/m_c
// the carbody lateral (absolute) acceleration, d = y_c − y_f the stroke (vehicle side).
//
// Kalman filter: A P + P Aᵀ − P C_measᵀ V⁻¹ C_meas P + b_w W b_wᵀ = 0, V = diag(σ_a², σ_d²) dt
// (σ per sample at the loop period dt: a sampled white sequence of variance σ² has continuous
// intensity σ² dt); L = P C_measᵀ V⁻¹. The measured force is a known input (as in lqg.h, where
// the force channel's row of C_meas is zero). Observer ẑ' = (A − L C_meas) ẑ + L y_meas
// + (b_f − L d_meas) F_sd, discretized exactly (zero-order hold) at dt.
//
// LQR (seed 002 Eq. 26): J = ∫ q a_c² + r F_sd² dt with a_c = C_z z + D_z F_sd (C_z the first
// row of C_meas, D_z = 1/m_c), cross term kept: K = (r + q D_z²)⁻¹ (b_fᵀ P + q D_z C_z), F_d = −K ẑ.
//
// Default numbers (data/compositions/rail_mr200kn_lehigh.toml, derived by
// scripts/compositions/rail_mr200kn_scales.py; a test checks they agree):
//   s = 0.0219437: the 3σ force of the seed's skyhook (Eq. 20, C_sky = 7e4 N s/m) on the FRA
//     class-5 track at 150 km/h over the 200 kN damper's steady force at 2.5 A and its peak
//     stroke rate (225 kN, the rated force, at 0.134 m/s with stroke scale 0.504);
//   r = 3.939524e-9 1/N² (q = 1 (m/s²)⁻²): the full-state LQR then spends the skyhook's rms force;
//   σ_a = 0.005 m/s² (scenarios/rail_mr_hil.toml [sensors]); σ_d = 5.1016e-6 m: 16-bit A/D
//     quantization (seed 003 Sec. 4.2) of the Lehigh ±292 mm stroke, referred to the vehicle.
//
// Controller: RailClippedOptimalController, measurement vector (size 3, SI)
//   y = [a_c (m/s², vehicle side, the accelerometer), d (m, vehicle-side stroke y_c − y_f),
//        F (N, damper-side rod force from the load cell, specimen scale)],
// with a_c consistent with the same F (a_c = ÿ_c under the carbody force −s F). Update(y_k):
// F_rod,d from ẑ_k, i_k = i_max H((F_rod,d − F_k) F_k) (semi_active.h ClippedOptimalCurrent,
// H(0) = 0), then ẑ_{k+1} = Φ ẑ_k + Γ_y y_k. Live gains as ClippedOptimalController:
// max_current (A, [0, 7.5]) and desired_force_scale (1, [0, 3]). Allocation-free, never throws;
// a wrong-size or non-finite y commands 0 A and counts a fault.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "rths/control/care.h"
#include "rths/control/controller.h"
#include "rths/structures/rail_vehicle.h"

namespace rths::control {

// data/compositions/rail_mr200kn_lehigh.toml (scripts/compositions/rail_mr200kn_scales.py).
inline constexpr double kRailMr200kNForceScale = 0.0219437;   // s, vehicle force per damper force
inline constexpr double kRailMr200kNStrokeScale = 0.504238;   // damper stroke per vehicle stroke
inline constexpr double kRailAccelWeight = 1.0;               // q, 1/(m/s²)²
inline constexpr double kRailForceWeight = 3.939524e-09;      // r, 1/N², vehicle-side force
inline constexpr double kRailAccelerometerNoise = 0.005;      // m/s² per sample
inline constexpr double kRailStrokeNoise = 5.101607e-06;      // m per sample, vehicle side

// FRA alignment PSD constants (the defaults of excitation/track_irregularity.h, class 5).
struct FraTrackModel {
  double k = 0.25;                 // FRA constant
  double a_m2_rad_per_m = 0.0762e-4;  // A_a (m²·rad/m)
  double omega_c = 0.8245;         // Ω_c (rad/m)
  double wavelength_max = 304.8;   // λ_max (m)
};

struct RailLqgSpec {
  structures::RailVehicleParams vehicle = structures::Seed003RailVehicle();
  double force_scale = kRailMr200kNForceScale;  // s (> 0): F_sd = −s F_rod
  double accel_weight = kRailAccelWeight;       // q (> 0)
  double force_weight = kRailForceWeight;       // r (> 0)
  double accelerometer_noise = kRailAccelerometerNoise;  // σ_a (> 0)
  double stroke_noise = kRailStrokeNoise;                // σ_d (> 0)
  FraTrackModel track;
  double dt = 1e-3;  // loop period (s, > 0)
};

struct RailLqgDesign {
  static constexpr int kStates = 8;
  static constexpr int kMeasurements = 3;  // [a_c, d, F_rod]
  double dt = 0.0, force_scale = 0.0;
  double track_intensity = 0.0, omega_min = 0.0, omega_c = 0.0;  // W (m²/s³), rad/s
  Eigen::MatrixXd a;                 // 8 × 8
  Eigen::VectorXd b_f, b_w;          // 8
  Eigen::MatrixXd c_meas;            // 2 × 8: a_c, d
  Eigen::VectorXd d_meas;            // 2: the F_sd column
  Eigen::MatrixXd v_meas;            // 2 × 2 measurement noise intensity
  Eigen::RowVectorXd c_z;            // a_c row
  double d_z = 0.0;
  CareResult kalman_care, lqr_care;
  Eigen::MatrixXd kalman_gain;       // L, 8 × 2
  Eigen::RowVectorXd lqr_gain;       // K, 1 × 8 (vehicle-side force per state)
  Eigen::MatrixXd observer_a;        // A − L C_meas
  Eigen::MatrixXd observer_b;        // [L, b_f − L d_meas], 8 × 3, inputs [a_c, d, F_sd]
  Eigen::MatrixXd phi, gamma;        // exact ZOH of (observer_a, observer_b)
  Eigen::MatrixXd gamma_y;           // 8 × 3 acting on y = [a_c, d, F_rod] (F_sd = −s F_rod)
};

// Throws rths::ConfigError (key names the input) on non-physical input or a Riccati failure.
RailLqgDesign DesignRailLqg(const RailLqgSpec& spec);

class RailClippedOptimalController final : public Controller {
 public:
  RailClippedOptimalController(std::string name, std::shared_ptr<const RailLqgDesign> design,
                               double max_current);
  std::string_view name() const override { return name_; }
  void Reset() override;
  double Update(std::span<const double> y) noexcept override;
  // Damper-side desired rod force of the last Update, times desired_force_scale (N).
  double desired_force() const noexcept override { return desired_; }
  std::span<const LiveGain> live_gains() const override { return gains_.gains(); }
  void BindGain(std::string_view gain, const std::atomic<double>* source) override { gains_.Bind(gain, source); }

  // Vehicle-side desired carbody force −K ẑ_k from the current estimate (N).
  double DesiredVehicleForce() const noexcept { return -design_->lqr_gain.dot(zhat_); }
  const Eigen::VectorXd& state() const noexcept { return zhat_; }
  const RailLqgDesign& design() const noexcept { return *design_; }
  std::uint64_t faults() const { return faults_; }

 private:
  std::string name_;
  std::shared_ptr<const RailLqgDesign> design_;
  LiveGainSet gains_;  // max_current, desired_force_scale
  Eigen::VectorXd zhat_, next_;
  double desired_ = 0.0;
  std::uint64_t faults_ = 0;
};

// The clipped-optimal controller for vehicle `spec.vehicle` (i_max = 2.5 A, seed 002 controllers
// 1-2). Throws rths::ConfigError as DesignRailLqg, or for max_current not finite and > 0.
std::unique_ptr<Controller> MakeRailClippedOptimal(const RailLqgSpec& spec = {},
                                                   double max_current = 2.5,
                                                   std::string name = "rail_clipped_optimal");

}  // namespace rths::control
