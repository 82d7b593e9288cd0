// rths scenario: damper characterization — the specimen alone under a prescribed motion, as in
// the identification tests of seed 000 Sec. 2.3 (3.5 Hz sinusoids at 25 and 450 mm/s peak
// velocity, force–velocity loops).
//
//   kind = "characterization"
//   rate_hz = 1000
//   [motion]
//   frequency_hz = 3.5
//   velocity_amplitude_mm_s = 450     # or amplitude_mm (one of the two)
//   cycles = 6                        # at full amplitude, after the ramp
//   ramp_cycles = 2                   # amplitude raised by a half-cosine taper (no start-up spike)
//   command = 0.0                     # damper command held (A, V or restrictor opening)
//   [damper]                          # as in every scenario
//
// x(t) = a(t) X sin(ω t), X = V/ω, a the taper; the damper integrates its substeps with the motion
// interpolated. summary.json: peaks (force_kN, force_N, velocity_mm_s, stroke_mm), the energy
// dissipated over the last full period, ∫F v dt (J), and the equivalent viscous damping
// W/(π ω X²) (N·s/m).
//
// Second layout (seed 003 Fig. 6 and 9, issue 4 contract): the motion is given at top level,
//   kind = "characterization"
//   motion = "triangular"              # or "sine"
//   amplitude_m = 0.01
//   velocity_m_s = 0.01                # or frequency_hz (exactly one); triangular: the constant
//                                      # speed (period 4X/v); sine: the peak velocity X ω
//   current_A = 0.4                    # coil current held (the damper command)
//   temperature_C = 45                 # optional; needs [damper] model = "bmm"
//   cycles = 3                         # full periods; sine also takes ramp_cycles (default 0)
//   settle_fraction = 0.5              # part of each constant-velocity segment left out
//   [damper]
//   model = "bmm"
// Triangular: x = X tri(t/T) starting at 0 upwards, T = 4X/v, reversals at T/4 + m T/2.
// summary.json adds damper.steady_force_N = mean |F| over the constant-velocity parts (each
// segment between reversals after its first settle_fraction; for a sine, the full-amplitude
// samples with |v| >= 0.9 of the peak velocity), damper.steady_force_up_N / _down_N (mean F
// over v > 0, mean −F over v < 0), and peaks.damper_force_N.
#pragma once

#include "rths/scenario/run.h"

namespace rths::scenario {

struct LabRig;  // scenario/modes.h

bool IsCharacterization(const Scenario& s);
// The test on the one loop (hybrid/hybrid_test.h) with the parts of hybrid/prescribed_motion.h,
// in any run mode (virtual, realtime, lab).
RunResult RunCharacterization(const Scenario& s, const RunOptions& o);
// `rths lab` for this kind: the specimen alone with direct coupling (the motion and the held
// command stay on the model side).
LabRig CharacterizationLabRig(const Scenario& s);
// What `rths run` prints for such a run.
std::string FormatCharacterizationSummary(const nlohmann::json& summary);

}  // namespace rths::scenario
