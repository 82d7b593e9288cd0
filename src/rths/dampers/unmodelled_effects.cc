#include "rths/dampers/unmodelled_effects.h"

#include <fmt/format.h>

#include <cmath>

#include "rths/core/error.h"

namespace rths::dampers {

void UnmodelledEffects::Validate(std::string_view file, std::string_view prefix) const {
  auto key = [&](const char* k) { return fmt::format("{}.{}", prefix, k); };
  auto bad = [&](const char* k, double v, const char* what) {
    throw ConfigError::At(file, key(k), fmt::format("{}", v), what);
  };
  if (!(field_lag_s >= 0) || !std::isfinite(field_lag_s)) bad("field_lag_s", field_lag_s, "must be finite and >= 0 (s)");
  if (!(dahl_stiffness >= 0) || !std::isfinite(dahl_stiffness))
    bad("dahl_stiffness", dahl_stiffness, "must be finite and >= 0 (N/m)");
  if (dahl_stiffness > 0 && !(dahl_force > 0 && std::isfinite(dahl_force)))
    bad("dahl_force", dahl_force, "must be finite and > 0 (N) when dahl_stiffness > 0");
  if (!(moving_mass_kg >= 0) || !std::isfinite(moving_mass_kg))
    bad("moving_mass_kg", moving_mass_kg, "must be finite and >= 0 (kg)");
  if (substeps < 1 || substeps > 4096) bad("substeps", substeps, "must be an integer in [1, 4096]");
}

WithUnmodelledEffects::WithUnmodelledEffects(std::unique_ptr<Damper> base, const UnmodelledEffects& e)
    : base_(std::move(base)), e_(e) {
  if (!base_) throw ConfigError("WithUnmodelledEffects: no base damper");
  e_.Validate();
  name_ = fmt::format("{}+unmodelled", base_->name());
}

void WithUnmodelledEffects::Reset() {
  base_->Reset();
  u_f_ = f_d_ = force_ = 0.0;
  healthy_ = true;
}

void WithUnmodelledEffects::Advance(double h, const Motion& m0, const Motion& m1, double command) noexcept {
  const int n = e_.substeps;
  const double hs = h / n;
  const double lag = e_.field_lag_s > 0 ? std::exp(-hs / e_.field_lag_s) : 0.0;
  for (int j = 0; j < n; ++j) {
    const Motion a = Lerp(m0, m1, static_cast<double>(j) / n), b = Lerp(m0, m1, static_cast<double>(j + 1) / n);
    // Field lag: u_f relaxes to the command, exactly for the held command (the base sees the
    // substep's mean field command).
    const double u_start = u_f_;
    u_f_ = command + (u_f_ - command) * lag;
    const double u_mean = e_.field_lag_s > 0
                              ? command + (u_start - command) * (e_.field_lag_s / hs) * (1.0 - lag)
                              : command;
    base_->Advance(hs, a, b, u_mean);
    // Dahl friction at the mid-point velocity.
    if (e_.dahl_stiffness > 0) {
      const double v = 0.5 * (a.v + b.v);
      const double rate = e_.dahl_stiffness * std::abs(v) / e_.dahl_force;
      if (rate > 0) {
        const double target = std::copysign(e_.dahl_force, v);
        f_d_ = target + (f_d_ - target) * std::exp(-rate * hs);
      }
    }
  }
  force_ = base_->force() + f_d_ + e_.moving_mass_kg * m1.a;
  healthy_ = std::isfinite(force_) && std::isfinite(u_f_);
}

}  // namespace rths::dampers
