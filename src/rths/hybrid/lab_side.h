// rths hybrid: the lab side of a hybrid test — what sits on the far side of the lab link.
//
// One loop step of the lab takes a command (the actuator command, the target motion's velocity
// and acceleration for direct coupling, and the damper current command) and returns the
// measurements at the step's end (LVDT, actuator velocity and acceleration, load cell, the
// specimen's true force where it is known, the coil current). The numerical model, the
// compensator, the controller and the failsafe stay on the model side.
//
// Two implementations: EmulatedLab, the actuator + specimen + sensors of the scenario stepped in
// this process (virtual and realtime modes, and the rig process of `rths lab`), and the lab-link
// client (`--mode lab`), which sends the command over UDP to an `rths lab` process running an
// EmulatedLab. With a perfect link both give bit-identical feedback: the emulated lab is
// deterministic and the link carries the doubles unchanged.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

#include "rths/actuators/actuator.h"
#include "rths/actuators/sensors.h"
#include "rths/core/time.h"
#include "rths/dampers/damper.h"

namespace rths::hybrid {

struct LabCommand {
  double displacement_m = 0;     // actuator command (with direct coupling: the target displacement)
  double velocity_m_s = 0;       // target velocity (used by direct coupling only)
  double acceleration_m_s2 = 0;  // target acceleration (used by direct coupling only)
  double current_A = 0;          // damper current command
};

struct LabFeedback {
  double displacement_m = 0;     // measured actuator displacement (LVDT)
  double velocity_m_s = 0;       // actuator velocity
  double acceleration_m_s2 = 0;  // actuator acceleration
  double force_N = 0;            // measured specimen force (load cell)
  double force_true_N = 0;       // the specimen's true force (emulated specimens; NaN from a rig)
  double coil_current_A = 0;     // measured damper coil current
  double displacement_true_m = 0;  // the actuator's true displacement (emulated rigs; NaN from a rig)
};

// Channel layout of the lab link for LabCommand / LabFeedback, in member order (the names are
// the signals.h5 channel names of the same quantities).
inline constexpr std::array<std::string_view, 4> kLabCommandChannels{"xc", "vc", "ac", "i_cmd"};
inline constexpr std::array<std::string_view, 7> kLabFeedbackChannels{"xm", "vm", "am", "fm", "fd", "i_coil", "xt"};
void ToArray(const LabCommand& c, std::span<double, 4> a) noexcept;
LabCommand CommandFromArray(std::span<const double, 4> a) noexcept;
void ToArray(const LabFeedback& f, std::span<double, 7> a) noexcept;
LabFeedback FeedbackFromArray(std::span<const double, 7> a) noexcept;

enum class LabStatus : std::uint8_t {
  kOk,      // fresh feedback of this step
  kFilled,  // the reply was missing; the feedback was filled by the link's policy (hold/extrapolate)
  kLost,    // the link is lost (more consecutive misses than the policy allows): trip
};

class LabSide {
 public:
  virtual ~LabSide() = default;
  // Back to rest at t = 0.
  virtual void Reset() = 0;
  // Lab step k -> k+1 of length dt with the command; writes the feedback at t_{k+1}.
  // Real-time path: allocates nothing, takes no lock.
  virtual LabStatus Exchange(Tick k, const LabCommand& cmd, LabFeedback& fb) noexcept = 0;
  // False once the specimen's model has failed (an emulated specimen's solver); a rig cannot
  // tell, and its non-finite readings trip the failsafe instead.
  virtual bool healthy() const noexcept { return true; }
};

// The load cell in line with the specimen, whichever it is: the plain one (actuators/sensors.h)
// or seed 000's inertia-compensated one (actuators/inertia_compensation.h, Eq. 16).
class ForceSensor {
 public:
  virtual ~ForceSensor() = default;
  virtual void Reset() noexcept = 0;
  // The reading for the specimen's true force and the rod's true acceleration.
  virtual double Measure(double specimen_force, double rod_acceleration) noexcept = 0;
};

// Adapts a sensor with Reset() and Measure(force, acceleration) (LoadCell,
// InertiaCompensatedLoadCell) to ForceSensor; owns it.
template <class Sensor>
class ForceSensorOf final : public ForceSensor {
 public:
  explicit ForceSensorOf(Sensor s) : s_(std::move(s)) {}
  void Reset() noexcept override { s_.Reset(); }
  double Measure(double f, double a) noexcept override { return s_.Measure(f, a); }
  Sensor& sensor() noexcept { return s_; }

 private:
  Sensor s_;
};

// The scenario's actuator, specimen and sensors stepped in this process. Non-owning: the parts
// belong to the caller (HybridTest's TestParts, or the rig process) and must outlive it. A null
// actuator is direct coupling (the specimen sees the command's motion exactly); a null damper is
// no specimen (zero force); null sensors are ideal.
//
// Step: the actuator advances one step with the command held, loaded by the specimen's true
// force of the step's start (and its coil current); the specimen then integrates
// `damper_substeps` substeps with the achieved motion interpolated and the command's current
// held — unless `specimen_in_actuator` (seed 000's rig, actuators::RigActuator::AttachSpecimen:
// the actuator has advanced the specimen at its own substep rate); the LVDT reads the true
// displacement and the load cell the true force with the rod's true acceleration.
class EmulatedLab final : public LabSide {
 public:
  EmulatedLab(double dt, int damper_substeps, actuators::Actuator* actuator, dampers::Damper* damper,
              actuators::DisplacementSensor* lvdt, ForceSensor* load_cell, bool specimen_in_actuator = false);
  void Reset() override;
  LabStatus Exchange(Tick k, const LabCommand& cmd, LabFeedback& fb) noexcept override;
  bool healthy() const noexcept override { return damper_ == nullptr || damper_->healthy(); }
  // With direct coupling the specimen starts, at the next Reset, with this motion (the target
  // at t = 0, hybrid_test.h InitialTarget; e.g. seed 000's piston velocity from the cyclic pitch
  // of a blade at rest). Default: at rest.
  void SetInitialMotion(const Motion& m) noexcept { initial_ = m; }

 private:
  double dt_;
  int substeps_;
  actuators::Actuator* actuator_;
  dampers::Damper* damper_;
  actuators::DisplacementSensor* lvdt_;
  ForceSensor* load_cell_;
  bool specimen_in_actuator_;
  Motion specimen_motion_;  // motion imposed on the damper at t_k
  Motion initial_;
  double true_f_ = 0;
};

}  // namespace rths::hybrid
