// rths structures: half rail-vehicle lateral model (carbody, bogie frame, wheelset), seed 003
// Eq. (19) and Fig. 11.
//
//   m_c y_c'' = −k_s (y_c − y_f) + F_sd
//   m_f y_f'' =  k_s (y_c − y_f) − F_sd − k_p (y_f − y_w)                       (seed 003 Eq. 19)
//   m_w y_w'' =  k_p (y_f − y_w) − 2 f22 y_w' / v + k_gy (y_r − y_w)
//
// y_c, y_f, y_w: lateral displacements of carbody, frame and wheelset (m); y_r: track lateral
// (alignment) irregularity (m); v: vehicle speed (m/s); f22: lateral creep coefficient (N), so
// 2 f22 / v is the creep damping on the wheelset (N s/m); k_gy: the gravitational / contact
// lateral stiffness; F_sd: the secondary lateral damper force acting on the carbody (and, in
// reaction, on the frame) — a VEHICLE-SIDE force. The skyhook desired force of Eq. (20),
// F_d = −C_sky y_c', is in this convention and on this side.
//
// The model knows no interface scale: seed 003 Sec. 4.2 scales the measured damper force ×6 "when
// input to the vehicle lateral model", and that ×6 lives in the HIL loop's interface
// (hybrid/loop_parts.h InterfaceScaling, applied by the loop once in each direction; the sign in hybrid/rail_substructure.h). A damper
// object of dampers/damper.h returns the rod force F_rod that resists its elongation; with the
// elongation d = y_c − y_f (DamperElongation()) the force on the carbody is −F_rod (then scaled).
//
// State z = [y_c, y_f, y_w, y_c', y_f', y_w']; input u = [y_r, F]; z' = A z + B u with
//   A = [0 I; −M⁻¹K −M⁻¹C],  B = [0 0; M⁻¹(k_gy e_3)  M⁻¹ (e_1 − e_2)],
//   M = diag(m_c, m_f, m_w),  C = diag(0, 0, 2 f22 / v),
//   K = [k_s −k_s 0; −k_s k_s+k_p −k_p; 0 −k_p k_p+k_gy].
// Stepping is the exact discretization with a first-order hold on u (integrators/
// exact_discretization.h): exact when y_r and F are linear over the step; passing F_next = F_k
// gives the zero-order hold of a force measured at t_k (the HIL case).
//
// Seed003RailVehicle(): the seed's values, M_c = 21582 kg, M_f = 3905 kg, M_w = 1517 kg,
// k_s = 3.5e5 N/m, k_p = 9e6 N/m, k_gy = 20e6 N/m, f22 = 9.98e6 N, v = 150 km/h.
// Undamped natural frequencies with these values (rail_vehicle_test): 0.623, 6.39, 22.5 Hz
// (carbody sway, frame, wheelset); with the creep damping the carbody mode is at 0.623 Hz with a
// damping ratio of 0.08 % — without a secondary damper the carbody is nearly undamped. Note the
// seed calls its 1.5–2 Hz sweep "close to the natural vibration frequency of the carbody"; the
// published masses and stiffnesses give 0.62 Hz.
#pragma once

#include <Eigen/Core>
#include <string_view>

#include "rths/integrators/exact_discretization.h"

namespace rths::structures {

struct RailVehicleParams {
  double carbody_mass = 21582.0;    // m_c (kg)
  double frame_mass = 3905.0;       // m_f (kg)
  double wheelset_mass = 1517.0;    // m_w (kg)
  double secondary_stiffness = 3.5e5;  // k_s (N/m)
  double primary_stiffness = 9e6;      // k_p (N/m)
  double gravity_stiffness = 20e6;     // k_gy (N/m)
  double creep_coefficient = 9.98e6;   // f22 (N)
  double speed = 150.0 / 3.6;          // v (m/s)

  // Throws rths::ConfigError naming `prefix.<field>`, its value and the allowed range: masses,
  // stiffnesses, f22 and v finite and > 0.
  void Validate(std::string_view file = {}, std::string_view prefix = "vehicle") const;
};

// Seed 003 Sec. 4.1 values at 150 km/h.
RailVehicleParams Seed003RailVehicle();

struct RailVehicleState {
  Eigen::Vector3d y = Eigen::Vector3d::Zero();    // [y_c, y_f, y_w] (m)
  Eigen::Vector3d v = Eigen::Vector3d::Zero();    // velocities (m/s)
  Eigen::Vector3d a = Eigen::Vector3d::Zero();    // accelerations (m/s^2), at the last input
};

class RailVehicleLateral {
 public:
  // dt: the step (s), > 0. Validates the parameters (ConfigError).
  RailVehicleLateral(const RailVehicleParams& params, double dt);

  // At rest, zero input.
  void Reset() noexcept;

  // Advances one step from t_k to t_k + dt with y_r and F linear between (y_r_k, F_k) and
  // (y_r_next, F_next). F is the vehicle-side force on the carbody (see the header comment).
  // Afterwards the accelerations are those at t_{k+1} for input (y_r_next, F_next).
  // Allocation-free, never throws.
  void Step(double y_r_k, double y_r_next, double f_k, double f_next) noexcept;

  const RailVehicleParams& params() const { return params_; }
  double dt() const { return disc_.h(); }
  const RailVehicleState& state() const { return state_; }
  double carbody_displacement() const { return state_.y(0); }
  double carbody_velocity() const { return state_.v(0); }
  double carbody_acceleration() const { return state_.a(0); }
  // Secondary-suspension elongation d = y_c − y_f and its rate (the damper stroke, m, m/s).
  double DamperElongation() const { return state_.y(0) - state_.y(1); }
  double DamperElongationRate() const { return state_.v(0) - state_.v(1); }

  // Model matrices (SI), for analysis and tests.
  const Eigen::Matrix3d& M() const { return m_; }
  const Eigen::Matrix3d& C() const { return c_; }
  const Eigen::Matrix3d& K() const { return k_; }
  const Eigen::MatrixXd& A() const { return a_; }  // 6 x 6
  const Eigen::MatrixXd& B() const { return b_; }  // 6 x 2, columns y_r, F
  // Undamped natural frequencies (Hz), ascending (K φ = ω² M φ), and the mode shapes in the
  // same order (columns, each scaled so that its largest |entry| is +1).
  Eigen::Vector3d NaturalFrequenciesHz() const;
  Eigen::Matrix3d ModeShapes() const;
  // Accelerations M⁻¹(B_u u − C v − K y) for a given state and input (allocation-free).
  Eigen::Vector3d Accelerations(const Eigen::Vector3d& y, const Eigen::Vector3d& v, double y_r,
                                double f) const noexcept;

 private:
  static Eigen::MatrixXd BuildA(const RailVehicleParams& p);
  static Eigen::MatrixXd BuildB(const RailVehicleParams& p);

  RailVehicleParams params_;
  Eigen::Matrix3d m_, c_, k_;
  Eigen::MatrixXd a_, b_;
  integrators::ExactDiscretization disc_;
  Eigen::VectorXd z_, u_k_, u_next_;  // preallocated
  RailVehicleState state_;
};

}  // namespace rths::structures
