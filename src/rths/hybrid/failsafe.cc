#include "rths/hybrid/failsafe.h"

#include <algorithm>
#include <cmath>

namespace rths::hybrid {

std::string_view TripReason(Trip t) {
  switch (t) {
    case Trip::kNone: return "";
    case Trip::kStroke: return "failsafe:stroke";
    case Trip::kVelocity: return "failsafe:velocity";
    case Trip::kForce: return "failsafe:force";
    case Trip::kEnvelope: return "failsafe:envelope";
    case Trip::kResponse: return "failsafe:response";
    case Trip::kNonFinite: return "failsafe:nonfinite";
    case Trip::kInstability: return "failsafe:instability";
  }
  return "";
}

Failsafe::Failsafe(const FailsafeConfig& c, double dt) : c_(c) {
  c_.growth_windows = std::max(1, c_.growth_windows);
  c_.growth_factor = std::max(1.0 + 1e-9, c_.growth_factor);
  window_steps_ = std::max<std::int64_t>(1, std::llround(c.window_s / dt));
  Reset();
}

void Failsafe::Reset() {
  in_window_ = 0;
  error_ = {c_.error_floor_m, 0, -1, 0};
  response_ = {c_.response_floor_m, 0, -1, 0};
}

bool Failsafe::GrowthWatch::EndWindow(double factor, int need) noexcept {
  bool grew = previous > 0 && current >= floor && current >= factor * previous;
  growing = grew ? growing + 1 : 0;
  previous = current;
  current = 0;
  return growing >= need;
}

Trip Failsafe::Check(double ax, double av, double f, double err, double resp) noexcept {
  if (!std::isfinite(ax) || !std::isfinite(av) || !std::isfinite(f) || !std::isfinite(err) ||
      !std::isfinite(resp))
    return Trip::kNonFinite;
  if (std::abs(ax) > c_.stroke_m) return Trip::kStroke;
  if (std::abs(av) > c_.velocity_mps) return Trip::kVelocity;
  if (std::abs(f) > c_.force_N) return Trip::kForce;
  if (std::isfinite(c_.envelope_force_N) && std::isfinite(c_.envelope_velocity_mps)) {
    const double r = av / c_.envelope_velocity_mps;
    if (std::abs(f) / c_.envelope_force_N + r * r > c_.envelope_limit) return Trip::kEnvelope;
  }
  if (resp > c_.response_m) return Trip::kResponse;
  if (!c_.detect_instability) return Trip::kNone;
  error_.current = std::max(error_.current, std::abs(err));
  response_.current = std::max(response_.current, resp);
  if (++in_window_ >= window_steps_) {
    in_window_ = 0;
    bool e = error_.EndWindow(c_.growth_factor, c_.growth_windows);
    bool r = response_.EndWindow(c_.growth_factor, c_.growth_windows);
    if (e || r) return Trip::kInstability;
  }
  return Trip::kNone;
}

}  // namespace rths::hybrid
