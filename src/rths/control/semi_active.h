// rths control: the passive and semi-active controllers of seed 002 ("Example Semi-Active
// Control Strategies for Large-Scale MR Dampers" and "Semi-Active Controllers used in this
// Study"), each a Controller returning the coil current command (A).
//
// Measurement vector y (size n+2; seed 002: 5):
//   y = [x''_abs,1..n (m/s²), d (m, damper stroke −Gᵀx, = x_1), F (N, measured damper force,
//        specimen scale, positive when it resists positive stroke rate)].
//
// PassiveController: constant current (passive-off 0 A, passive-on 2.5 A).
//
// ClippedOptimalController, Eq. (19):  i = i_max · H((f_c − F) F),
//   f_c the LQG desired damper force (lqg.h), H the Heaviside step with H(0) = 0 (so the current
//   is on only when f_c and F have the same sign and |f_c| > |F|). i_max = 2.5 A. The bang-bang
//   and force-tracking flavours differ only by the LQR force weight R.
//
// OverDrivenBackDrivenController (controllers 3 and 4):
//   * over-driving: when the clipped-optimal condition (f_c − F) F > 0 holds, the current is
//     i_od = 7.5 A (bang-bang, controller 3), or i = clamp(k_p |f_c − F|, 0, 7.5 A)
//     (force-tracking, controller 4, P control on the force error);
//   * back-driving at i_bd = −7.5 A when the clipped-optimal logic switches the current off,
//     with the seed's conditions under which it is NOT engaged or is disengaged:
//     (a) after a minimum engage time t_min, |F| starts to increase (|F| rises above its running
//         minimum since engagement by more than a tolerance) — the reversed field is building;
//         controller 3 only;
//     (b) the preceding commanded current is 0 A (no current-induced force to remove): back-
//         driving only starts on the step the current would drop from a non-zero value to 0
//         and is kept while the command stays at i_bd;
//     (c) |F| < 25 kN (seed: "measured current < 25 kN", i.e. force): not engaged, and
//         disengaged when |F| falls below it.
//   After a disengagement the command is 0 A, so (b) blocks re-engagement until the clipped-
//   optimal logic has turned the current on again.
//
// Parameter choices (physical reasoning, not fitted to seed 002 Table 1):
//   t_min = 20 ms: long enough to span the electrical lag between the −7.5 A command and the
//     start of the field collapse (current-driver slew through the coil inductance plus eddy
//     currents; tens of ms for large-scale MR dampers on a current driver), yet short against the
//     0.91 s first-mode period, so a reversed field is cut off within ~2 % of a cycle.
//   k_p = 7.5 A / 200 kN = 3.75e-5 A/N: the full over-drive current when the force error equals
//     the damper's whole nominal force range; the nominal 2.5 A level is reached at a 67 kN
//     error, a third of the range, so small tracking errors get small currents (smooth
//     tracking) and large ones get the fast over-driven rise.
//   rise tolerance = 1 kN (0.5 % of capacity), above load-cell noise, so (a) reacts to a real
//     rise, not to measurement noise.
//
// Live gains (controller.h; the names are a contract, docs/dashboard.md). Ranges keep every
// controller within the physical limits it is validated against, whatever an operator sets:
//   the current driver clamps every command to |i| <= 7.5 A (dampers/current_driver.h i_max,
//   the seed's over-/back-driving level), so every current gain ranges over [0, 7.5 A] (back-
//   driving [−7.5 A, 0]); 2 × design would be no range at all for passive-off (0 A). A range
//   is widened to hold the design value when a scenario configures one beyond it.
//   PassiveController         passive_current      A    [0, 7.5]   the constant current
//   ClippedOptimalController  max_current          A    [0, 7.5]   i_max of Eq. (19)
//                             desired_force_scale  1    [0, 3]     s in i_max · H((s f_c − F) F)
//   OverDrivenBackDriven...   over_drive_current   A    [0, 7.5]   i_od (and the P clamp)
//                             back_drive_current   A    [−7.5, 0]  i_bd (0: never back-drives)
//                             proportional_gain    A/N  [0, 10 k_p] controller 4 only
//                             force_threshold      N    [0, 200 kN] condition (c)
//                             desired_force_scale  1    [0, 3]     f_c → s f_c in every condition
//   desired_force_scale multiplies the LQG desired force, i.e. the LQR gain K (s f_c = −s K ẑ / force_scale);
//   desired_force() reports the scaled force. Up to 3: the force-tracking design's f_c mostly
//   stays within the 200 kN capacity (lqg.h), so 3 × covers "more aggressive" up to the
//   bang-bang regime (|f_c| ≫ capacity), where only the sign matters and a larger scale changes
//   nothing; 0 turns the semi-active current off (f_c = 0 ⇒ H(−F²) = 0).
//   proportional_gain up to 10 × its design value: the full 7.5 A is then reached at a 20 kN
//   force error (10 % of capacity, below the 25 kN threshold of (c)), i.e. practically bang-bang;
//   the command stays clamped to [0, i_od] at any gain. force_threshold up to the 200 kN
//   capacity: above it back-driving never engages (condition (c) with the damper's whole range).
//
// Update(): allocation-free, never throws. A measurement vector of the wrong size or with a
// non-finite entry commands 0 A, leaves the observer untouched and increments faults().
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "rths/control/controller.h"
#include "rths/control/lqg.h"

