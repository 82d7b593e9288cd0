// rths hybrid: the parts a hybrid test is made of, behind small interfaces, and the scale between
// the model side and the specimen side of the interface.
//
// One loop (hybrid_test.h, HybridTest) steps every test in one order; what differs between the
// seeds' tests are these parts:
//   Substructure  — the numerical substructure and its excitation: the linear MDOF building under
//                   a ground motion (seed 002), the modal rotor blade in its rotating frame (seed
//                   000), the half rail vehicle on its track (seed 003); building_substructure.h,
//                   rotor_substructure.h, rail_substructure.h;
//   LabSide       — the actuator, the specimen and its sensors (lab_side.h), emulated in this
//                   process or an `rths lab` process over the lab link;
//   ForceBlend    — what is fed back from the specimen's measured force: the measured force itself
//                   (no blend, the default) or seed 000's γ blend with a parallel numerical damper
//                   (gamma_blend.h);
//   SemiActive    — the semi-active chain that sets the damper current: a controller on the
//                   substructure's sensors (seed 002's clipped-optimal and the others of
//                   control/), or seed 003's accelerometer → skyhook → inverse model → current loop
//                   (semi_active_chain.h);
//   EnvelopeMonitor — the actuator's capacity utilization against its envelope (seed 000 Fig. 9).
// Each part declares its own recording channels and records them; their step methods allocate
// nothing, take no lock, do no I/O and never throw.
#pragma once

#include <atomic>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "rths/core/motion.h"
#include "rths/core/recording.h"
#include "rths/core/time.h"

namespace rths::hybrid {

// The scale of the interface, the one place it is applied (by the loop, both ways):
//   specimen-side motion = displacement × model-side interface motion,
//   model-side force     = force × specimen-side (measured) force.
// Seed 002: displacement 0.2, force 0.5 (the damper sees a fifth of the storey drift and the
// structure gets half the damper force). Seed 000: 1:1 (the full-size damper). Seed 003: force 6
// ("the damper forces were scaled up by a factor of six when input to the vehicle lateral model").
struct InterfaceScaling {
  double displacement = 0.2;
  double force = 0.5;
  double ToSpecimenDisplacement(double model_x) const noexcept { return displacement * model_x; }
  Motion ToSpecimenMotion(const Motion& m) const noexcept {
    return {displacement * m.x, displacement * m.v, displacement * m.a};
  }
  double ToModelForce(double specimen_force) const noexcept { return force * specimen_force; }
  // A model-side force (e.g. a controller's desired force on the structure) as the specimen-side
  // force that gives it; 0 when the specimen is disconnected (force = 0).
  double ToSpecimenForce(double model_force) const noexcept { return force != 0.0 ? model_force / force : 0.0; }
};

// The numerical substructure. Forces it takes are model-side interface forces in the sense of its
// own interface (the building's G, the blade's damper line, the vehicle's damper rod); the sign of
// the force on each body is the substructure's own geometry.
class Substructure {
 public:
  virtual ~Substructure() = default;
  // Adds its channels to the recording (after the loop's "t").
  virtual void DeclareChannels(Recording& rec) = 0;
  // Back to t = 0 at rest; the fed-back force is zero.
  virtual void Reset() = 0;
  // Samples of excitation it has: a test may run at most this many steps (-1: no limit).
  virtual Tick excitation_steps() const noexcept { return -1; }
  // First half of step k -> k+1: advances the model with the force of the last Correct held
  // (or, for schemes that integrate the whole step at once, with it as the estimate of the force
  // at t_{k+1}).
  virtual void Predict(Tick k) noexcept = 0;
  // The target interface motion in model units: at t_{k+1} after Predict, at t_0 after Reset.
  virtual Motion target() const noexcept = 0;
  // True when target() gives the displacement only: the loop then takes the velocity and
  // acceleration from backward differences of the scaled displacement (the explicit RTHS
  // integrators give the displacement to second order but their velocity only to first).
  virtual bool differentiate_target() const noexcept { return false; }
  // Second half: the model-side force at t_{k+1}; it is held over the next step.
  virtual void Correct(Tick k, double force) noexcept = 0;
  // Its sensors for a semi-active controller, at the current time: writes n_sensed() values.
  virtual int n_sensed() const noexcept { return 0; }
  virtual void Sense(std::span<double> y) const noexcept { (void)y; }
  // The response the failsafe's response limit watches (m; NaN once the state is not finite).
  virtual double response() const noexcept { return 0.0; }
  virtual bool healthy() const noexcept { return true; }
  // Records its channels of the current sample (the loop commits the sample).
  virtual void Record(Recording& rec, Tick k) const noexcept = 0;
};

// What is fed back to the substructure from the specimen's measured force (specimen side).
class ForceBlend {
 public:
  virtual ~ForceBlend() = default;
  virtual void DeclareChannels(Recording& rec) = 0;
  // At t = 0 with the target interface motion of t = 0 (specimen side).
  virtual void Reset(const Motion& target0) = 0;
  // Step k -> k+1: the target motion at t_{k+1} and the measured force; returns the force to
  // feed back (specimen side).
  virtual double Blend(Tick k, double t_next, const Motion& target, double measured_force) noexcept = 0;
  virtual bool healthy() const noexcept { return true; }
  virtual void Record(Recording& rec) const noexcept = 0;
};

// What the lab returned at the current time, for the semi-active chain (specimen side).
struct LabReading {
  double displacement_m = 0, velocity_m_s = 0, force_N = 0, coil_current_A = 0;
};

// The semi-active chain: sets the damper current over the next step.
class SemiActive {
 public:
  virtual ~SemiActive() = default;
  virtual void DeclareChannels(Recording& rec) = 0;
  // At t = 0: resets the chain and computes the current for the first step from the sensors at
  // rest (y: the substructure's sensors).
  virtual void Reset(std::span<const double> y, const LabReading& lab) = 0;
  // After step k -> k+1: the current over the next step from the sensors at t_{k+1}.
  virtual void Update(std::span<const double> y, const LabReading& lab) noexcept = 0;
  // The current to command to the lab over the next step (A).
  virtual double lab_current() const noexcept = 0;
  // The safe stop's ramp sets the current (recorded as the chain's command from now on).
  virtual void Override(double current) noexcept = 0;
  // A live multiplier on the commanded current (the dashboard's `current_scale`,
  // runtime/parameters.h), read once per Update; null: none. Chains without one ignore it.
  virtual void SetCurrentScale(const std::atomic<double>* scale) noexcept { (void)scale; }
  virtual void Record(Recording& rec) const noexcept = 0;
};

}  // namespace rths::hybrid
