// rths scenario: the real-time dynamic substructuring test of the rotor lag damper (seed 000
// Sec. 3, Fig. 4), `kind = "rotor_rtds"` — every key is documented in docs/scenarios.md.
//
// A run does, in order (seed 000 Sec. 3.1, the robust transfer-system design):
//   (a) transfer-system identification (Step 2): a sine sweep r(t) = A w(t) sin(2π (f0 t +
//       (f1 − f0) t² / (2 T))) from f0 to f1 over T (seed: 0–10 Hz, 60 s, ±5 mm; w a Tukey
//       taper of min(1 s, T/10) at both ends) is commanded to the emulated rig loaded by the specimen,
//       the LVDT records x, and the first-order model G_n(s) = g/(s + p) (Eq. 17) is fitted
//       (identification/first_order_model.h). Skipped when [compensation] gives gain and pole
//       or [identification] skip = true;
//   (b) the predicted critical delay of the loop (scenario/rotor_stability.h, seed 000 Sec. 4);
//   (b′) the crossing dwell (MeasureCrossing below): the residual delay of compensator → rig with
//       its specimen → LVDT measured at the predicted crossing frequency, before the test, in
//       every mode; a warning when it reaches the predicted critical delay;
//   (c) the RTDS test (hybrid/hybrid_test.h with the blade as its substructure, hybrid/rotor_substructure.h, and the γ blend, hybrid/gamma_blend.h) with the feed-forward inverse (s + a)/b
//       (Step 3: a = p, b = g for the nominal inverse) and the γ-compensator (Step 4).
// The Eq. (20) experiment ([scan] enabled = true): the compensator is "reduced" by increasing
// numerator and denominator keeping their ratio (seed 000 Sec. 4), (s + a)/(a g/p) for a from
// the identified pole upward (optionally followed by an added pure delay of the transfer system,
// extra_delay_ms, the continuation past no compensation at all), one RTDS test per point; the
// first point whose test the failsafe stops is the threshold. Per point: the phase lead of the
// compensator at 3.5 Hz (analysis/phase_delay.h), the residual delay against the nominal inverse
//   τ_res = lead_nominal(3.5 Hz) − lead(a)(3.5 Hz) + extra delay,
// and the same at the predicted crossing frequency ω_c of the stability prediction (the
// frequency at which the DDE's critical root crosses, scenario/rotor_stability.h), where the
// loop loses stability:
//   τ_res(ω_c) = −arg(C(iω_c) G_n(iω_c))/ω_c + extra delay,   C = (s + a)/b,  G_n = g/(s + p)
// (analysis::ResidualDelay), computed from the identified model and the compensator, not
// measured from the signals: the run's excitation is the rotor harmonics, which need not
// include ω_c (summary.json says which under `scan.residual_delay_at_crossing_source`). Per point
// the stop reason and time. scan.csv and summary.json `scan` hold them, with the predicted
// critical delay beside the threshold's τ_res.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "rths/actuators/rig_actuator.h"
#include "rths/actuators/inertia_compensation.h"
#include "rths/actuators/performance_envelope.h"
#include "rths/hybrid/gamma_blend.h"
#include "rths/hybrid/hybrid_test.h"
#include "rths/hybrid/rotor_substructure.h"
#include "rths/scenario/blade_config.h"
#include "rths/scenario/kinds.h"
#include "rths/scenario/modes.h"
#include "rths/scenario/run.h"

namespace rths::scenario {

bool IsRotorRtds(const Scenario& s);

// The transfer-system model the compensator inverts: G(s) = gain / (s + pole), 1/s units.
struct FirstOrderTs {
  double gain = 0.0, pole = 0.0;
};

struct IdentificationResult {
  bool skipped = false;
  FirstOrderTs model;                 // output-error fit
  FirstOrderTs equation_error_model;  // the stage-1 least-squares estimate
  double r_squared = 0.0, rms_error_m = 0.0;
  double f0_hz = 0, f1_hz = 0, duration_s = 0, amplitude_m = 0;
};

// Everything a rotor_rtds scenario defines, read and checked once (unknown keys and bad values
// are ConfigErrors naming the file, key and value). MakeParts builds a fresh test from it.
struct RotorRtdsSetup {
  Scenario scenario;  // with the damper models' defaults filled in
  BladeConfig blade;
  double rate_hz = 1000.0, duration_s = 20.0;
  std::string specimen_model, numerical_model;
  int specimen_substeps = 1, numerical_substeps = 1;
  std::string actuator_model;  // "rig" | "first_order_delay" | "none"
  actuators::RigActuatorParams rig;  // model = "rig" (actuators/rig_actuator.h)
  bool rig_cosimulate = true;        // the rig advances the specimen at its substep rate
  double actuator_tau_s = 1.0 / 169.3, actuator_delay_s = 0.0;  // model = "first_order_delay"
  double stroke_m = 0.07, force_N = 50e3, velocity_mps = 0.5;
  // identification
  bool identification_skip = false;
  double sweep_f0_hz = 0.0, sweep_f1_hz = 10.0, sweep_duration_s = 60.0, sweep_amplitude_m = 5e-3;
  // the crossing dwell (MeasureCrossing)
  bool crossing_check = true;
  double crossing_amplitude_m = 1e-4;
  int crossing_settle_cycles = 10, crossing_cycles = 20;
  // compensation
  std::string compensation_model;  // "first_order_inverse" | "none"
  std::optional<double> comp_gain, comp_pole;
  double comp_extra_delay_s = 0.0;  // compensation.extra_delay_ms: added to the test's command
  // instrumentation
  actuators::SensorParams lvdt;
  actuators::InertiaCompensationParams load_cell;
  bool load_cell_autotune = true;  // k_lc from a specimen-free run (else given)
  double load_cell_k_lc = 0.0;     // the k_lc used (tuned or given), kg
  hybrid::GammaRamp gamma;
  actuators::PerformanceEnvelope envelope;
  hybrid::FailsafeConfig failsafe;
  // scan
  bool scan_enabled = false;
  std::vector<double> scan_poles;        // a values (1/s)
  std::vector<double> scan_extra_delays;  // s, applied with the last a
  std::optional<double> scan_duration_s;

