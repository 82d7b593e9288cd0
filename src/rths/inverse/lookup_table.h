// rths inverse: the force–current–velocity look-up table inverse model (seed 003, Sec. "Look-up
// table model", Fig. 8).
//
// The table. F_jk = F(v_j, I_k): the steady damper force at rod velocity v_j (strictly increasing,
// negative and positive) and constant coil current I_k (strictly increasing), from offline
// characterization data (CharacterizeForceTable below, or a measured file). Between grid points
// the force is the bilinear interpolant over the four nearest grid points (seed 003: "a bilinear
// interpolation algorithm ... based on the four nearest neighboring grid points"):
//   s = (v - v_j)/(v_{j+1} - v_j),  r = (I - I_k)/(I_{k+1} - I_k)
//   F(v, I) = (1-s)(1-r) F_jk + s (1-r) F_{j+1,k} + (1-s) r F_{j,k+1} + s r F_{j+1,k+1}
// with v and I clamped to the grid (no extrapolation).
//
// The inversion (what the seed calls retrieving "the corresponding optimal control current" from
// desired force and velocity). At a fixed v the bilinear interpolant is a piecewise-linear function
// of I on the current grid, with nodal values  f_k(v) = (1-s) F_jk + s F_{j+1,k}.  The table is
// validated monotone in current at every grid velocity: non-decreasing for v_j > 0, non-increasing
// for v_j < 0 (an MR damper resists more with more current), either for v_j = 0. Then for v between
// two grid velocities of the same sign f_k(v) is monotone in k, and the current with F(v, I) = F_d
// is found exactly: the first segment k (from the low-current end) with F_d between f_k and
// f_{k+1}, and I = I_k + (F_d - f_k)/(f_{k+1} - f_k) (I_{k+1} - I_k). When F_d is outside the
// range of f(v) (more than the damper can give, or of the sign the damper cannot give at this
// velocity, seed 003 Eq. (18) first line) the answer is the grid current whose f_k is nearest F_d
// (ties: the lower current) — for a monotone row that is I_max or I_min. Between a negative and a
// positive grid velocity the interpolated row need not be monotone; the same rule (first crossing
// from the low-current end, else the nearest node) is then used and the result is still a current
// whose interpolated force equals F_d when one exists. On bilinear data
// F = a + b v + (c + d v) I the inverse is exact (lookup_table_test).
//
// The seed's criticism (Sec. "Discussion"): the table holds steady force–velocity curves, so it
// ignores the viscoelastic lag (the force does not vanish at v = 0) and the temperature; a table
// built at 45 °C keeps applying the 45 °C curves when the damper is cold.
#pragma once

#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "rths/dampers/damper.h"
#include "rths/inverse/inverse_model.h"

namespace rths::inverse {

struct ForceTable {
  std::vector<double> velocity;  // v_j (m/s), strictly increasing, >= 2 values
  std::vector<double> current;   // I_k (A), strictly increasing, >= 2 values, >= 0
  Eigen::MatrixXd force;         // F_jk (N): rows = velocity, cols = current

  // Throws rths::ConfigError naming `file` and the key (prefix + "velocity_m_s", "current_A",
  // "force_N[j]") for a wrong size, a non-finite value, a grid that is not strictly increasing
  // or a row that is not monotone in current as described above.
  void Validate(std::string_view file = {}, std::string_view prefix = {}) const;

  // Bilinear interpolant F(v, I), v and I clamped to the grid.
  double Interpolate(double v, double i) const noexcept;
};

// The offline characterization that fills the table from emulated (or measured) records: for each
// current I_k and each velocity magnitude |v| in `speeds`, a triangular displacement of frequency
// `frequency_hz` and amplitude |v| / (4 f) (constant-velocity phases of ±|v|) is imposed with the
// current held; F(±|v|, I_k) is the mean force over the second half of every constant-velocity
// phase of the last `cycles - 1` cycles (the first cycle and the first half of each phase, where
// the force is still crossing the hysteresis, are left out). The grid is -speeds (reversed) then
// +speeds. The seed builds its table from the Section 2 characterization data in the same way.
// With min_amplitude_m > 0 a speed whose amplitude |v|/(4 f) would be smaller runs at the lower
// frequency |v|/(4 min_amplitude_m) instead: a strong damper at a small stroke stays pre-yield
// (the Maxwell spring takes the stroke) and its "steady" force would then depend on the stroke,
// not on the velocity (seed 003 characterizes at 10 mm).
struct ForceTableSpec {
  std::vector<double> speeds = {0.002, 0.005, 0.01, 0.02, 0.04, 0.06, 0.09, 0.12};  // m/s
  std::vector<double> currents = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};  // A
  double frequency_hz = 1.0;
  double min_amplitude_m = 0.0;  // 0: every speed at frequency_hz
  int cycles = 3;
  double dt = 1e-3;  // s
  int substeps = 1;  // damper Advance calls per dt

  void Validate(std::string_view file = {}, std::string_view prefix = {}) const;
  // The triangular-motion frequency used at one speed (Hz).
  double FrequencyFor(double speed) const;
};

// Runs the characterization on `damper` (Reset before every run). Validates the result.
ForceTable CharacterizeForceTable(dampers::Damper& damper, const ForceTableSpec& spec);

class LookupTableInverse final : public InverseModel {
 public:
  explicit LookupTableInverse(ForceTable table);  // validates

  std::string_view name() const override { return "lookup"; }
  void Reset() noexcept override {}
  // Uses desired_force and velocity only.
  double Current(double desired_force, double measured_current, double measured_force,
                 double velocity) noexcept override;
  double i_min() const noexcept override { return table_.current.front(); }
  double i_max() const noexcept override { return table_.current.back(); }

  // The inversion described above at velocity v (no allocation).
  double InvertAt(double v, double desired_force) noexcept;
  const ForceTable& table() const { return table_; }

 private:
  ForceTable table_;
  std::vector<double> row_;  // f_k(v) scratch, sized at construction
};

}  // namespace rths::inverse
