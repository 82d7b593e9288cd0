#include "rths/hybrid/gamma_blend.h"

#include <stdexcept>

namespace rths::hybrid {

GammaBlend::GammaBlend(std::unique_ptr<dampers::Damper> numerical_damper, int substeps, GammaRamp ramp, double dt)
    : damper_(std::move(numerical_damper)), substeps_(substeps), ramp_(ramp), dt_(dt) {
  if (!damper_) throw std::invalid_argument("GammaBlend: the numerical damper is required");
  if (substeps_ < 1) throw std::invalid_argument("GammaBlend: substeps < 1");
}

void GammaBlend::DeclareChannels(Recording& rec) {
  ch_gamma_ = rec.Add("gamma", "-", "gamma-compensator blend (0 numerical, 1 physical)");
  ch_f_num_ = rec.Add("F_num", "N", "parallel numerical damper force");
}

void GammaBlend::Reset(const Motion& target0) {
  damper_->Reset();
  previous_ = target0;
  f_num_ = 0.0;
  gamma_ = ramp_.Value(0.0);
}

double GammaBlend::Blend(Tick, double t_next, const Motion& target, double measured_force) noexcept {
  Motion m0 = previous_;
  for (int j = 1; j <= substeps_; ++j) {
    const Motion m1 = Lerp(previous_, target, static_cast<double>(j) / substeps_);
    damper_->Advance(dt_ / substeps_, m0, m1, 0.0);
    m0 = m1;
  }
  f_num_ = damper_->force();
  previous_ = target;
  gamma_ = ramp_.Value(t_next);
  if (override_) {
    const double g = override_->load(std::memory_order_relaxed);
    if (g >= 0.0 && g <= 1.0) gamma_ = g;
  }
  return (1.0 - gamma_) * f_num_ + gamma_ * measured_force;
}

void GammaBlend::Record(Recording& rec) const noexcept {
  rec.Set(ch_gamma_, gamma_);
  rec.Set(ch_f_num_, f_num_);
}

}  // namespace rths::hybrid
