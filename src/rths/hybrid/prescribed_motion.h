// rths hybrid: "no substructure, prescribed motion" — the characterization test of a damper alone
// (seed 000 Sec. 2.3 identification sinusoids; seed 003 Fig. 6 and 9 sine and triangular tests)
// as parts of the one loop (hybrid_test.h):
//   PrescribedMotion — the Substructure whose interface motion is a prescribed function of time
//                      with its analytic velocity and acceleration; the fed-back force is ignored
//                      (the motion does not depend on it). Channels xm, vm: the imposed motion.
//   HeldCurrent      — the SemiActive part that holds the test's damper command (A, V or
//                      restrictor opening) over the whole test. Channel i_cmd.
// With direct coupling and a unit interface scale, the loop then imposes x(t_k) on the specimen
// (its substeps on the motion interpolated between samples) and records its force.
//
// The motions, x(t) for t >= 0 (X the amplitude, f the frequency, ω = 2π f):
//   sine:       x = a(t) X sin(ω t), with the half-cosine taper a = (1 − cos(π t / t_r))/2 over
//               the first t_r = ramp_cycles / f (a = 1 after; no start-up velocity spike);
//   triangular: x = X tri(f t): 0 → X over T/4, → −X at 3T/4, → 0 at T, T = 1/f; v = ±4 X f,
//               a = 0 between the reversals (t = T/4 + m T/2);
//   record:     a displacement record (m) at times t_i, linearly interpolated; v the slope of
//               each interval, a = 0 (after the end: the last sample, with the last slope).
#pragma once

#include <atomic>
#include <vector>

#include "rths/core/motion.h"
#include "rths/core/time.h"
#include "rths/hybrid/hybrid_test.h"
#include "rths/hybrid/loop_parts.h"

namespace rths::hybrid {

struct MotionProfile {
  enum class Shape { kSine, kTriangular, kRecord };
  Shape shape = Shape::kSine;
  double frequency_hz = 1.0;
  double amplitude_m = 0.0;
  int ramp_cycles = 0;               // sine only
  std::vector<double> record_t_s;    // record only: strictly increasing, from 0
  std::vector<double> record_x_m;    // record only: same size (>= 2)

  // The motion at time t (s). No allocation.
  Motion At(double t) const noexcept;
};

class PrescribedMotion final : public Substructure {
 public:
  // Throws std::invalid_argument for a record with fewer than 2 samples or sizes that differ,
  // a non-positive frequency, or a negative amplitude.
  PrescribedMotion(MotionProfile profile, TimeBase time);
  void DeclareChannels(Recording& rec) override;
  void Reset() override { m_ = profile_.At(0.0); }
  void Predict(Tick k) noexcept override { m_ = profile_.At(time_.TimeOf(k + 1)); }
  Motion target() const noexcept override { return m_; }
  void Correct(Tick, double) noexcept override {}
  void Record(Recording& rec, Tick k) const noexcept override;
  const MotionProfile& profile() const noexcept { return profile_; }

 private:
  MotionProfile profile_;
  TimeBase time_;
  Motion m_;
  int ch_x_ = -1, ch_v_ = -1;
};

class HeldCurrent final : public SemiActive {
 public:
  explicit HeldCurrent(double command) : command_(command), current_(command) {}
  void DeclareChannels(Recording& rec) override;
  void Reset(std::span<const double>, const LabReading&) override { current_ = command_; }
  // The held command, times the live `current_scale` when one is bound.
  void Update(std::span<const double>, const LabReading&) noexcept override {
    current_ = scale_ ? command_ * scale_->load(std::memory_order_relaxed) : command_;
  }
  double lab_current() const noexcept override { return current_; }
  void Override(double current) noexcept override { command_ = current_ = current; }
  void SetCurrentScale(const std::atomic<double>* scale) noexcept override { scale_ = scale; }
  void Record(Recording& rec) const noexcept override { rec.Set(ch_, current_); }

 private:
  double command_, current_;
  const std::atomic<double>* scale_ = nullptr;
  int ch_ = -1;
};

// The loop's channel names for these parts (signals.h5; docs/scenarios.md lists them): t, xm and vm (the
// substructure's), fd, fm, i_coil (the loop's), i_cmd (the held command's); no target, command
// or safe-ramp channel (the imposed motion is the target and the command).
LoopChannels CharacterizationChannels();

}  // namespace rths::hybrid
