#include "rths/runtime/parameters.h"

#include <fmt/format.h>

#include <stdexcept>

namespace rths::runtime {

const std::atomic<double>* ParameterRegistry::Add(std::string name, std::string unit, std::string description,
                                                  double initial, double min, double max, bool allow_nan) {
  if (name.empty()) throw std::invalid_argument("parameter: empty name");
  if (Find(name)) throw std::invalid_argument(fmt::format("parameter {}: declared twice", name));
  if (!(min <= max)) throw std::invalid_argument(fmt::format("parameter {}: min {} > max {}", name, min, max));
  if (std::isnan(initial) ? !allow_nan : !(initial >= min && initial <= max))
    throw std::invalid_argument(
        fmt::format("parameter {}: initial value {} outside [{}, {}]", name, initial, min, max));
  Parameter& p = params_.emplace_back();
  p.name = std::move(name);
  p.unit = std::move(unit);
  p.description = std::move(description);
  p.min = min;
  p.max = max;
  p.initial = initial;
  p.allow_nan = allow_nan;
  p.value.store(initial);
  return &p.value;
}

const ParameterRegistry::Parameter* ParameterRegistry::Find(std::string_view name) const {
  for (const auto& p : params_)
    if (p.name == name) return &p;
  return nullptr;
}

std::string ParameterRegistry::Set(std::string_view name, double value) {
  for (auto& p : params_) {
    if (p.name != name) continue;
    if (std::isnan(value) && p.allow_nan) {
      p.value.store(value, std::memory_order_relaxed);
      p.sets.fetch_add(1, std::memory_order_relaxed);
      return "";
    }
    if (!std::isfinite(value))
      return fmt::format("parameter {} = {}: not a finite number{}", p.name, value,
                         p.allow_nan ? " (or null: follow the scenario)" : "");
    if (value < p.min || value > p.max)
      return fmt::format("parameter {} = {}: outside the allowed range [{}, {}]", p.name, value, p.min, p.max);
    p.value.store(value, std::memory_order_relaxed);
    p.sets.fetch_add(1, std::memory_order_relaxed);
    return "";
  }
  std::string known;
  for (const auto& p : params_) known += (known.empty() ? "" : ", ") + p.name;
  return fmt::format("unknown parameter \"{}\" (this run has: {})", name, known.empty() ? "none" : known);
}

double ParameterRegistry::Get(std::string_view name) const {
  const Parameter* p = Find(name);
  return p ? p->value.load(std::memory_order_relaxed) : std::nan("");
}

nlohmann::json ParameterRegistry::ToJson() const {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : params_) {
    const double v = p.value.load(std::memory_order_relaxed);
    a.push_back({{"name", p.name},
                 {"unit", p.unit},
                 {"description", p.description},
                 {"min", p.min},
                 {"max", p.max},
                 {"initial", std::isnan(p.initial) ? nlohmann::json() : nlohmann::json(p.initial)},
                 {"value", std::isnan(v) ? nlohmann::json() : nlohmann::json(v)},
                 {"allow_nan", p.allow_nan},
                 {"sets", p.sets.load(std::memory_order_relaxed)}});
  }
  return a;
}

}  // namespace rths::runtime