  // A fresh test: compensator (s + a)/b (none when a <= 0), extra pure delay of the command. The
  // loop's parts, with observers into them (valid while the parts live, also in a HybridTest).
  struct Built {
    hybrid::TestParts parts;
    hybrid::RotorSubstructure* rotor = nullptr;
    hybrid::GammaBlend* blend = nullptr;
  };
  Built MakeParts(double a, double b, double extra_delay_s = 0.0, std::optional<double> duration_s = {}) const;
};

RotorRtdsSetup ReadRotorRtds(const Scenario& s);

// `rths lab` for this kind (Kind::lab_rig): the emulated rig, specimen and sensors.
LabRig RotorRtdsLabRig(const Scenario& s);

// Step 2: the sweep on the emulated rig loaded by the specimen and the first-order fit.
IdentificationResult IdentifyRig(const RotorRtdsSetup& setup);

// The sine dwell at the predicted crossing frequency ω_c, after the identification and before the
// test ([identification] crossing_check): the target z(t) = A w(t) sin(ω_c t) (w a raised-cosine
// ramp over the first half of the settling cycles, its derivative in the target velocity) goes
// through the test's own command path — the compensator (s + a)/b with the added delay, the
// emulated rig loaded by the specimen, the LVDT (identification::DriveTransferSystem, the sweep's
// loop) — with the test loop's alignment: the command of step k is computed from the target at
// t_k+1 and the LVDT sample at t_k+1 is compared with it. After the settling cycles, over an
// integer number of cycles (the nearest whole number of samples), single-bin DFTs
// (analysis::DftBin) of the measured x and of the target give H = X/Z at ω_c:
//   measured residual delay  τ_res = −arg H / ω_c   (principal value: |τ_res| < π/ω_c),
//   gain ratio |H|.
// It includes the added delay of the command and everything the first-order model misses (the
// rig's higher-order dynamics at ω_c, the hold of the command: −dt/2 for an exact inverse).
struct CrossingCheck {
  bool done = false;
  double omega_rad_s = 0, frequency_hz = 0;
  double residual_delay_s = 0, gain_ratio = 0;
  double amplitude_m = 0, duration_s = 0;
  int settle_cycles = 0, cycles = 0;
};

// The dwell above with the compensator (s + a)/b (none when a <= 0) and the added delay; not done
// (done = false) unless ω_c > 0 and finite and there is a transfer system.
CrossingCheck MeasureCrossing(const RotorRtdsSetup& setup, double a, double b, double extra_delay_s,
                              double omega_rad_s);

struct ScanPoint {
  double a = 0, b = 0, extra_delay_s = 0;
  double lead_s = 0;            // phase lead of (s + a)/b at 3.5 Hz
  double residual_delay_s = 0;  // lead_nominal − lead + extra delay (3.5 Hz)
  double residual_delay_crossing_s = 0;  // the same at the predicted ω_c (NaN: no crossing)
  std::string stop_reason;
  double stop_time_s = 0;
  double rms_error_m = 0;       // z − x over the γ = 1 part (or up to the stop)
};

struct CompensatorScan {
  std::vector<ScanPoint> points;
  int threshold = -1;  // index of the first point that tripped (-1: none)
  double crossing_rad_s = 0;  // ω_c the crossing residual delays are taken at (0: none)
};

// The Eq. (20) scan with the nominal model (gain, pole); crossing_rad_s: the predicted crossing
// frequency ω_c (0 or not finite: stable for all delays, no crossing residual delays).
CompensatorScan ScanCompensator(const RotorRtdsSetup& setup, const FirstOrderTs& nominal,
                                const std::atomic<const char*>* stop_flag = nullptr,
                                double crossing_rad_s = 0.0);

// τ_res(ω) of (s + a)/b on the nominal model g/(s + p) plus a pure delay (analysis::ResidualDelay);
// NaN unless ω > 0 and finite.
double ResidualDelayAt(double a, double b, const FirstOrderTs& nominal, double omega_rad_s,
                       double extra_delay_s = 0.0);

// Phase lead of (s + a)/b at f (s): −PhaseDelay.
double CompensatorLead(double a, double b, double f_hz = 3.5);

RunResult RunRotorRtds(const Scenario& s, const RunOptions& o);

// The kind's entry in the registry (scenario/kinds.h) besides RunRotorRtds and RotorRtdsLabRig:
// its `rths table` columns, what `rths run` prints of its summary.json, and the check of every
// key (ReadRotorRtds; throws ConfigError).
std::vector<TableColumn> RotorRtdsColumns();
std::string FormatRotorRtdsSummary(const nlohmann::json& summary);
void ValidateRotorRtds(const Scenario& s);

}  // namespace rths::scenario
