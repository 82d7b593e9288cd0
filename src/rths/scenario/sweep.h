// rths scenario: parametric sweeps — a scenario run over a grid of scenario keys (`rths sweep`),
// here for the coupled rotor–damper steady state (kind = "rotor_steady_state"), the 3/rev
// semi-active study of seed 001 Sec. V.B (Figs. 8–12).
//
// Sweep file (TOML):
//   scenario = "rotor_semi_active_sweep.toml"   # relative to the sweep file (required)
//   out = "runs/sweep"                          # optional default output directory
//   peak_force_bound = 1.14                     # normalized F_D,peak bound of the point S
//   [grid]                                      # one or more axes, any scenario keys
//   "semi_active.p1" = { from = -1.0, to = 1.0, points = 17 }
//   "semi_active.p2" = { from = -1.0, to = 1.0, points = 17 }
//   [reference]                                 # the normalization point (seed: N = (0, 0));
//   "semi_active.p1" = 0.0                      # keys not given keep the scenario's value
//   "semi_active.p2" = 0.0
// Grid values: from + i (to − from)/(points − 1), i = 0..points−1; rows in row-major order, the
// first axis slowest. CSV column of an axis: the key's last component ("p1").
//
// Evaluation: the reference is run first from rest; every grid point then warm-starts from the
// reference's converged blade state (the same initial state for every point, so results do not
// depend on the thread count or order). Points outside the feasible domain (x_V,norm min =
// 1 − √(p1² + p2²) < x_v_min) are not computed — the seed evaluates only D_P — and appear in
// sweep.csv with feasible = 0 and empty (nan) results.
//
// Analysis (two-axis grids whose reference is an interior grid point): normalized J_XY, F_peak
// and 5/rev hub-load amplitudes (R(p)/R(N)); the sensitivity matrix T = ∂z_R/∂p of
// z_R = [F_X,cos, F_X,sin, F_Y,cos, F_Y,sin] by central differences over the grid spacing at the
// reference, the gradient ∂J_XY/∂p = Tᵀ z_R / J_XY (the seed's 2 Tᵀ z_R is the gradient of J_XY²)
// and the tangent plane J_XY,N ≈ 1 + (Tᵀ z_R / J_XY²)ᵀ (p − p_N); the points
//   O: the feasible grid point of least J_XY (unconstrained optimum on the grid),
//   S: the feasible grid point of least J_XY with F_peak,N ≤ peak_force_bound,
//   N: the reference,
//   R: the feasible grid point of largest J_XY with F_peak,N < 1 (worse in-plane loads at a lower
//      damper force: the seed's "reduced performance" case; when no feasible point has F_peak,N < 1,
//      the point with J_XY,N > 1 of least F_peak,N),
// with their azimuth histories of F_D, v_P and x_V normalized by N's max |·| (seed 001 Fig. 12).
//
// Generic sweeps (any kind `rths run` runs: the building benchmark, characterization, rail HIL,
// rotor RTDS, rotor steady state), chosen when the file has `outputs`, a [list] or a [random]
// table, or the scenario is not a rotor steady state:
//   scenario = "building_mr_benchmark.toml"
//   outputs = ["peaks.drift_mm", "tracking.J2_pct"]   # summary.json paths: the sweep.csv columns;
//                                                     # a component may index an array: "a.b[0]"
//   list_mode = "cross"                               # or "zip" (how the [list] axes combine)
//   [grid]                                            # as above: from/to/points, crossed
//   "damper.c1" = { from = 1.0, to = 2.0, points = 3 }
//   [list]                                            # explicit values (numbers, strings, booleans)
//   control = ["passive_off", "passive_on"]
//   setup = ["sim", "lehigh"]
//   [random]                                          # seeded samples, for tolerance bands
//   samples = 20
//   seed = 1
//   "damper.c1" = { uniform = [a, b] }                # or { normal = [mean, sd] }
// Points: the cross product of the blocks grid × list × random, the grid slowest and the random
// samples fastest; within the grid the first axis is slowest; lists "cross": the first list is
// slowest, "zip": the i-th values of every list together (all lists of the same length). Random
// values: one xoshiro256** stream (core/random.h) seeded with `seed`, drawn sample by sample and,
// within a sample, key by key in file order; uniform: a + (b − a) u, normal: mean + sd ·
// sqrt(−2 ln u1) cos(2π u2), u ∈ (0, 1]. The samples are the same for every grid/list point.
// sweep.csv: point (0-based), one column per key (its last component; the whole key when two
// keys share it), then the outputs (an array output becomes the columns name[0], name[1], ...;
// as many as the longest array of any row), then exit_code (0 completed, 3 stopped abnormally).
// Numbers with 17 significant digits, booleans 1/0, strings as they are (quoted when they hold a
// comma or a quote); a path a summary does not have is an empty cell.
// Every point runs from the same scenario with its own overrides, so the rows are independent
// of the thread count, of the order and of the MPI rank that computed them.
#pragma once

