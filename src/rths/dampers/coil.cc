#include "rths/dampers/coil.h"

#include <fmt/format.h>

#include <cmath>

#include "rths/core/error.h"

namespace rths::dampers {

void CoilParams::Validate(std::string_view file, std::string_view prefix) const {
  RequireInRange(std::isfinite(resistance) && resistance > 0.0, file, prefix, "resistance",
                 resistance, "finite and > 0 (ohm)");
  RequireInRange(std::isfinite(inductance) && inductance > 0.0, file, prefix, "inductance",
                 inductance, "finite and > 0 (H)");
}

Coil::Coil(const CoilParams& params) : params_(params) { params_.Validate(); }

void Coil::Advance(double h, double voltage) noexcept {
  if (h != cached_h_) {
    cached_h_ = h;
    cached_decay_ = std::exp(-h * params_.resistance / params_.inductance);
  }
  const double i_inf = voltage / params_.resistance;
  i_ = i_inf + (i_ - i_inf) * cached_decay_;
}

void FieldLagParams::Validate(std::string_view file, std::string_view prefix) const {
  RequireInRange(std::isfinite(time_constant) && time_constant >= 0.0, file, prefix,
                 "time_constant", time_constant, "finite and >= 0 (s)");
  RequireInRange(std::isfinite(delay) && delay >= 0.0 && delay <= 1.0, file, prefix, "delay", delay,
                 "finite, >= 0 and <= 1 s");
}

FieldLag::FieldLag(const FieldLagParams& params, double dt) : params_(params) {
  params_.Validate();
  RequireInRange(std::isfinite(dt) && dt > 0.0, {}, "field_lag", "dt", dt, "finite and > 0 (s)");
  const auto steps = static_cast<std::size_t>(std::llround(params_.delay / dt));
  buffer_.assign(steps + 1, 0.0);
  if (params_.time_constant > 0.0) {
    // First-order hold: y' = (u − y)/τ with u linear over the step, exact:
    // y+ = e y + (1 − e) u_k + (1 − (1 − e) τ/h)(u_{k+1} − u_k),  e = e^{−h/τ}.
    decay_ = std::exp(-dt / params_.time_constant);
    const double g1 = 1.0 - (1.0 - decay_) * params_.time_constant / dt;
    w0_ = (1.0 - decay_) - g1;
    w1_ = g1;
  } else {
    decay_ = 0.0;
    w0_ = 0.0;
    w1_ = 1.0;
  }
  Reset();
}

void FieldLag::Reset() noexcept {
  for (double& b : buffer_) b = 0.0;
  oldest_ = 0;
  y_ = 0.0;
}

double FieldLag::Advance(double current) noexcept {
  // buffer_ holds c_{k−D} .. c_k (D = delay_steps), oldest at oldest_. The delayed input is
  // c_{k−D} at t_k and c_{k+1−D} at t_{k+1}.
  const std::size_t n = buffer_.size();
  const double u_k = buffer_[oldest_];
  buffer_[oldest_] = current;
  oldest_ = (oldest_ + 1) % n;
  const double u_next = buffer_[oldest_];
  return y_ = decay_ * y_ + w0_ * u_k + w1_ * u_next;
}

}  // namespace rths::dampers
