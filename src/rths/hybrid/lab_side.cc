#include "rths/hybrid/lab_side.h"

#include <stdexcept>

#include "rths/actuators/rig_actuator.h"

namespace rths::hybrid {

void ToArray(const LabCommand& c, std::span<double, 4> a) noexcept {
  a[0] = c.displacement_m;
  a[1] = c.velocity_m_s;
  a[2] = c.acceleration_m_s2;
  a[3] = c.current_A;
}

LabCommand CommandFromArray(std::span<const double, 4> a) noexcept { return {a[0], a[1], a[2], a[3]}; }

void ToArray(const LabFeedback& f, std::span<double, 7> a) noexcept {
  a[0] = f.displacement_m;
  a[1] = f.velocity_m_s;
  a[2] = f.acceleration_m_s2;
  a[3] = f.force_N;
  a[4] = f.force_true_N;
  a[5] = f.coil_current_A;
  a[6] = f.displacement_true_m;
}

LabFeedback FeedbackFromArray(std::span<const double, 7> a) noexcept {
  return {a[0], a[1], a[2], a[3], a[4], a[5], a[6]};
}

EmulatedLab::EmulatedLab(double dt, int damper_substeps, actuators::Actuator* actuator, dampers::Damper* damper,
                         actuators::DisplacementSensor* lvdt, ForceSensor* load_cell, bool specimen_in_actuator)
    : dt_(dt), substeps_(damper_substeps < 1 ? 1 : damper_substeps), actuator_(actuator), damper_(damper),
      lvdt_(lvdt), load_cell_(load_cell), specimen_in_actuator_(specimen_in_actuator) {
  if (specimen_in_actuator_) {
    auto* rig = dynamic_cast<actuators::RigActuator*>(actuator_);
    if (!rig || !damper_) throw std::invalid_argument("EmulatedLab: specimen_in_actuator needs a RigActuator and a specimen");
    rig->AttachSpecimen(damper_);
  }
}

void EmulatedLab::Reset() {
  if (damper_) damper_->Reset();
  if (actuator_) actuator_->Reset();
  if (lvdt_) lvdt_->Reset();
  if (load_cell_) load_cell_->Reset();
  specimen_motion_ = actuator_ ? Motion{} : initial_;
  true_f_ = 0;
}

LabStatus EmulatedLab::Exchange(Tick, const LabCommand& cmd, LabFeedback& fb) noexcept {
  // Transfer system: the actuator, loaded by the specimen force of the step's start.
  Motion next_motion;
  if (actuator_) {
    actuator_->Advance(dt_, cmd.displacement_m, true_f_, damper_ ? damper_->current() : 0.0);
    next_motion = actuator_->motion();
  } else {
    next_motion = {cmd.displacement_m, cmd.velocity_m_s, cmd.acceleration_m_s2};
  }
  // Specimen: substeps with the imposed motion interpolated and the current command held (or the
  // rig has co-simulated it).
  if (specimen_in_actuator_) {
    true_f_ = damper_->force();
  } else if (damper_) {
    const double h = dt_ / substeps_;
    Motion m0 = specimen_motion_;
    for (int j = 1; j <= substeps_; ++j) {
      Motion m1 = Lerp(specimen_motion_, next_motion, static_cast<double>(j) / substeps_);
      damper_->Advance(h, m0, m1, cmd.current_A);
      m0 = m1;
    }
    true_f_ = damper_->force();
  } else {
    true_f_ = 0.0;
  }
  specimen_motion_ = next_motion;
  // Instrumentation.
  fb.displacement_m = lvdt_ ? lvdt_->Measure(next_motion.x) : next_motion.x;
  fb.velocity_m_s = next_motion.v;
  fb.acceleration_m_s2 = next_motion.a;
  fb.force_N = damper_ ? (load_cell_ ? load_cell_->Measure(true_f_, next_motion.a) : true_f_) : 0.0;
  fb.force_true_N = true_f_;
  fb.coil_current_A = damper_ ? damper_->current() : 0.0;
  fb.displacement_true_m = next_motion.x;
  return LabStatus::kOk;
}

}  // namespace rths::hybrid
