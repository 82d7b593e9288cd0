#include "rths/scenario/failsafe_keys.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "rths/analysis/spectrum.h"
#include "rths/core/units.h"

namespace rths::scenario {
namespace {
using units::kKN;
using units::kMm;

// JSON has no infinity: an off limit is null.
nlohmann::json Num(double v, double scale = 1.0) {
  return std::isfinite(v) ? nlohmann::json(v / scale) : nlohmann::json(nullptr);
}
}  // namespace

void ReadFailsafeGrowthKeys(TableReader& fsr, hybrid::FailsafeConfig& c, bool with_response) {
  c.detect_instability = fsr.Bool("instability", c.detect_instability);
  c.window_s = fsr.Number("window_s", c.window_s, 1e-3, 100.0);
  c.growth_factor = fsr.Number("growth_factor", c.growth_factor, 1.0 + 1e-9, 1e6);
  c.growth_windows = static_cast<int>(fsr.Integer("growth_windows", c.growth_windows, 1, 1000));
  c.error_floor_m = fsr.Number("error_floor_mm", c.error_floor_m / kMm, 0.0, 1e6) * kMm;
  if (with_response) c.response_floor_m = fsr.Number("response_floor_mm", c.response_floor_m / kMm, 0.0, 1e6) * kMm;
}

void ReadFailsafeWatchKeys(TableReader& fsr, hybrid::FailsafeConfig& c, double excitation_hz, double rate_hz,
                           double force_capacity_N) {
  const double half_stroke = std::isfinite(c.stroke_m) ? 0.5 * c.stroke_m : kInf;
  c.tracking_error_m = fsr.Number("tracking_error_mm", half_stroke / kMm, 1e-6, kInf) * kMm;
  c.tracking_rms_m = fsr.Number("tracking_rms_mm", kInf, 1e-6, kInf) * kMm;
  c.tracking_rms_ratio = fsr.Number("tracking_rms_ratio", 1.0, 1e-6, kInf);
  c.tracking_window_s = fsr.Number("tracking_window_s", c.window_s, 1e-3, 100.0);
  const bool on = fsr.Bool("oscillation", true);
  const double nyquist = 0.5 * rate_hz;
  const double band_default = excitation_hz > 0 && 2.0 * excitation_hz < nyquist ? 2.0 * excitation_hz : 0.0;
  const double band = fsr.Number("oscillation_band_hz", band_default, 0.0, 1e9);
  if (fsr.Has("oscillation_band_hz") && !(band < nyquist))
    fsr.Fail("oscillation_band_hz", "must lie below the loop's Nyquist frequency " + std::to_string(nyquist) + " Hz");
  c.oscillation_band_hz = on ? band : 0.0;
  c.excitation_bandwidth_hz = excitation_hz > 0 ? excitation_hz : 0.0;
  c.oscillation_window_s = fsr.Number("oscillation_window_s", c.window_s, 1e-3, 100.0);
  c.oscillation_windows = static_cast<int>(fsr.Integer("oscillation_windows", 2, 1, 1000));
  c.oscillation_fraction = fsr.Number("oscillation_fraction", 0.5, 1e-3, 1.0);
  c.oscillation_error_floor_m = fsr.Number("oscillation_error_floor_mm", c.error_floor_m / kMm, 0.0, kInf) * kMm;
  const double force_floor = std::isfinite(force_capacity_N) ? 0.05 * force_capacity_N : kInf;
  c.oscillation_force_floor_N = fsr.Number("oscillation_force_floor_kN", force_floor / kKN, 0.0, kInf) * kKN;
}

nlohmann::json FailsafeSummary(const hybrid::FailsafeConfig& c, const hybrid::FailsafeWatch& w) {
  nlohmann::json j;
  const double excitation_hz = c.excitation_bandwidth_hz;
  j["tracking"] = {{"error_limit_mm", Num(c.tracking_error_m, kMm)},
                   {"rms_limit_mm", Num(c.tracking_rms_m, kMm)},
                   {"rms_ratio_limit", Num(c.tracking_rms_ratio)},
                   {"window_s", c.tracking_window_s},
                   {"peak_error_mm", w.peak_tracking_error_m / kMm},
                   {"max_rms_mm", w.max_tracking_rms_m / kMm},
                   {"max_rms_ratio", w.max_tracking_ratio}};
  const bool osc = c.oscillation_band_hz > 0 && std::isfinite(c.oscillation_band_hz);
  j["oscillation"] = {{"enabled", osc},
                      {"excitation_bandwidth_hz", excitation_hz > 0 ? nlohmann::json(excitation_hz) : nlohmann::json(nullptr)},
                      {"band_hz", osc ? nlohmann::json(c.oscillation_band_hz) : nlohmann::json(nullptr)},
                      {"fraction_limit", c.oscillation_fraction},
                      {"error_floor_mm", Num(c.oscillation_error_floor_m, kMm)},
                      {"force_floor_kN", Num(c.oscillation_force_floor_N, kKN)},
                      {"max_error_rms_mm", w.max_oscillation_error_rms_m / kMm},
                      {"max_force_rms_kN", w.max_oscillation_force_rms_N / kKN},
                      {"max_error_fraction", w.max_oscillation_error_fraction},
                      {"max_force_fraction", w.max_oscillation_force_fraction}};
  return j;
}

nlohmann::json InstabilitySummary(std::span<const double> target, std::span<const double> measured, double dt,
                                  std::size_t trip) {
  const std::size_t end = std::min({trip + 1, target.size(), measured.size()});
  const auto want = static_cast<std::size_t>(std::llround(1.0 / dt));
  const std::size_t begin = end > want ? end - want : 0;
  if (end < begin + 8) return nullptr;
  std::vector<double> e(end - begin);
  double ss = 0;
  for (std::size_t i = begin; i < end; ++i) {
    e[i - begin] = measured[i] - target[i];
    ss += e[i - begin] * e[i - begin];
  }
  if (!(ss > 0) || !std::isfinite(ss)) return nullptr;
  const analysis::Spectrum sp = analysis::AmplitudeSpectrum(e, dt);
  const analysis::BandPeak pk = analysis::PeakInBand(sp, sp.df_hz, 0.5 / dt);
  return {{"frequency_hz", pk.frequency_hz},
          {"resolution_hz", sp.df_hz},
          {"from_s", static_cast<double>(begin) * dt},
          {"to_s", static_cast<double>(end - 1) * dt},
          {"error_rms_mm", std::sqrt(ss / static_cast<double>(e.size())) / kMm}};
}

}  // namespace rths::scenario
