// rths control: semi-active controllers, from measurements to a damper command (coil current).
//
// Measurements are given in SI as a fixed-size vector laid out by the controller's design (for
// the seed-002 building: absolute accelerations of floors 1-3 in m/s^2, first-floor
// displacement in m, and the measured damper force in N at the specimen's own scale, before the
// interface scaling). Update() is called once per loop step and returns the current command
// (A) to apply over the next step. Allocation-free, never throws.
//
// Live gains. A controller may name some of its gains as live: each has a name, unit,
// description, design value and allowed range [min, max] (live_gains()), and can be bound at
// configure time to a `const std::atomic<double>*` that another thread (an operator console,
// the dashboard through runtime::ParameterRegistry) stores into while the test runs
// (BindGain()). Update() loads every bound source once, with memory_order_relaxed (a plain
// load on x86-64 and ARMv8: no lock, no fence); an unbound gain is its design value, so a
// controller nobody binds computes exactly what it computed before gains were live. A loaded
// value outside [min, max] is clamped to it and a NaN reads as the design value (the registry
// already refuses both; the clamp keeps the controller within its physical limits whatever
// the source). The ranges are each controller's own (semi_active.h); names are a published
// contract (docs/dashboard.md).
#pragma once

#include <atomic>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace rths::control {

// One live-tunable gain of a controller.
struct LiveGain {
  std::string name;         // e.g. "max_current"; a contract once published
  std::string unit;         // "A", "A/N", "N", "1"
  std::string description;  // one line, for the operator
  double design = 0.0;      // the value used while unbound (the controller's configured value)
  double min = 0.0;         // allowed range, inclusive; min <= design <= max
  double max = 0.0;
};

// A controller's live gains and their bound sources (configure-time storage; Value() is
// allocation-free and lock-free).
class LiveGainSet {
 public:
  LiveGainSet() = default;
  // `owner` names the controller in error messages. Throws std::invalid_argument for an empty
  // or duplicate name or a range that does not hold the design value.
  LiveGainSet(std::string owner, std::vector<LiveGain> gains);

  std::span<const LiveGain> gains() const { return gains_; }
  // Binds gain `name` to `source` (nullptr: back to the design value). Configure time only.
  // Throws std::invalid_argument naming the controller, the gain and the gains it has.
  void Bind(std::string_view name, const std::atomic<double>* source);
  bool bound(std::size_t i) const { return sources_[i] != nullptr; }

  // Gain i now: its bound source loaded once (relaxed), clamped to [min, max], NaN → design;
  // the design value when unbound.
  double Value(std::size_t i) const noexcept {
    const std::atomic<double>* s = sources_[i];
    const LiveGain& g = gains_[i];
    if (s == nullptr) return g.design;
    const double v = s->load(std::memory_order_relaxed);
    if (v != v) return g.design;  // NaN
    return v < g.min ? g.min : (v > g.max ? g.max : v);
  }

 private:
  std::string owner_;
  std::vector<LiveGain> gains_;
  std::vector<const std::atomic<double>*> sources_;
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string_view name() const = 0;
  virtual void Reset() = 0;
  // y: measurements at t_k. Returns the command for [t_k, t_{k+1}).
  virtual double Update(std::span<const double> y) noexcept = 0;
  // The controller's desired damper force at the last Update (N, specimen scale); NaN when the
  // controller has none (passive).
  virtual double desired_force() const noexcept = 0;

  // The gains that may be changed while the controller runs (none by default).
  virtual std::span<const LiveGain> live_gains() const { return {}; }
  // Binds live gain `name` to `source` (nullptr: unbind, back to the design value), configure
  // time only; Update() then reads it once per call. Throws std::invalid_argument for a name
  // the controller does not have (the message lists the ones it has).
  virtual void BindGain(std::string_view name, const std::atomic<double>* source);
};

}  // namespace rths::control
