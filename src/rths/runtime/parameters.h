// rths runtime: named run-time parameters that a non-real-time thread (the dashboard, an
// operator console) changes while the step thread reads them, without locks.
//
// Each parameter is one std::atomic<double> at a stable address, declared at configure time
// with its name, unit, description, allowed range [min, max] and initial value. The step path
// holds the parameter's `const std::atomic<double>*` and reads it once per step
// (load(memory_order_relaxed): a plain load on x86-64 and ARMv8, lock-free, never blocking);
// Set from another thread validates the value and stores it. A NaN value may be allowed
// (allow_nan) to mean "not set: follow the scenario's schedule" (e.g. γ of rotor_rtds).
//
// The registry itself is not synchronized: declare every parameter before the run starts, then
// only Set / Get / ToJson (which touch the atomics alone) while it runs.
#pragma once

#include <atomic>
#include <cmath>
#include <cstdint>
#include <deque>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace rths::runtime {

class ParameterRegistry {
 public:
  struct Parameter {
    std::string name, unit, description;
    double min = 0, max = 0, initial = 0;
    bool allow_nan = false;
    std::atomic<double> value{0.0};
    std::atomic<std::uint64_t> sets{0};  // accepted Set calls (a value set and set back counts 2)
  };

  // Declares a parameter (configure time). Throws std::invalid_argument for a duplicate or empty
  // name, min > max, or an initial value outside [min, max] (NaN only with allow_nan).
  const std::atomic<double>* Add(std::string name, std::string unit, std::string description, double initial,
                                 double min, double max, bool allow_nan = false);

  // Any thread. Sets a parameter; returns "" on success, otherwise why not (naming the parameter
  // and the value: unknown name, not finite, outside [min, max]); nothing changes then.
  std::string Set(std::string_view name, double value);
  // Any thread; NaN for an unknown name.
  double Get(std::string_view name) const;
  const Parameter* Find(std::string_view name) const;

  bool empty() const { return params_.empty(); }
  std::size_t size() const { return params_.size(); }
  // [{"name","unit","description","min","max","initial","value" (null for NaN),"allow_nan","sets"}]
  nlohmann::json ToJson() const;

 private:
  std::deque<Parameter> params_;  // deque: stable addresses as parameters are added
};

}  // namespace rths::runtime
