// rths scenario: the delay stability of a rotor-blade substructuring test predicted from its
// scenario (seed 000 Sec. 4, Eq. 18–19, extended to the coupled eight-mode blade).
//
// Linearization. The specimen damper is reduced to the two slopes of a piecewise-linear
// force–velocity line, "reading off the resultant gradients" (seed 000 Sec. 4): c1 with both
// relief valves closed, c2 with one open. The slopes are fitted to the damper model's own steady
// characteristic F(v), obtained by driving the model (any dampers::Damper) at constant piston
// speeds v_j ∈ (0, v_max] until the force is steady, then fitting the continuous two-segment line
//     F = c1 v  (v ≤ v_k),    F = c1 v_k + c2 (v − v_k)  (v > v_k)
// by least squares with the knee v_k searched over the samples and refined by golden section.
// Compressibility is ignored (a_5 = 0 in seed 000 Eq. 18), as in the seed.
//
// Delay system. With the transfer system reduced to a pure delay τ (the actuator reaches the
// numerical model's target a time τ late), the damper force is F_D(t) = c V_d(t − τ) with the
// piston speed V_d = gᵀ φ̇, g = J_Dᵀ e (structures/rotor_blade.h: Jacobian of the attachment
// point and damper axis at φ = 0), and its modal force Q = −F_D g. In physical time
// (seed 000 Eq. 1 multiplied by I_i):
//     M φ̈ + C φ̇ + K φ + Cd φ̇(t − τ) = 0,
//     M = diag(I_i),  C = diag(2 ν_i λ_i Ω I_i),  K = diag((λ_i Ω)² I_i),  Cd = c ⟨g gᵀ⟩_ψ,
// ⟨·⟩_ψ the average over the azimuth (g varies with the cyclic pitch through ψ; the variation is
// reported). Each slope gives one system; analysis::AnalyzeDelayStability gives its coupled
// critical delay (verified by the rightmost root) and the decoupled per-mode limits of seed 000
// Eq. (19). The overall prediction is the smallest coupled critical delay over the two slopes;
// the slope and the mode that set it are named.
//
// Scenario keys (all optional, table [stability]):
//   velocity_max_mm_s = 450    fit range of the steady characteristic (mm/s)
//   points = 40                velocities sampled in (0, v_max]
//   command = 0.0              damper command held while characterizing (A, V, opening)
//   c1_N_s_per_m, c2_N_s_per_m given slopes instead of the fit (both or neither)
//   azimuth_samples = 72       samples of ψ for ⟨g gᵀ⟩
//   verify = true              spectral verification of each crossing (`rths stability`)
// and the scenario's [blade] (scenario/blade_config.h) and [damper] (the specimen) tables.
// Configure/analysis time only (allocates).
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "rths/analysis/dde_stability.h"
#include "rths/dampers/damper.h"
#include "rths/scenario/blade_config.h"
#include "rths/scenario/scenario.h"
#include "rths/structures/rotor_blade.h"

namespace rths::scenario {

struct StabilityReport;  // scenario/kinds.h

struct DamperSlopes {
  double c1 = 0.0, c2 = 0.0;      // N s/m
  double knee_velocity_mps = 0.0;  // v_k (0 when the slopes were given)
  double rms_error_N = 0.0;        // of the two-segment fit
  bool fitted = true;              // false: given in the scenario
  std::vector<double> velocity_mps, force_N;  // the steady characteristic sampled
};

// Steady force–velocity characteristic of d at `points` speeds in (0, v_max] and its
// two-segment fit. d is Reset before and after each speed. With `second` (an identical copy of
// d), every second speed runs on it in another thread (the same samples: each starts from Reset).
DamperSlopes FitDamperSlopes(dampers::Damper& d, double v_max, int points, double command = 0.0,
                             dampers::Damper* second = nullptr);

// The delay system of the blade with the damper linearized as slope c (N s/m).
analysis::DelaySystem BladeDamperDelaySystem(const structures::RotorBlade& blade, double c,
                                             int azimuth_samples = 72);

struct RotorStabilityPrediction {
  BladeConfig blade;
  std::string damper_model;
  DamperSlopes slopes;
  analysis::DdeStabilityResult c1, c2;  // the two linear regimes
  double critical_delay_s = 0.0;        // smallest coupled τ_c (inf: stable for all delays)
  double crossing_frequency_rad_s = 0.0;
  std::string limiting_slope;           // "c1" or "c2" ("" when stable for all delays)
  int limiting_mode = -1;               // 0-based mode carrying the critical root
  double g_variation = 0.0;             // max_ψ |g(ψ) − ⟨g⟩| / |⟨g⟩|
};

// The [stability] table, checked (unknown keys and out-of-range values are ConfigErrors). Other
// scenario kinds call it to check the table without running the prediction.
struct StabilitySettings {
  double v_max = 0.45;  // m/s
  int points = 40;
  double command = 0.0;
  int azimuth_samples = 72;
  std::optional<double> c1, c2;  // N s/m
  bool verify = true;
};
StabilitySettings ReadStabilitySettings(const Scenario& s, bool verify = true);

// Reads [blade], [damper] and [stability] of s (unknown keys in [stability] are errors) and
// predicts the critical delay.
// verify = false skips the verification of the crossing search (root count, Newton and
// collocation, dde_stability.h; about 20 ms per unstable slope), for a quick prediction printed
// before a test.
RotorStabilityPrediction PredictRotorStability(const Scenario& s, bool verify = true);

// JSON layout of `rths stability SCENARIO.toml --json` (and summary.json
// `stability_prediction`): critical_delay_s, crossing_frequency_rad_s, stable_for_all_delays,
// limiting_slope, limiting_mode, slopes, per-slope results and per-mode results under `modes`.
nlohmann::json StabilityJson(const analysis::DdeStabilityResult& r,
                             const analysis::DdeStabilityOptions& opt);
nlohmann::json RotorStabilityJson(const RotorStabilityPrediction& p);

// One paragraph for a terminal.
std::string FormatRotorStability(const RotorStabilityPrediction& p);

// `rths stability` of a rotor-blade scenario (the rotor kinds' Kind::stability): the prediction
// as RotorStabilityJson with `file`, and as "rotor blade (8 modes) with a delayed damper" and
// FormatRotorStability.
StabilityReport RotorStabilityReport(const Scenario& s);

}  // namespace rths::scenario
