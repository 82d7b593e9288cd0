// rths scenario: damper parameter files (TOML), e.g. data/dampers/mr200kn_tanh.toml.
//
//   model = "mr_tanh"
//   description = "..."                 # free text: provenance, identification command
//   [polynomials]                       # p(|i_f|) = a0 + a1 i + a2 i^2 + a3 i^3 + a4 i^4, SI
//   k1 = { a = [..5 numbers..], monotonicity = "non_decreasing" }   # N/m
//   c1, k2, c2, m, f0, v0 likewise (N·s/m, N/m, N·s/m, kg, N, m/s)
//   [driver]
//   i_max_A, supply_V, resistance_ohm, inductance_H, kp_V_per_A, ki_V_per_As, field_time_constant_s
//   [integration]
//   substeps, newton_max_iterations, newton_tolerance
//
// Every key is checked (unknown keys, types, ranges, monotone positive polynomials); errors name
// the file and the key.
//
// BMM parameter files (seed 003, dampers/bmm_damper.h), e.g. data/dampers/bmm_seed003_fig9.toml:
//
//   model = "bmm"
//   description = "..."                 # free text: provenance, calibration command
//   [parameters]                        # BmmParams field names, SI (Pa, m, m², m³, N, N/m, Pa·s, A)
//   friction_force = 98.5               # a field left out keeps its documented value
//   yield_stress_cubic = [a0, a1, a2, a3]   # τ1(I) = a0 + a1 I + a2 I² + a3 I³, Pa
//   ...                                 # (Seed003BmmParams); temperature_C and
//                                       # field_time_constant are operating settings, not here
//   [calibration]                       # optional provenance: checked, does not change the damper
//   method, yield_stress_scale, target_steady_force_N, steady_force_N, steady_force_up_N,
//   steady_force_down_N, current_A, velocity_m_s, amplitude_m, temperature_C, evaluations
//
// Errors name the file and the key as written ("parameters.delta"), the value and the range.
#pragma once

#include <optional>
#include <string>

#include "rths/dampers/bmm_damper.h"
#include "rths/dampers/hyperbolic_tangent.h"

namespace rths::scenario {

dampers::MrTanhParams ReadMrTanhParams(const std::string& path);
// Writes a parameter file ReadMrTanhParams reads back exactly (17 significant digits).
void WriteMrTanhParams(const std::string& path, const dampers::MrTanhParams& p,
                       const std::string& description);

// Provenance of a calibrated BMM set (the [calibration] table).
struct BmmCalibrationRecord {
  std::string method;
  double yield_stress_scale = 1.0;     // τ1 cubic = scale × the documented cubic
  double target_steady_force_N = 0.0;  // seed 003 Fig. 9: about 500 N
  double steady_force_N = 0.0;         // simulated mean |F| at the operating point
  double steady_force_up_N = 0.0, steady_force_down_N = 0.0;
  double current_A = 0.0, velocity_m_s = 0.0, amplitude_m = 0.0, temperature_C = 45.0;
  int evaluations = 0;
};

// Reads a BMM parameter file (layout above); *calibration (if given) gets the [calibration]
// table when the file has one.
dampers::BmmParams ReadBmmParams(const std::string& path,
                                 std::optional<BmmCalibrationRecord>* calibration = nullptr);
// Writes every [parameters] field so ReadBmmParams reads p back exactly (17 significant digits).
void WriteBmmParams(const std::string& path, const dampers::BmmParams& p, const std::string& description,
                    const std::optional<BmmCalibrationRecord>& calibration = std::nullopt);

}  // namespace rths::scenario
