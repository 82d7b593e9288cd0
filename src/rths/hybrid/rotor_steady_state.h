// rths hybrid: coupled rotor–damper steady state of one blade with its lag damper (seed 001
// Sec. IV, Eq. 14 and the work-equivalent damper force) and the five-blade nonrotating hub loads
// (seed 001 Sec. II) — the computation behind the 3/rev semi-active study of seed 001 Sec. V.B.
//
// Azimuth stepping (seed 001 Sec. IV, "N_rotor : N_damper"): one revolution is N_rotor rotor steps
// Δψ = 2π/N_rotor (Δt = Δψ/Ω), each divided into N_damper damper substeps Δψ_dmp = Δψ/N_damper
// (the seed recommends Δψ_dmp = 0.1°: 3600:1 or 360:10). Azimuths are integer step indices,
// ψ_k = 2π k/N_rotor, t = (revolution·N_rotor + k) Δt; nothing is accumulated in floating point.
// Serial staggered scheme with damper subcycling, one rotor step [ψ_k, ψ_k+1]:
//   piston motion "held" (the seed): y_P(ψ_k), ẏ_P(ψ_k) from q(ψ_k), q̇(ψ_k) (RotorBlade::
//     Kinematics, seed 001 Eq. 1–2); the damper is advanced over the N_damper substeps with
//     ẏ_P held at ẏ_P(ψ_k) and y_P(τ) = y_P(ψ_k) + ẏ_P(ψ_k)(τ − t_k) ("assuming constant q̇"), then
//     the blade modal state z = [q; q̇] is advanced by one classical RK4 step Δt with the
//     work-equivalent force F_D(ψ_k+1) of that interval held;
//   piston motion "interpolated" (conventional serial staggered): the blade is advanced first with
//     the work-equivalent force of the previous interval held, then the damper over the interval
//     with y_P, ẏ_P interpolated linearly between ψ_k and ψ_k+1 (Damper::Advance's m0 → m1).
//   In both, the held damper force is projected onto the modes at each RK4 stage with the stage's
//   kinematics (RotorBlade::Derivative: Q = J_Dᵀ(−F_D e) "exact", or seed 000 Eq. 15/26
//   "small_angle"). y_P = L_D − L_ref, L_ref the damper length of the undeformed blade (q = 0)
//   averaged over the azimuth (the damper is assembled at mid-stroke).
// Work-equivalent damper force over a rotor step (seed 001 Sec. IV):
//   F_D(ψ_k+1) = ∫ F_D dy_P / ∫ dy_P   over [ψ_k, ψ_k+1],
// both integrals by the trapezoid rule over the damper substeps (exact for F linear in y_P over a
// substep). Fallback: when the piston does not move monotonically over the step (ẏ_P = 0, or a
// reversal inside the step in the interpolated scheme, where ∫dy_P → 0 and the ratio is
// unbounded) the time mean of the force over the step (trapezoid) is used instead. With the held
// motion and ẏ_P ≠ 0 the two coincide (dy_P ∝ dt).
// Semi-active restrictor command (seed 001 Eq. 15), evaluated at the middle of each damper substep
// and held over it:
//   x_V,norm(ψ) = 1 + p1 cos(nψ) + p2 sin(nψ)   (n = 3: "3R"),   u = ε_V x_V,norm(ψ).
// dampers/hydraulic_damper.h (MakeSemiActiveHydraulic): A_A(u) = A_min + u (A_max − A_min), u
// clamped to [0, 1]; with the representative A_min = 0 this is A_A/A_max = u = ε_V x_V,norm, i.e.
// the seed's A_A(ψ) = ε_V x_V,norm(ψ) with A_A in units of the full opening A_max. Models without
// a command (linear viscous, passive hydraulic) ignore u.
// Feasibility (seed 001 Sec. V.B): x_V,norm(ψ) ≥ x_V,min for all ψ ⇔ 1 − √(p1² + p2²) ≥ x_V,min.
// Periodicity (seed 001 Eq. 14): revolutions are repeated until, at every stored azimuth ψ_k,
//   | Σ_i |q_i^(n)(ψ_k)| / Σ_i |q_i^(n−1)(ψ_k)| − 1 | ≤ Δ_q,
// the residual being the largest of these over k, for two consecutive revolutions of one
// continuous trajectory; after max_revolutions without it the run stops and reports
// converged = false (never hidden).
// Convergence acceleration (not in the seed; extrapolation_revolutions = m > 0): the slowest
// transients are the lightly damped lag modes (lag1 at 0.27/rev decays by only ~0.84 per
// revolution with the representative damper, lag2 by ~0.6), so plain repetition needs 50–70
// revolutions. After every m+1 plain revolutions the blade state at ψ = 0 is replaced by the
// reduced-rank extrapolation (RRE) of the m+2 revolution-start states x_0..x_{m+1} (x = [q; q̇/Ω]):
//   s = Σ_{i≤m} γ_i x_i,  γ = argmin |Σ γ_i (x_{i+1} − x_i)|  subject to Σ γ_i = 1,
// the fixed point of the linearized revolution map when its m slowest eigenvalues dominate. The
// damper state continues (it is slaved to the piston motion within milliseconds). Eq. (14) is
// never evaluated across such a jump, so the accepted state is a periodic solution of the plain
// scheme; if a cycle ends with a larger state change than the one before, extrapolation is
// switched off for the rest of the run. Deterministic (no data-dependent thread order).
// Hub loads (seed 001 Sec. II): the five blades are identical in steady flight and differ only by
// the phase ψ_b = ψ + 2π b/N_b, b = 0..N_b−1, so one blade's converged revolution gives all of
// them. Per blade, rotating frame (x radial outboard, y in the rotor plane in the direction of
// rotation, z up; about the hub centre): R(ψ) = RotorBlade::RootLoads(q, q̈) (q̈ from the modal
// equation with the damper force at ψ) plus, by hub_damper_load:
//   internal (default): nothing — the damper is "two equal and opposite hub and blade forces" and
//     "influences the rotor behavior indirectly ... by affecting the blade vibration patterns"
//     (seed 001 Sec. II): its pair is internal to the rotor and acts through q, q̈;
//   couple: the pair's moment only, (E − B) × F_D e (+F_D e at E, −F_D e through the hinge B);
//   reaction: RotorBlade::DamperHubReaction, +F_D e at E with its moment E × F_D e (the damper's
//     load on the hub alone, as if the blade-side force were not transmitted through the hinge).
// The choice matters: with the representative sets the passive 5/rev J_XY is 1.27 kN internal
// and 3.94 kN reaction (the damper force's own 4 and 6/rev harmonics then dominate the in-plane
// hub forces). Nonrotating hub frame: X along ψ = 0, Y along ψ = 90°, Z up,
// rotation counter-clockwise seen from above (ψ = Ω t about +Z):
//   [F_X F_Y F_Z]ᵀ(ψ) = Σ_b R_z(ψ_b) [F_x F_y F_z]ᵀ(ψ_b),  [M_X M_Y M_Z]ᵀ likewise,
//   R_z(ψ) = [cos ψ −sin ψ 0; sin ψ cos ψ 0; 0 0 1].
// N_rotor must be a multiple of N_b so that ψ_b falls on the azimuth grid. For identical blades
// only the harmonics n N_b/rev survive in the nonrotating frame (the others cancel in the sum).
// Harmonic components of a signal sampled at ψ_k over one revolution (exact for trigonometric
// polynomials of degree < N_rotor/2):
//   x(ψ) = x_0 + Σ_n (x_n,cos cos nψ + x_n,sin sin nψ),
//   x_n,cos = (2/N) Σ_k x(ψ_k) cos nψ_k,   x_n,sin = (2/N) Σ_k x(ψ_k) sin nψ_k,   |x_n| = √(c² + s²),
// and the in-plane cost of seed 001 Eq. (16): J_XY = √(F_X,cos² + F_X,sin² + F_Y,cos² + F_Y,sin²)
// at 5/rev (N_b/rev).
// Peak damper force: max |F_D| over every damper substep end of the last revolution; peak piston
// velocity: max |ẏ_P(ψ_k)|; minimum opening: min over the damper substeps of x_V,norm.
//
// Allocation: everything (histories of one revolution, the previous revolution's q) is allocated
// by the constructor; Run() allocates nothing and never throws (faults — a non-finite damper or
// blade state — end the run with healthy() false).
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "rths/core/motion.h"
#include "rths/dampers/damper.h"
#include "rths/structures/rotor_blade.h"

