#include "rths/compensation/first_order_inverse.h"

#include <cmath>
#include <numbers>
#include <string>

#include "rths/core/error.h"

namespace rths::compensation {

FirstOrderInverse::FirstOrderInverse(identification::FirstOrderModel model) : model_(model) {
  if (!(model.gain > 0.0) || !std::isfinite(model.gain)) {
    throw ConfigError::At("", "compensation.gain", std::to_string(model.gain),
                          "first-order inverse needs a positive gain", "a finite value > 0");
  }
  if (!(model.pole >= 0.0) || !std::isfinite(model.pole)) {
    throw ConfigError::At("", "compensation.pole", std::to_string(model.pole),
                          "first-order inverse needs a non-negative pole", "a finite value >= 0");
  }
}

double FirstOrderInverse::PhaseLead(double frequency_hz) const {
  const double w = 2.0 * std::numbers::pi * frequency_hz;
  if (!(w > 0.0) || !std::isfinite(w)) {
    throw ConfigError::At("", "frequency_hz", std::to_string(frequency_hz), "must be > 0");
  }
  return std::atan2(w, model_.pole) / w;
}

}  // namespace rths::compensation
