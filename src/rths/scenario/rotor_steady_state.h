// rths scenario: the coupled rotor–damper steady state as a test kind (seed 001 Sec. IV–V.B).
//
//   kind = "rotor_steady_state"
//   [blade]        file, forcing                        (scenario/blade_config.h)
//   [coupling]     rotor_steps_per_rev = 360, damper_substeps = 10, max_revolutions = 200,
//                  periodicity_threshold = 1e-4, extrapolation_revolutions = 6,
//                  piston_motion = "held" | "interpolated"
//   [damper]       the damper table of every scenario (model = "hydraulic_semi_active", ...)
//   [semi_active]  p1 = 0, p2 = 0, epsilon_v = 0.5, x_v_min = 0.12, harmonic = 3
//   [hub_loads]    harmonics = [5] (n/rev components reported), damper = "internal" | "couple" |
//                  "reaction" (what the damper adds to the blade root loads on the hub)
//
// Model, scheme and conventions: hybrid/rotor_steady_state.h. Every key is documented in
// docs/scenarios.md; every key is checked (unknown keys, types, ranges) with errors naming the
// file, the key and the value.
//
// summary.json: kind, stop, coupling, periodicity {converged, revolutions, residual, threshold},
// hub_loads_5rev {F_X: {cos, sin, amplitude}, F_Y, F_Z, M_X, M_Y, M_Z} (N, N m), hub_harmonics,
// J_XY (N), damper {model, peak_force_N, peak_piston_velocity_mps, peak_stroke_m, min_opening},
// semi_active {..., min_opening_analytic}, feasible, timing. signals.h5: the azimuth histories of
// the last revolution (psi, q1..q8, y_p, v_p, f_d, f_d_work, x_v, root loads, hub loads).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "rths/hybrid/rotor_steady_state.h"
#include "rths/scenario/blade_config.h"
#include "rths/scenario/run.h"

namespace rths::scenario {

// The hub loads' names in summary.json and signals.h5 (nonrotating frame, all blades).
inline constexpr const char* kHubLoadNames[] = {"F_X", "F_Y", "F_Z", "M_X", "M_Y", "M_Z"};

bool IsRotorSteadyState(const Scenario& s);

struct BuiltRotorSteadyState {
  std::unique_ptr<hybrid::RotorSteadyState> model;
  std::string damper_model;
  std::string blade_source;
  std::vector<int> hub_harmonics;  // n/rev
};

// Reads and checks every key of a rotor_steady_state scenario and builds the model.
BuiltRotorSteadyState BuildRotorSteadyState(const Scenario& s);

// The summary of a finished run (what summary.json holds, without timing).
nlohmann::json RotorSteadyStateSummary(const Scenario& s, const BuiltRotorSteadyState& b,
                                       const char* stop_reason);

// The last revolution as a recording (the signals.h5 channels).
Recording RotorSteadyStateRecording(const hybrid::RotorSteadyState& m);

RunResult RunRotorSteadyState(const Scenario& s, const RunOptions& o);
// What `rths run` prints for such a run.
std::string FormatRotorSteadyStateSummary(const nlohmann::json& summary);

}  // namespace rths::scenario