namespace rths::hybrid {

enum class PistonMotion { kHeld, kInterpolated };
// What the damper adds to one blade's root loads R(q, q̈) on the hub (see the header comment).
enum class HubDamperLoad { kInternal, kCouple, kReaction };

struct RotorSteadyStateParams {
  int rotor_steps_per_rev = 360;    // N_rotor (multiple of the number of blades)
  int damper_substeps = 10;         // N_damper
  int max_revolutions = 200;        // stop (not converged) after this many
  double periodicity_threshold = 1e-4;  // Δ_q of Eq. (14)
  int extrapolation_revolutions = 6;    // RRE cycle length m (0: plain repetition)
  structures::DamperForcing forcing = structures::DamperForcing::kExact;
  PistonMotion piston_motion = PistonMotion::kHeld;
  HubDamperLoad hub_damper_load = HubDamperLoad::kInternal;
  // Eq. (15): u = ε_V (1 + p1 cos nψ + p2 sin nψ).
  double epsilon_v = 0.5;
  double p1 = 0.0, p2 = 0.0;
  int activity_harmonic = 3;
  double x_v_min = 0.12;  // feasibility threshold on x_V,norm

  // Throws rths::ConfigError naming `file` and the key ("coupling.rotor_steps_per_rev", ...).
  void Validate(std::string_view file, int blades) const;
};

// Cos/sin components of one load at one harmonic.
struct Harmonic {
  double cos = 0, sin = 0;
  double amplitude() const { return std::hypot(cos, sin); }
};

// x_n,cos and x_n,sin of the N samples x(ψ_k), ψ_k = 2πk/N (see the header comment).
Harmonic HarmonicOf(const double* x, int n_samples, int harmonic, int stride = 1);

// One rotor step of the damper: n substeps of dt/n with the piston moving linearly from m0 to
// m1 (position and velocity interpolated; "held" is m1 = {m0.x + m0.v dt, m0.v}); command(j) is
// the command of substep j. Returns the work-equivalent force ∫F dy / ∫dy (trapezoid over the
// substeps), the time mean of the force (trapezoid), which is used as `force` when the motion is
// not monotone over the step, and the largest |F| at the substep ends. Allocates nothing.
struct IntervalForce {
  double force = 0;       // the force handed to the blade (work-equivalent or fallback)
  double time_mean = 0;   // (1/dt) ∫ F dt
  double peak = 0;        // max |F| at the substep ends
  bool monotone = false;  // every substep moved the piston the same way (work-equivalent used)
};

template <class Command>
IntervalForce AdvanceInterval(dampers::Damper& d, double dt, int n, const Motion& m0,
                              const Motion& m1, Command&& command) noexcept {
  IntervalForce r;
  const double h = dt / n;
  double work = 0, dy_sum = 0, f_time = 0, f_prev = d.force();
  bool pos = false, neg = false;
  for (int j = 0; j < n; ++j) {
    const double s0 = static_cast<double>(j) / n, s1 = static_cast<double>(j + 1) / n;
    const Motion a = Lerp(m0, m1, s0), b = Lerp(m0, m1, s1);
    d.Advance(h, a, b, command(j));
    const double f = d.force(), dy = b.x - a.x;
    work += 0.5 * (f_prev + f) * dy;
    dy_sum += dy;
    f_time += 0.5 * (f_prev + f);
    pos = pos || dy > 0;
    neg = neg || dy < 0;
    r.peak = std::max(r.peak, std::abs(f));
    f_prev = f;
  }
  r.time_mean = f_time / n;
  r.monotone = pos != neg;
  r.force = r.monotone ? work / dy_sum : r.time_mean;
  return r;
}

class RotorSteadyState {
 public:
  static constexpr int kLoads = 6;
  static constexpr int kMaxExtrapolation = 12;  // F_X F_Y F_Z M_X M_Y M_Z (or x y z in the rotating frame)
  using LoadHistory = Eigen::Matrix<double, Eigen::Dynamic, kLoads, Eigen::RowMajor>;
  using ModalHistory = Eigen::Matrix<double, Eigen::Dynamic, structures::kBladeModes, Eigen::RowMajor>;