namespace rths::control {

inline constexpr double kPassiveOnCurrent = 2.5;      // A, seed 002
inline constexpr double kClippedMaxCurrent = 2.5;     // A, seed 002
inline constexpr double kOverDriveCurrent = 7.5;      // A, seed 002
inline constexpr double kBackDriveCurrent = -7.5;     // A, seed 002
inline constexpr double kBackDriveForceThreshold = 25e3;  // N, condition (c), seed 002
inline constexpr double kDamperCapacity = 200e3;      // N, nominal, seed 002
// Live-gain limits (see the header comment).
inline constexpr double kLiveCurrentLimit = 7.5;        // A, the current driver's command clamp
inline constexpr double kMaxDesiredForceScale = 3.0;    // desired_force_scale
inline constexpr double kMaxProportionalGainFactor = 10.0;  // proportional_gain / design

// Eq. (19): i_max · H((f_c − F) F), H(0) = 0.
constexpr double ClippedOptimalCurrent(double desired_force, double measured_force,
                                       double max_current) noexcept {
  return (desired_force - measured_force) * measured_force > 0.0 ? max_current : 0.0;
}

class PassiveController final : public Controller {
 public:
  PassiveController(std::string name, double current);
  std::string_view name() const override { return name_; }
  void Reset() override {}
  // The design current, or the bound passive_current.
  double Update(std::span<const double> y) noexcept override { return gains_.Value(0); }
  double desired_force() const noexcept override;
  std::span<const LiveGain> live_gains() const override { return gains_.gains(); }
  void BindGain(std::string_view gain, const std::atomic<double>* source) override { gains_.Bind(gain, source); }

 private:
  std::string name_;
  LiveGainSet gains_;  // passive_current
};

class ClippedOptimalController final : public Controller {
 public:
  ClippedOptimalController(std::string name, std::shared_ptr<const LqgDesign> design,
                           double max_current = kClippedMaxCurrent);
  std::string_view name() const override { return name_; }
  void Reset() override;
  double Update(std::span<const double> y) noexcept override;
  // s · f_c of the last Update (s = desired_force_scale, 1 unless bound).
  double desired_force() const noexcept override { return desired_; }
  std::span<const LiveGain> live_gains() const override { return gains_.gains(); }
  void BindGain(std::string_view gain, const std::atomic<double>* source) override { gains_.Bind(gain, source); }

  const LqgEstimator& estimator() const { return estimator_; }
  std::uint64_t faults() const { return faults_; }

 private:
  std::string name_;
  LqgEstimator estimator_;
  LiveGainSet gains_;  // max_current, desired_force_scale
  double desired_ = 0.0;
  std::uint64_t faults_ = 0;
};

struct OdbdParams {
  enum class Drive { kBangBang, kProportional };
  Drive drive = Drive::kBangBang;
  double over_drive_current = kOverDriveCurrent;  // A, > 0
  double back_drive_current = kBackDriveCurrent;  // A, < 0
  double force_threshold = kBackDriveForceThreshold;  // N, condition (c)
  bool rise_condition = true;                    // condition (a) (false for controller 4)
  double min_engage_time = 0.020;                // s, condition (a)
  double rise_tolerance = 1e3;                   // N, condition (a)
  double proportional_gain = kOverDriveCurrent / kDamperCapacity;  // A/N, kProportional

  // Controller 3 (bang-bang drive, all three conditions) and controller 4 (P drive, no (a)).
  static OdbdParams BangBang();
  static OdbdParams ForceTracking();
};

class OverDrivenBackDrivenController final : public Controller {
 public:
  // Throws rths::ConfigError on non-physical parameters.
  OverDrivenBackDrivenController(std::string name, std::shared_ptr<const LqgDesign> design,
                                 OdbdParams params);
  std::string_view name() const override { return name_; }
  void Reset() override;
  double Update(std::span<const double> y) noexcept override;
  // s · f_c of the last Update (s = desired_force_scale, 1 unless bound).
  double desired_force() const noexcept override { return desired_; }
  // over_drive_current, back_drive_current, force_threshold, [proportional_gain (controller 4)],
  // desired_force_scale.
  std::span<const LiveGain> live_gains() const override { return gains_.gains(); }
  void BindGain(std::string_view gain, const std::atomic<double>* source) override { gains_.Bind(gain, source); }

  // The pure switching logic of one step, from the desired (already scaled) and measured
  // damper forces (N), with the live i_od, i_bd, k_p and threshold read once; Update() =
  // estimator + desired_force_scale + Step(). Public so the conditions can be exercised by
  // scripted force sequences.
  double Step(double desired_force, double measured_force) noexcept;

  bool back_driving() const { return back_driving_; }
  const LqgEstimator& estimator() const { return estimator_; }
  // The configured (design) parameters; the live values are live_gains() / their sources.
  const OdbdParams& params() const { return params_; }
  std::uint64_t faults() const { return faults_; }

 private:
  std::string name_;
  LqgEstimator estimator_;
  OdbdParams params_;
  LiveGainSet gains_;
  // Indices into gains_ (kProportionalGain only with Drive::kProportional, else -1).
  int over_drive_index_ = 0, back_drive_index_ = 0, threshold_index_ = 0, gain_index_ = -1, scale_index_ = 0;
  std::int64_t min_engage_steps_;
  double desired_ = 0.0;
  double previous_command_ = 0.0;
  bool back_driving_ = false;
  std::int64_t engaged_steps_ = 0;
  double min_abs_force_ = 0.0;
  std::uint64_t faults_ = 0;
};

}  // namespace rths::control
