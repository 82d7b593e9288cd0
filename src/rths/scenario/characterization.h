// rths scenario: damper characterization — the specimen alone under a prescribed motion, as in
// the identification tests of seed 000 Sec. 2.3 (3.5 Hz sinusoids at 25 and 450 mm/s peak
// velocity, force–velocity loops) and seed 003 Fig. 6 (1 Hz, 10 mm sine) and Fig. 9 (0.01 m/s
// triangular wave). The test is the one loop (hybrid/hybrid_test.h) with the prescribed motion
// as its substructure and the held command as its semi-active chain (hybrid/prescribed_motion.h),
// so it runs in every mode (virtual, realtime, lab against `rths lab`, the dashboard).
//
//   kind = "characterization"
//   rate_hz = 1000
//   [motion]                          # the one layout: every motion key is in this table
//   type = "sine"                     # or "triangular" or "record" (default "sine")
//   frequency_hz = 3.5                # sine, triangular: exactly two of frequency_hz, the
//   velocity_amplitude_mm_s = 450     #   amplitude (amplitude_mm or amplitude_m) and the velocity
//                                     #   (velocity_amplitude_mm_s or velocity_m_s; triangular:
//                                     #   the constant speed, period 4X/v; sine: the peak X ω),
//                                     #   all in mm or all in m
//   cycles = 6                        # full periods after the ramp (default 6)
//   ramp_cycles = 2                   # sine only: half-cosine amplitude taper (default 2)
//   command = 0.0                     # damper command held (A, V or restrictor opening); or
//                                     #   current_A (the same, for an MR damper's coil current)
//   temperature_C = 45                # optional; needs [damper] model = "bmm"
//   settle_fraction = 0.5             # part of each constant-velocity segment left out
//   [damper]                          # as in every scenario
// type = "record": record (a .mat file), variable (default "x", m), and time_variable or dt_s.
// A `motion` string or a motion key at top level (the former top-level layout) is a ConfigError
// that says how to write it as a [motion] table.
//
// summary.json: peaks (force_kN, force_N, velocity_mm_s, stroke_mm), the energy dissipated over
// the last full period, ∫F v dt (J), and for a sine the equivalent viscous damping W/(π ω X²)
// (N·s/m). The `motion` block echoes the motion in the units it was given: in mm, frequency_hz,
// amplitude_mm, velocity_amplitude_mm_s, cycles, command and ramp_cycles (sine) or type =
// "triangular"; in m,
// type, amplitude_m, velocity_m_s, frequency_hz, cycles, current_A, settle_fraction and
// ramp_cycles (sine), with damper.steady_force_N = mean |F| over the constant-velocity parts
// (triangular: each segment between reversals after its first settle_fraction; sine: the
// full-amplitude samples with |v| >= 0.9 of the peak velocity), damper.steady_force_up_N /
// _down_N (mean F over v > 0, mean −F over v < 0), and for the BMM its temperature, parameter
// set and yield stress.
#pragma once

#include "rths/scenario/kinds.h"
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
// `rths table` of this kind: one line per variant (e.g. --vary motion.current_A=0,0.4,0.8) with
// the peaks, the energy per cycle, the equivalent viscous damping and the steady force of a
// constant-velocity motion (null where the motion has none).
std::vector<TableColumn> CharacterizationColumns();

}  // namespace rths::scenario