  // The last revolution, sampled at ψ_k = 2πk/N_rotor, k = 0..N_rotor−1.
  struct History {
    std::vector<double> psi;                    // rad
    ModalHistory q;                             // modal displacements
    std::vector<double> piston_displacement;    // y_P (m), from mid-stroke
    std::vector<double> piston_velocity;        // ẏ_P (m/s), positive = extension
    std::vector<double> damper_force;           // F_D at ψ_k (N), > 0 resisting extension
    std::vector<double> work_equivalent_force;  // F_D of the rotor step ending at ψ_k (N)
    std::vector<double> opening;                // x_V,norm(ψ_k)
    LoadHistory root_loads;                     // one blade, rotating frame (N, N m)
    LoadHistory hub_loads;                      // all blades, nonrotating frame (N, N m)
  };

  struct Result {
    bool converged = false;
    bool healthy = true;
    int revolutions = 0;
    double residual = 0;  // Eq. (14) residual of the last revolution
    double peak_force = 0, peak_piston_velocity = 0;
    double min_opening = 0;           // min over the damper substeps of x_V,norm
    double min_opening_analytic = 0;  // 1 − √(p1² + p2²)
    bool feasible = true;             // min_opening_analytic ≥ x_v_min
    int extrapolations = 0;           // RRE jumps made
  };

