// rths hybrid: seed 000's γ-compensator (Sec. 3.1 Step 4) as the loop's force blend
// (loop_parts.h, ForceBlend).
//
// A parallel numerical damper is driven by the target interface motion (specimen side; the
// target interpolated over `substeps` substeps) and gives F_num,k+1; the force fed back is
//   F_fb,k+1 = (1 − γ) F_num,k+1 + γ F_m,k+1,
// with γ(t) = 0 for t < t_γ, (t − t_γ)/T_γ over the ramp, 1 after (GammaRamp): the test starts
// fully numerical and hands over to the specimen. Channels gamma, F_num.
#pragma once

#include <atomic>
#include <memory>

#include "rths/dampers/damper.h"
#include "rths/hybrid/loop_parts.h"

namespace rths::hybrid {

// γ(t) of seed 000 Sec. 3.1 Step 4: 0 before start_s, linear to 1 over ramp_s, 1 after.
// start_s = +inf keeps the test fully numerical; start_s = 0, ramp_s = 0 is fully physical.
struct GammaRamp {
  double start_s = 3.0;
  double ramp_s = 5.0;
  double Value(double t) const noexcept {
    if (!(t >= start_s)) return 0.0;
    if (ramp_s <= 0.0) return 1.0;
    const double g = (t - start_s) / ramp_s;
    return g < 1.0 ? g : 1.0;
  }
  // First time at which γ = 1 (+inf when never).
  double full_s() const noexcept { return start_s + (ramp_s > 0 ? ramp_s : 0.0); }
};

class GammaBlend final : public ForceBlend {
 public:
  // dt: the loop step. Throws std::invalid_argument for a null damper or substeps < 1.
  GammaBlend(std::unique_ptr<dampers::Damper> numerical_damper, int substeps, GammaRamp ramp, double dt);
  void DeclareChannels(Recording& rec) override;
  void Reset(const Motion& target0) override;
  double Blend(Tick k, double t_next, const Motion& target, double measured_force) noexcept override;
  bool healthy() const noexcept override { return damper_->healthy(); }
  void Record(Recording& rec) const noexcept override;

  // A live γ (the dashboard's `gamma`, runtime/parameters.h), read once per step: a value in
  // [0, 1] replaces the scheduled value; NaN (or anything outside [0, 1]) follows the ramp.
  // Null (the default): the ramp alone. Call before the run.
  void SetOverride(const std::atomic<double>* gamma) noexcept { override_ = gamma; }
  const GammaRamp& ramp() const { return ramp_; }
  const dampers::Damper& numerical_damper() const { return *damper_; }
  int substeps() const { return substeps_; }

 private:
  std::unique_ptr<dampers::Damper> damper_;
  int substeps_;
  GammaRamp ramp_;
  double dt_;
  const std::atomic<double>* override_ = nullptr;
  Motion previous_;  // the target of the step's start
  double f_num_ = 0.0, gamma_ = 0.0;
  int ch_gamma_ = -1, ch_f_num_ = -1;
};

}  // namespace rths::hybrid
