// rths identification: the BMM against a Bouc–Wen comparator, both identified on records of an
// emulated "truth" damper that neither contains exactly (issue 4 item 2; seed 003 "Test for MR
// damper model": RMSE 55.7 N for the BMM vs 103.1 N for an improved Bouc–Wen, amplitude error in
// the 17–18 Hz band 7.5 % vs 27 %).
//
// Truth: the BMM of seed 003 (dampers/bmm_damper.h) wrapped by dampers::WithUnmodelledEffects —
// a current-to-field lag, Dahl friction and moving-mass inertia — and measured by a load cell
// with Gaussian noise. Identification records: 1–4 Hz linear sine sweeps at 10 mm (the seed's
// identification tests) at several currents. Validation records (not used in the fits): a
// two-tone 1.5 + 6 Hz motion at 0.3 A and 0.7 A, and 17, 17.5, 18 Hz sines at 0.5 mm, 0.4 A (the
// seed's small-amplitude band).
// Models fitted (identification/force_fit.h, the same budget for both):
//   BMM: F_f, F_c, μ1, K_mw, δ, α and a scale of the τ1(I) cubic (the seed's parameters with the
//        cubic's shape kept), Table-2/3 bounds where the seed gives them;
//   Bouc–Wen (Spencer et al. 1997, dampers/spencer_bouc_wen.h, command = current in A): c0a, c0b,
//        α_a, α_b, c1a, k0, β (= γ), η, within ×/÷30 of Spencer's parameters scaled to this
//        damper's force level (×0.1; A = 301, n = 2 kept).
// Results: validation RMSE of each model (Eq. 15) and the mean first-harmonic amplitude error
// over the 17–18 Hz sines.
// Measured records (compare_mr_models --measured, docs/matlab.md): the same fits and scores on
// any identification and validation sets (CompareMrModelsOnRecords); the band error exists only
// when the validation set holds the band sines, and validation on the identification records is
// labelled in-sample.
#pragma once

#include <nlohmann/json.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "rths/dampers/bmm_damper.h"
#include "rths/dampers/unmodelled_effects.h"
#include "rths/identification/force_fit.h"

namespace rths::identification {

// What the fits need, whatever the records: the budget (the same for both models), the seed of the
// global search and the BMM base — the BmmParams whose fields are not fitted (Table 1 geometry
// and fluid, the shape of the τ1(I) cubic, the temperature laws, k_p, c).
struct MrFitSpec {
  // Unset: the documented set (Seed003BmmParams) for CompareMrModelsOnRecords; the truth's BMM
  // for the emulated CompareMrModels.
  std::optional<dampers::BmmParams> bmm_base;
  int global_evaluations = 300;
  int local_evaluations = 200;
  unsigned seed = 1;
  double skip_s = 0.1;  // start-up transient left out of the fit RMSE, s per record
  std::function<void(const char* model, int evaluations, double rmse)> progress;
};

// The emulated comparison: the truth damper and its identification records.
struct MrComparisonSpec : MrFitSpec {
  dampers::BmmParams truth = dampers::Seed003BmmParams();
  dampers::UnmodelledEffects effects{.field_lag_s = 0.008, .dahl_stiffness = 1e5, .dahl_force = 20.0,
                                     .moving_mass_kg = 0.3, .substeps = 4};
  double noise_N = 3.0;
  std::vector<double> currents = {0.0, 0.25, 0.5, 0.75, 1.0};
  double sweep_seconds = 2.0;
};

struct ModelScore {
  std::vector<std::string> names;
  std::vector<double> params;
  double fit_rmse_N = 0;         // on the identification records (after skip_s)
  double validation_rmse_N = 0;  // on the validation records (every sample)
  // Mean |A_model/A_truth − 1| at 17, 17.5, 18 Hz; absent unless the validation set holds the
  // band sines (records named BandSineName(hz), as TruthValidationRecords makes them).
  std::optional<double> band_amplitude_error;
  int evaluations = 0;
};

struct MrComparisonResult {
  ModelScore bmm, bouc_wen;
  dampers::BmmParams bmm_fitted;      // the BMM base with the fitted parameters (for WriteBmmParams)
  double truth_validation_rms_N = 0;  // RMS of the validation force (emulated truth or measured): the scale
  bool in_sample = false;             // the validation records are the identification records
  nlohmann::json ToJson() const;      // "validation": "held-out" | "in-sample"; absent band error: null
  // The comparator table beside seed 003's numbers (55.7 / 103.1 N, 7.5 / 27 %): one row per
  // model, CSV (header line + 2 rows; an absent band error is an empty cell) and an aligned text
  // table (absent: "--"; in-sample validation is announced above the table).
  std::string ToCsv() const;
  std::string ToText() const;
};

// Seed 003 "Test for MR damper model": validation RMSE and 17–18 Hz amplitude error.
struct Seed003Comparison {
  static constexpr double kBmmRmseN = 55.7, kBoucWenRmseN = 103.1;
  static constexpr double kBmmBandError = 0.075, kBoucWenBandError = 0.27;
};

// Writes dir/comparison.json (ToJson plus the spec: budget, seed, truth effects, currents),
// dir/comparison.csv and dir/comparison.txt; creates dir. Throws std::runtime_error naming the
// file on a write error.
void WriteComparisonFiles(const MrComparisonResult& r, const MrComparisonSpec& s, const std::string& dir);
// The same with the caller's spec object (comparison.json "spec") and header (the first lines of
// comparison.txt, newline-terminated): for measured records.
void WriteComparisonFiles(const MrComparisonResult& r, const nlohmann::json& spec, const std::string& header,
                          const std::string& dir);

// Records of the truth damper (noise from `seed`).
std::vector<ForceRecord> TruthIdentificationRecords(const MrComparisonSpec& s);
std::vector<ForceRecord> TruthValidationRecords(const MrComparisonSpec& s);

// The name of the validation sine at hz (17, 17.5, 18) that the band error looks for.
std::string BandSineName(double hz);

// Both models fitted on `identification` (Eq. 15 after s.skip_s, FitDamperToRecords) and scored
// on `validation` (Eq. 15 over every sample; the band error when the band sines are there).
// `in_sample` only labels the result (validation is identification). Throws ConfigError when a
// set is empty or a record is invalid.
MrComparisonResult CompareMrModelsOnRecords(const std::vector<ForceRecord>& identification,
                                            const std::vector<ForceRecord>& validation, const MrFitSpec& s,
                                            bool in_sample = false);

// The emulated comparison: CompareMrModelsOnRecords on TruthIdentificationRecords and
// TruthValidationRecords (held-out), the BMM base defaulting to the truth's BMM.
MrComparisonResult CompareMrModels(const MrComparisonSpec& s);

// First-harmonic amplitude of x at f_hz over samples [first, end) (least squares on cos, sin).
double HarmonicAmplitude(const std::vector<double>& x, double dt, double f_hz, std::size_t first);

}  // namespace rths::identification