  RotorSteadyState(structures::RotorBladeParams blade, std::unique_ptr<dampers::Damper> damper,
                   RotorSteadyStateParams p);

  const RotorSteadyStateParams& params() const { return p_; }
  const structures::RotorBlade& blade() const { return blade_; }
  dampers::Damper& damper() { return *damper_; }
  // Changes the activity parameters (p1, p2) between runs (no allocation).
  void SetActivity(double p1, double p2);

  // Runs revolutions from the blade state z0 = [q; q̇] at ψ = 0 (zero when null; a warm start
  // from a converged state is allowed), the damper reset, until Eq. (14) holds or
  // max_revolutions. Allocates nothing; deterministic.
  const Result& Run(const structures::ModalState* z0 = nullptr) noexcept;
  // stop: polled once per revolution; a non-null value ends the run (not converged).
  void WatchStopFlag(const std::atomic<const char*>* stop) { stop_ = stop; }

  const Result& result() const { return result_; }
  const History& history() const { return hist_; }
  // Blade state at ψ = 0 after the last revolution (for warm starts).
  const structures::ModalState& final_state() const { return z_; }
  // Harmonic of hub load `load` (0..5) at n/rev of the last revolution.
  Harmonic HubHarmonic(int load, int n) const;
  // Seed 001 Eq. (16) at N_b/rev.
  double JXY() const;
  // Eq. (14) residual between two revolutions of q (rows = azimuths).
  static double PeriodicityResidual(const ModalHistory& now, const ModalHistory& before);

 private:
  struct Extrapolation;  // the RRE's bookkeeping over one Run (rotor_steady_state.cc)

  // One rotor step ψ_k → ψ_k+1: records the state at ψ_k, then the damper over the interval and
  // the blade's RK4 step, in the order piston_motion says.
  void StepRotor(std::int64_t step_index, int k) noexcept;
  // The history at ψ_k: q, piston motion, damper force, opening, one blade's root loads.
  void RecordAzimuth(int k, double psi, const structures::ModalVector& q, const structures::DamperKinematics& kin,
                     const Motion& piston, double f_now) noexcept;
  // Blade: one RK4 step of Δt from t with the damper force f held (projected at each stage).
  void BladeStep(double t, double f) noexcept;
  // Damper over [ψ_k, ψ_k+1] with the piston moving from m0 to m1; the command at each substep's
  // middle azimuth. Sets f_bar_ and the revolution's peak force and least opening.
  void DamperInterval(double psi, const Motion& m0, const Motion& m1) noexcept;
  // One revolution of rotor steps (step counts on); false at the first unhealthy step.
  bool Revolution(std::int64_t& step) noexcept;
  // The revolution-start state into the RRE's set; with m + 2 of them, the extrapolation jump.
  void CollectRevolutionStart(Extrapolation& x) noexcept;
  void Extrapolate(Extrapolation& x) noexcept;
  double Opening(double psi) const noexcept;
  void HubLoads() noexcept;

  structures::RotorBlade blade_;
  std::unique_ptr<dampers::Damper> damper_;
  RotorSteadyStateParams p_;
  const std::atomic<const char*>* stop_ = nullptr;
  double dt_ = 0, dpsi_ = 0, omega_ = 0, length_ref_ = 0;
  structures::ModalState z_ = structures::ModalState::Zero();
  ModalHistory q_prev_;
  History hist_;
  Result result_;
  // Carried between rotor steps.
  double f_bar_ = 0;          // work-equivalent force of the last interval
  double y_k_ = 0, v_k_ = 0;  // piston motion at ψ_k
  double peak_force_rev_ = 0, min_opening_rev_ = 0;
  Eigen::Matrix<double, 2 * structures::kBladeModes, kMaxExtrapolation + 2> xs_;
};

}  // namespace rths::hybrid
