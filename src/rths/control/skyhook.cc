#include "rths/control/skyhook.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "rths/core/error.h"

namespace rths::control {
namespace {

Eigen::MatrixXd FilterA(const SkyhookParams& p) {
  const double w = 2.0 * M_PI * p.highpass_hz;
  if (p.highpass_order == 1) return Eigen::MatrixXd::Constant(1, 1, -w);
  Eigen::MatrixXd a(2, 2);
  a << 0.0, 1.0, -w * w, -std::sqrt(2.0) * w;
  return a;
}

Eigen::MatrixXd FilterB(const SkyhookParams& p) {
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(p.highpass_order == 1 ? 1 : 2, 1);
  b(b.rows() - 1, 0) = 1.0;
  return b;
}

const SkyhookParams& Validated(const SkyhookParams& p, double dt) {
  p.Validate();
  if (!(std::isfinite(dt) && dt > 0.0) || p.highpass_hz >= 0.5 / dt) {
    throw ConfigError::At({}, "skyhook.dt", fmt::format("{}", dt), "out of range",
                          fmt::format("finite, > 0, with highpass_hz = {} below Nyquist",
                                      p.highpass_hz));
  }
  return p;
}

}  // namespace

void SkyhookParams::Validate(std::string_view file, std::string_view prefix) const {
  auto fail = [&](std::string_view field, double value, std::string_view allowed) {
    throw ConfigError::At(file, fmt::format("{}.{}", prefix, field), fmt::format("{}", value),
                          "out of range", allowed);
  };
  if (!(std::isfinite(c_sky) && c_sky >= 0.0)) fail("c_sky", c_sky, "finite and >= 0 (N s/m)");
  if (!(std::isfinite(highpass_hz) && highpass_hz > 0.0))
    fail("highpass_hz", highpass_hz, "finite and > 0 (Hz)");
  if (highpass_order != 1 && highpass_order != 2)
    fail("highpass_order", highpass_order, "1 (leaky integrator) or 2");
  if (!(std::isfinite(max_force) && max_force >= 0.0))
    fail("max_force", max_force, "finite and >= 0 (N; 0: no clamp)");
}

Skyhook::Skyhook(const SkyhookParams& params, double dt)
    : params_(Validated(params, dt)),
      disc_(FilterA(params_), FilterB(params_), dt, integrators::Hold::kFirstOrder),
      x_(Eigen::VectorXd::Zero(params_.highpass_order)),
      u_prev_(Eigen::VectorXd::Zero(1)),
      u_now_(Eigen::VectorXd::Zero(1)),
      c_out_(Eigen::RowVectorXd::Zero(params_.highpass_order)) {
  c_out_(params_.highpass_order - 1) = 1.0;  // V̂ = x (order 1) or x2 (order 2)
  Reset();
}

void Skyhook::Reset() noexcept {
  x_.setZero();
  primed_ = false;
  a_prev_ = 0.0;
  v_hat_ = 0.0;
  f_d_ = 0.0;
  rejected_ = 0;
}

double Skyhook::Update(double a_measured) noexcept {
  if (!std::isfinite(a_measured)) {
    ++rejected_;
    a_measured = a_prev_;
  }
  if (primed_) {
    u_prev_(0) = a_prev_;
    u_now_(0) = a_measured;
    disc_.Step(x_, u_prev_, u_now_);
    v_hat_ = c_out_.dot(x_);
  }
  primed_ = true;
  a_prev_ = a_measured;
  f_d_ = -c_sky() * v_hat_;
  if (params_.max_force > 0.0) f_d_ = std::clamp(f_d_, -params_.max_force, params_.max_force);
  return f_d_;
}

std::complex<double> Skyhook::VelocityResponse(double f_hz) const {
  const std::complex<double> s(0.0, 2.0 * M_PI * f_hz);
  const double w = 2.0 * M_PI * params_.highpass_hz;
  if (params_.highpass_order == 1) return s / (s + w);
  return s * s / (s * s + std::sqrt(2.0) * w * s + w * w);
}

}  // namespace rths::control