#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace rths::scenario {

struct SweepAxis {
  std::string key;     // dotted scenario key
  std::string column;  // CSV column (last component of the key)
  double from = 0, to = 0;
  int points = 0;
  std::vector<double> values;
};

// A generic point: the overrides (key, TOML literal) and the CSV cells of its keys.
struct SweepPoint {
  std::vector<std::pair<std::string, std::string>> overrides;
  std::vector<std::string> cells;
};

struct SweepSpec {
  std::string path;           // the sweep file as given
  std::string scenario_path;  // resolved
  std::string out;            // "" when not given
  double peak_force_bound = 1.14;
  std::vector<SweepAxis> axes;
  std::vector<std::pair<std::string, double>> reference;

  // Generic sweeps (see the header comment).
  bool generic = false;
  std::vector<std::string> outputs;
  std::string list_mode = "cross";
  int samples = 0;
  std::uint64_t seed = 0;
  nlohmann::json blocks;              // the grid, list and random definitions (sweep.json)
  std::vector<std::string> keys;      // the swept keys, in column order
  std::vector<std::string> columns;   // their CSV columns
  std::vector<SweepPoint> points;     // every point, in sweep order
};

// Reads and checks a sweep file: unknown keys, points < 2, from >= to, a missing scenario, and a
// grid or reference key the scenario does not have are ConfigErrors naming the file, key, value.
SweepSpec ReadSweep(const std::string& path);

struct SweepPointResult {
  std::size_t index = 0;       // position in the sweep (grid order, or SweepSpec::points)
  nlohmann::json outputs;      // generic: one value per SweepSpec::outputs (null: not in the summary)
  int exit_code = 0;           // generic: the run's exit status
  std::vector<double> values;  // one per axis
  bool feasible = false;
  bool computed = false;
  bool converged = false;
  int revolutions = 0;
  double residual = 0;
  double jxy = 0, peak_force = 0, min_opening = 0;
  double hub5[6] = {0, 0, 0, 0, 0, 0};  // 5/rev amplitudes F_X F_Y F_Z M_X M_Y M_Z
  double z_r[4] = {0, 0, 0, 0};         // F_X,cos F_X,sin F_Y,cos F_Y,sin
  std::vector<double> psi, force, piston_velocity, opening;  // last revolution
};

struct SweepOptions {
  int threads = 0;  // 0: all hardware threads
  std::function<void(double)> progress;                 // fraction of points done (any thread, serialized)
  const std::atomic<const char*>* stop_flag = nullptr;  // non-null value: stop after the running points
  // Distributed runs (MPI): this process computes the points i with i % ranks == rank only.
  int rank = 0, ranks = 1;
};

struct SweepResult {
  SweepPointResult reference;
  std::vector<SweepPointResult> points;  // grid order; not-yet-run points absent when stopped
  bool stopped = false;
  double wall_s = 0;
  int threads = 1;
};

// Runs the points of this rank (all of them when ranks = 1). The result holds the points this
// rank computed, in sweep order; `stopped` is set when some of its points were not run.
SweepResult RunSweep(const SweepSpec& spec, const SweepOptions& o);

// The number of points of the sweep (all ranks).
std::size_t SweepPointCount(const SweepSpec& spec);

// Points as JSON, exactly (doubles round-trip), for gathering the ranks' results on one rank,
// and back. MergeSweepResults puts the points of every part in sweep order (the first part's
// reference is kept) and sets `stopped` when points are missing.
nlohmann::json SweepPointsToJson(const SweepResult& r);
void SweepPointsFromJson(const nlohmann::json& j, SweepResult& r);
SweepResult MergeSweepResults(const SweepSpec& spec, std::vector<SweepResult> parts);

// Writes DIR/sweep.csv, DIR/sweep.json and DIR/points.h5; returns the sweep.json content.
nlohmann::json WriteSweep(const std::string& dir, const SweepSpec& spec, const SweepResult& r);

}  // namespace rths::scenario
