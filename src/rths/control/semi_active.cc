#include "rths/control/semi_active.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "rths/core/error.h"

namespace rths::control {
namespace {

// True when y has the controller's size and only finite entries.
bool Valid(std::span<const double> y, std::size_t size) noexcept {
  if (y.size() != size) return false;
  for (double v : y) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

[[noreturn]] void Bad(std::string_view name, std::string_view key, double value,
                      std::string_view problem) {
  throw ConfigError::At(std::string("control/") + std::string(name), key, std::to_string(value),
                        problem);
}

LiveGain ScaleGain() {
  return {"desired_force_scale", "1",
          "multiplier on the LQG desired damper force f_c, i.e. on the LQR gain (1: as designed; 0: current off)",
          1.0, 0.0, kMaxDesiredForceScale};
}

}  // namespace

PassiveController::PassiveController(std::string name, double current) : name_(std::move(name)) {
  if (!std::isfinite(current)) Bad(name_, "current", current, "must be finite (A)");
  gains_ = LiveGainSet(name_, {{"passive_current", "A", "the constant coil current of the passive controller",
                                current, std::min(0.0, current), std::max(kLiveCurrentLimit, current)}});
}

double PassiveController::desired_force() const noexcept {
  return std::numeric_limits<double>::quiet_NaN();
}

ClippedOptimalController::ClippedOptimalController(std::string name,
                                                   std::shared_ptr<const LqgDesign> design,
                                                   double max_current)
    : name_(std::move(name)), estimator_(std::move(design)) {
  if (!(max_current > 0.0) || !std::isfinite(max_current)) {
    Bad(name_, "max_current", max_current, "must be finite and > 0 A");
  }
  gains_ = LiveGainSet(name_, {{"max_current", "A", "i_max of Eq. (19): the current when the clipped-optimal condition holds",
                                max_current, 0.0, std::max(kLiveCurrentLimit, max_current)},
                               ScaleGain()});
}

void ClippedOptimalController::Reset() {
  estimator_.Reset();
  desired_ = 0.0;
  faults_ = 0;
}

double ClippedOptimalController::Update(std::span<const double> y) noexcept {
  const std::size_t ny = estimator_.measurement_size();
  if (!Valid(y, ny)) {
    ++faults_;
    return 0.0;
  }
  const double max_current = gains_.Value(0);
  desired_ = gains_.Value(1) * estimator_.DesiredDamperForce();
  const double command = ClippedOptimalCurrent(desired_, y[ny - 1], max_current);
  estimator_.Advance(y);
  return command;
}

OdbdParams OdbdParams::BangBang() {
  OdbdParams p;
  p.drive = Drive::kBangBang;
  p.rise_condition = true;
  return p;
}

OdbdParams OdbdParams::ForceTracking() {
  OdbdParams p;
  p.drive = Drive::kProportional;
  p.rise_condition = false;
  return p;
}

OverDrivenBackDrivenController::OverDrivenBackDrivenController(
    std::string name, std::shared_ptr<const LqgDesign> design, OdbdParams params)
    : name_(std::move(name)), estimator_(std::move(design)), params_(params) {
  const auto& p = params_;
  if (!(p.over_drive_current > 0.0) || !std::isfinite(p.over_drive_current)) {
    Bad(name_, "over_drive_current", p.over_drive_current, "must be finite and > 0 A");
  }
  if (!(p.back_drive_current < 0.0) || !std::isfinite(p.back_drive_current)) {
    Bad(name_, "back_drive_current", p.back_drive_current, "must be finite and < 0 A");
  }
  if (!(p.force_threshold >= 0.0) || !std::isfinite(p.force_threshold)) {
    Bad(name_, "force_threshold", p.force_threshold, "must be finite and >= 0 N");
  }
  if (!(p.min_engage_time >= 0.0) || !std::isfinite(p.min_engage_time)) {
    Bad(name_, "min_engage_time", p.min_engage_time, "must be finite and >= 0 s");
  }
  if (!(p.rise_tolerance >= 0.0) || !std::isfinite(p.rise_tolerance)) {
    Bad(name_, "rise_tolerance", p.rise_tolerance, "must be finite and >= 0 N");
  }
  if (p.drive == OdbdParams::Drive::kProportional &&
      (!(p.proportional_gain > 0.0) || !std::isfinite(p.proportional_gain))) {
    Bad(name_, "proportional_gain", p.proportional_gain, "must be finite and > 0 A/N");
  }
  std::vector<LiveGain> g;
  over_drive_index_ = static_cast<int>(g.size());
  g.push_back({"over_drive_current", "A", "i_od: the current while the clipped-optimal condition holds (and the P-drive clamp)",
               p.over_drive_current, 0.0, std::max(kLiveCurrentLimit, p.over_drive_current)});
  back_drive_index_ = static_cast<int>(g.size());
  g.push_back({"back_drive_current", "A", "i_bd: the reversed current that removes the field (0: no back-driving)",
               p.back_drive_current, std::min(-kLiveCurrentLimit, p.back_drive_current), 0.0});
  if (p.drive == OdbdParams::Drive::kProportional) {
    gain_index_ = static_cast<int>(g.size());
    g.push_back({"proportional_gain", "A/N", "k_p of the force-tracking drive i = clamp(k_p |f_c - F|, 0, i_od)",
                 p.proportional_gain, 0.0, kMaxProportionalGainFactor * p.proportional_gain});
  }
  threshold_index_ = static_cast<int>(g.size());
  g.push_back({"force_threshold", "N", "condition (c): no back-driving while |F| is below this force",
               p.force_threshold, 0.0, std::max(kDamperCapacity, p.force_threshold)});
  scale_index_ = static_cast<int>(g.size());
  g.push_back(ScaleGain());
  gains_ = LiveGainSet(name_, std::move(g));
  const double dt = estimator_.design().dt;
  min_engage_steps_ = static_cast<std::int64_t>(std::ceil(p.min_engage_time / dt - 1e-9));
}

void OverDrivenBackDrivenController::Reset() {
  estimator_.Reset();
  desired_ = 0.0;
  previous_command_ = 0.0;
  back_driving_ = false;
  engaged_steps_ = 0;
  min_abs_force_ = 0.0;
  faults_ = 0;
}

double OverDrivenBackDrivenController::Step(double desired_force, double measured_force) noexcept {
  // The live gains, each read once (the design values when unbound).
  const double over_drive = gains_.Value(static_cast<std::size_t>(over_drive_index_));
  const double back_drive = gains_.Value(static_cast<std::size_t>(back_drive_index_));
  const double threshold = gains_.Value(static_cast<std::size_t>(threshold_index_));
  const double abs_force = std::abs(measured_force);
  double command = 0.0;
  if ((desired_force - measured_force) * measured_force > 0.0) {
    // Clipped-optimal "on": over-drive.
    if (params_.drive == OdbdParams::Drive::kBangBang) {
      command = over_drive;
    } else {
      const double kp = gains_.Value(static_cast<std::size_t>(gain_index_));
      command = std::clamp(kp * std::abs(desired_force - measured_force), 0.0, over_drive);
    }
    back_driving_ = false;
  } else if (back_driving_) {
    // Engaged: keep back-driving unless (c) or (a) disengages.
    ++engaged_steps_;
    min_abs_force_ = std::min(min_abs_force_, abs_force);
    bool disengage = abs_force < threshold;  // (c)
    if (params_.rise_condition && engaged_steps_ >= min_engage_steps_ &&
        abs_force > min_abs_force_ + params_.rise_tolerance) {
      disengage = true;  // (a)
    }
    if (disengage) back_driving_ = false;
    command = back_driving_ ? back_drive : 0.0;
  } else if (previous_command_ != 0.0 && abs_force >= threshold) {
    // The current is being switched off from a non-zero level (b) with a large force (c).
    back_driving_ = true;
    engaged_steps_ = 0;
    min_abs_force_ = abs_force;
    command = back_drive;
  }
  previous_command_ = command;
  return command;
}

double OverDrivenBackDrivenController::Update(std::span<const double> y) noexcept {
  const std::size_t ny = estimator_.measurement_size();
  if (!Valid(y, ny)) {
    ++faults_;
    previous_command_ = 0.0;
    back_driving_ = false;
    return 0.0;
  }
  desired_ = gains_.Value(static_cast<std::size_t>(scale_index_)) * estimator_.DesiredDamperForce();
  const double command = Step(desired_, y[ny - 1]);
  estimator_.Advance(y);
  return command;
}

}  // namespace rths::control
