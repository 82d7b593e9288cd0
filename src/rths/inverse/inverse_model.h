// rths inverse: the interface of an inverse damper model (seed 003, Fig. 7 and Sec. "Inverse
// model"): from what the semi-active controller wants (desired force) and what the sensors show
// (measured coil current, measured force, relative velocity) to the current command of the next
// loop step.
//
//   controller ─► F_d ─► InverseModel::Current(F_d, i_m, F_m, v) ─► i_cmd ─► current driver ─► damper
//
// Implementations: LookupTableInverse (lookup_table.h; uses F_d and v) and TfBpnnInverse
// (tf_bpnn.h; uses F_d, i_m and F_m). Both are configured for one loop step dt at construction
// and own all their state; Current() is called once per step, allocates nothing, takes no lock,
// does no I/O and never throws (non-finite inputs give i_min()). Signs: forces are on the rod,
// positive when resisting positive rod velocity (dampers/damper.h); currents in A.
#pragma once

#include <string_view>

namespace rths::inverse {

class InverseModel {
 public:
  virtual ~InverseModel() = default;

  virtual std::string_view name() const = 0;

  // Back to the initial state (empty filters).
  virtual void Reset() noexcept = 0;

  // The current command (A) in [i_min(), i_max()] for this step.
  //   desired_force    F_d (N), from the semi-active controller
  //   measured_current i_m (A), the coil current sensor
  //   measured_force   F_m (N), the load cell
  //   velocity         v (m/s), the relative damper velocity as the controller estimates it
  virtual double Current(double desired_force, double measured_current, double measured_force,
                         double velocity) noexcept = 0;

  virtual double i_min() const noexcept = 0;
  virtual double i_max() const noexcept = 0;
};

}  // namespace rths::inverse
