// rths scenario: the seed-000 rig as a scenario part, read the same way by every kind that takes
// it — the rotor RTDS test (scenario/rotor_rtds.h, its [actuator], [identification] and [gamma]
// tables) and the building's [lab.NAME] tables (scenario/build.h, actuator = "rig").
//
//   ReadRigParams  — the Instron rig's keys (actuators/rig_actuator.h, InstronRigParams() as the
//                    defaults), the rating (force, velocity) setting the piston area and valve flow;
//   ReadRigSweep   — the seed 000 Step 2 sine sweep (0–10 Hz, 60 s, ±5 mm by default);
//   IdentifyOnRig  — the sweep on the emulated rig loaded by the specimen and the first-order fit
//                    G_n(s) = g/(s + p) (seed 000 Eq. 17; identification/first_order_model.h)
//                    the feed-forward inverse (s + p)/g of Step 3 is built from;
//   ReadGammaRamp  — seed 000 Step 4's γ(t) schedule.
// Configure-time code: errors are rths::ConfigError naming file, key and value.
#pragma once

#include <string>

#include "rths/actuators/actuator.h"
#include "rths/actuators/rig_actuator.h"
#include "rths/actuators/sensors.h"
#include "rths/dampers/damper.h"
#include "rths/hybrid/gamma_blend.h"
#include "rths/identification/first_order_model.h"
#include "rths/runtime/parameters.h"
#include "rths/scenario/table_reader.h"

namespace rths::scenario {

// The rig's keys of table `t` (every key but the rating: p_db, i_per_s, d_ms, full_scale_mm,
// valves, valve_flow_lpm, valve_time_constant_ms, supply_bar, leakage_m3_per_s_pa, area_cm2,
// oil_volume_l, bulk_modulus_MPa, piston_mass_kg, yoke_mass_kg, viscous_friction_N_s_per_m,
// coulomb_friction_N, breakaway_friction_N, stribeck_velocity_mm_s, specimen_damping_N_s_per_m,
// max_substep_s, cosimulate_specimen) on InstronRigParams() with the rating force_N / velocity_mps
// and the end stops at ±stroke_m. Does not validate (RigActuatorParams::Validate, when in use) and
// does not check for unknown keys.
struct RigConfig {
  actuators::RigActuatorParams params;
  bool cosimulate = true;  // the rig advances the specimen at its substep rate
};
RigConfig ReadRigParams(TableReader& t, double stroke_m, double force_N, double velocity_mps);

// The sine sweep of seed 000 Step 2 (keys skip, f0_hz, f1_hz, duration_s, amplitude_mm; the
// Tukey taper is min(1 s, D/10)). Does not check for unknown keys.
struct RigSweep {
  bool skip = false;
  double f0_hz = 0.0, f1_hz = 10.0, duration_s = 60.0, amplitude_m = 5e-3;
  identification::SineSweepSpec Spec() const;
};
RigSweep ReadRigSweep(TableReader& t, double rate_hz);

// The sweep on `actuator` loaded by `specimen` (null: unloaded), measured by `lvdt` (null: ideal),
// and the first-order fit. `file`, `prefix`: where the sweep's keys live, for the errors.
identification::FirstOrderFit IdentifyOnRig(const RigSweep& sweep, actuators::Actuator& actuator,
                                            dampers::Damper* specimen, actuators::DisplacementSensor* lvdt,
                                            double rate_hz, const std::string& file, const std::string& prefix);

// [gamma] start_s, ramp_s (defaults from `defaults`); checks for unknown keys.
hybrid::GammaRamp ReadGammaRamp(TableReader t, const hybrid::GammaRamp& defaults);

// The live view's `gamma` (runtime/parameters.h): NaN (the initial value) follows the ramp, a
// value in [0, 1] replaces it (hybrid::GammaBlend::SetOverride).
void DeclareLiveGamma(hybrid::GammaBlend& blend, runtime::ParameterRegistry& params);

}  // namespace rths::scenario
