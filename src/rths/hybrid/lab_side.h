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
};

// Channel layout of the lab link for LabCommand / LabFeedback, in member order (the names are
// the signals.h5 channel names of the same quantities).
inline constexpr std::array<std::string_view, 4> kLabCommandChannels{"xc", "vc", "ac", "i_cmd"};
inline constexpr std::array<std::string_view, 6> kLabFeedbackChannels{"xm", "vm", "am", "fm", "fd", "i_coil"};
void ToArray(const LabCommand& c, std::span<double, 4> a) noexcept;
LabCommand CommandFromArray(std::span<const double, 4> a) noexcept;
void ToArray(const LabFeedback& f, std::span<double, 6> a) noexcept;
LabFeedback FeedbackFromArray(std::span<const double, 6> a) noexcept;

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
};

// The scenario's actuator, specimen and sensors stepped in this process. Non-owning: the parts
// belong to the caller (HybridTest's TestParts, or the rig process) and must outlive it. A null
// actuator is direct coupling (the specimen sees the command's motion exactly); a null damper is
// no specimen (zero force); null sensors are ideal.
class EmulatedLab final : public LabSide {
 public:
  EmulatedLab(double dt, int damper_substeps, actuators::Actuator* actuator, dampers::Damper* damper,
              actuators::DisplacementSensor* lvdt, actuators::LoadCell* load_cell);
  void Reset() override;
  LabStatus Exchange(Tick k, const LabCommand& cmd, LabFeedback& fb) noexcept override;

 private:
  double dt_;
  int substeps_;
  actuators::Actuator* actuator_;
  dampers::Damper* damper_;
  actuators::DisplacementSensor* lvdt_;
  actuators::LoadCell* load_cell_;
  Motion specimen_motion_;  // motion imposed on the damper at t_k
  double true_f_ = 0;
};

}  // namespace rths::hybrid
