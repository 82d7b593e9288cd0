#include "rths/hybrid/rotor_steady_state.h"

#include <fmt/format.h>

#include <algorithm>
#include <numbers>

#include "rths/core/error.h"

namespace rths::hybrid {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

using structures::ModalState;
using structures::ModalVector;

}  // namespace

void RotorSteadyStateParams::Validate(std::string_view file, int blades) const {
  auto bad = [&](std::string_view key, std::string value, std::string_view problem,
                 std::string_view allowed = {}) {
    throw ConfigError::At(file, key, value, problem, allowed);
  };
  if (rotor_steps_per_rev < 4 || rotor_steps_per_rev > 1000000)
    bad("coupling.rotor_steps_per_rev", fmt::format("{}", rotor_steps_per_rev), "out of range",
        "an integer in [4, 1000000]");
  if (blades < 1 || rotor_steps_per_rev % blades != 0)
    bad("coupling.rotor_steps_per_rev", fmt::format("{}", rotor_steps_per_rev),
        fmt::format("must be a multiple of the number of blades ({}) so that every blade's phase "
                    "2*pi*b/{} falls on the azimuth grid",
                    blades, blades));
  if (damper_substeps < 1 || damper_substeps > 100000)
    bad("coupling.damper_substeps", fmt::format("{}", damper_substeps), "out of range",
        "an integer in [1, 100000]");
  if (extrapolation_revolutions < 0 || extrapolation_revolutions > RotorSteadyState::kMaxExtrapolation)
    bad("coupling.extrapolation_revolutions", fmt::format("{}", extrapolation_revolutions), "out of range",
        fmt::format("an integer in [0, {}] (0: plain repetition)", RotorSteadyState::kMaxExtrapolation));
  if (max_revolutions < 2 || max_revolutions > 100000)
    bad("coupling.max_revolutions", fmt::format("{}", max_revolutions), "out of range",
        "an integer in [2, 100000] (Eq. 14 compares two revolutions)");
  if (!(periodicity_threshold > 0 && periodicity_threshold < 1))
    bad("coupling.periodicity_threshold", fmt::format("{}", periodicity_threshold),
        "out of range", "in (0, 1)");
  if (!(epsilon_v > 0 && epsilon_v <= 1))
    bad("semi_active.epsilon_v", fmt::format("{}", epsilon_v), "out of range",
        "in (0, 1] (the nominal opening as a fraction of the full opening)");
  if (!(std::isfinite(p1) && std::abs(p1) <= 10))
    bad("semi_active.p1", fmt::format("{}", p1), "out of range", "in [-10, 10]");
  if (!(std::isfinite(p2) && std::abs(p2) <= 10))
    bad("semi_active.p2", fmt::format("{}", p2), "out of range", "in [-10, 10]");
  if (activity_harmonic < 1 || activity_harmonic > 100)
    bad("semi_active.harmonic", fmt::format("{}", activity_harmonic), "out of range",
        "an integer in [1, 100] (per rev)");
  if (!(x_v_min >= 0 && x_v_min < 1))
    bad("semi_active.x_v_min", fmt::format("{}", x_v_min), "out of range", "in [0, 1)");
}

Harmonic HarmonicOf(const double* x, int n, int harmonic, int stride) {
  Harmonic h;
  for (int k = 0; k < n; ++k) {
    const double a = kTwoPi * static_cast<double>(static_cast<std::int64_t>(harmonic) * k % n) / n;
    h.cos += x[static_cast<std::ptrdiff_t>(k) * stride] * std::cos(a);
    h.sin += x[static_cast<std::ptrdiff_t>(k) * stride] * std::sin(a);
  }
  h.cos *= 2.0 / n;
  h.sin *= 2.0 / n;
  return h;
}

RotorSteadyState::RotorSteadyState(structures::RotorBladeParams blade,
                                   std::unique_ptr<dampers::Damper> damper,
                                   RotorSteadyStateParams p)
    : blade_(std::move(blade)), damper_(std::move(damper)), p_(p) {
  p_.Validate(blade_.params().name, blade_.params().blades);
  if (!damper_) throw ConfigError(fmt::format("{}: the rotor steady state needs a damper", blade_.params().name));
  const int n = p_.rotor_steps_per_rev;
  omega_ = blade_.rotor_speed();
  dpsi_ = kTwoPi / n;
  dt_ = dpsi_ / omega_;
  // L_ref: damper length of the undeformed blade averaged over the azimuth (the cyclic pitch
  // moves D a little even at q = 0).
  structures::DamperKinematics kin;
  const ModalVector zero = ModalVector::Zero();
  double sum = 0;
  for (int k = 0; k < n; ++k) {
    blade_.Kinematics(dpsi_ * k, zero, zero, kin);
    sum += kin.length;
  }
  length_ref_ = sum / n;
  q_prev_ = ModalHistory::Zero(n, structures::kBladeModes);
  hist_.psi.resize(n);
  for (int k = 0; k < n; ++k) hist_.psi[k] = dpsi_ * k;
  hist_.q = ModalHistory::Zero(n, structures::kBladeModes);
  hist_.piston_displacement.assign(n, 0.0);
  hist_.piston_velocity.assign(n, 0.0);
  hist_.damper_force.assign(n, 0.0);
  hist_.work_equivalent_force.assign(n, 0.0);
  hist_.opening.assign(n, 0.0);
  hist_.root_loads = LoadHistory::Zero(n, kLoads);
  hist_.hub_loads = LoadHistory::Zero(n, kLoads);
  xs_.setZero();
}

void RotorSteadyState::SetActivity(double p1, double p2) {
  RotorSteadyStateParams q = p_;
  q.p1 = p1;
  q.p2 = p2;
  q.Validate(blade_.params().name, blade_.params().blades);
  p_ = q;
}

double RotorSteadyState::Opening(double psi) const noexcept {
  const double a = p_.activity_harmonic * psi;
  return 1.0 + p_.p1 * std::cos(a) + p_.p2 * std::sin(a);
}

void RotorSteadyState::StepRotor(std::int64_t step_index, int k) noexcept {
  const double t = static_cast<double>(step_index) * dt_;
  const double psi = dpsi_ * k;
  const ModalVector q = z_.head<structures::kBladeModes>();
  const ModalVector qd = z_.tail<structures::kBladeModes>();
  structures::DamperKinematics kin;
  blade_.Kinematics(psi, q, qd, kin);
  const double y0 = kin.length - length_ref_, v0 = kin.piston_velocity;
  const double f_now = damper_->force();
  RecordAzimuth(k, psi, q, kin, Motion{y0, v0, 0.0}, f_now);
  if (p_.piston_motion == PistonMotion::kHeld) {
    DamperInterval(psi, Motion{y0, v0, 0.0}, Motion{y0 + v0 * dt_, v0, 0.0});
    BladeStep(t, f_bar_);
  } else {
    BladeStep(t, f_bar_);
    const ModalVector q1 = z_.head<structures::kBladeModes>();
    const ModalVector qd1 = z_.tail<structures::kBladeModes>();
    structures::DamperKinematics kin1;
    blade_.Kinematics(psi + dpsi_, q1, qd1, kin1);
    DamperInterval(psi, Motion{y0, v0, 0.0}, Motion{kin1.length - length_ref_, kin1.piston_velocity, 0.0});
  }
}

void RotorSteadyState::RecordAzimuth(int k, double psi, const ModalVector& q, const structures::DamperKinematics& kin,
                                     const Motion& piston, double f_now) noexcept {
  hist_.q.row(k) = q.transpose();
  hist_.piston_displacement[k] = piston.x;
  hist_.piston_velocity[k] = piston.v;
  hist_.damper_force[k] = f_now;
  hist_.work_equivalent_force[k] = f_bar_;
  hist_.opening[k] = Opening(psi);
  ModalVector qf, acc;
  if (p_.forcing == structures::DamperForcing::kExact)
    blade_.ModalForceExact(kin, f_now, qf);
  else
    blade_.ModalForceSmallAngle(kin, f_now, qf);
  blade_.Acceleration(psi, z_, qf, acc);
  structures::RootLoadVector r, rd;
  blade_.RootLoads(psi, q, acc, r);
  switch (p_.hub_damper_load) {
    case HubDamperLoad::kInternal:
      rd.setZero();
      break;
    case HubDamperLoad::kCouple: {
      // Net force zero; the moment (E − B) × F_D e of the pair (+F_D e at E, −F_D e at B).
      const Eigen::Vector3d f = f_now * kin.axis;
      rd.head<3>().setZero();
      rd.tail<3>() = (blade_.params().hub_attachment - blade_.params().hinge).cross(f);
      break;
    }
    case HubDamperLoad::kReaction:
      blade_.DamperHubReaction(kin, f_now, rd);
      break;
  }
  hist_.root_loads.row(k) = (r + rd).transpose();
}

void RotorSteadyState::BladeStep(double t, double f) noexcept {
  ModalState k1, k2, k3, k4, tmp;
  blade_.Derivative(t, z_, f, p_.forcing, k1);
  tmp = z_ + 0.5 * dt_ * k1;
  blade_.Derivative(t + 0.5 * dt_, tmp, f, p_.forcing, k2);
  tmp = z_ + 0.5 * dt_ * k2;
  blade_.Derivative(t + 0.5 * dt_, tmp, f, p_.forcing, k3);
  tmp = z_ + dt_ * k3;
  blade_.Derivative(t + dt_, tmp, f, p_.forcing, k4);
  z_ += dt_ / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

void RotorSteadyState::DamperInterval(double psi, const Motion& m0, const Motion& m1) noexcept {
  const int nd = p_.damper_substeps;
  const double dpsi_d = dpsi_ / nd;
  auto command = [&](int j) {
    const double x_norm = Opening(psi + (j + 0.5) * dpsi_d);
    min_opening_rev_ = std::min(min_opening_rev_, x_norm);
    return p_.epsilon_v * x_norm;
  };
  const IntervalForce r = AdvanceInterval(*damper_, dt_, nd, m0, m1, command);
  peak_force_rev_ = std::max(peak_force_rev_, r.peak);
  f_bar_ = r.force;
}

double RotorSteadyState::PeriodicityResidual(const ModalHistory& now, const ModalHistory& before) {
  double r = 0;
  for (Eigen::Index k = 0; k < now.rows(); ++k) {
    const double a = now.row(k).cwiseAbs().sum(), b = before.row(k).cwiseAbs().sum();
    const double e = b > 0 ? std::abs(a / b - 1.0) : (a > 0 ? INFINITY : 0.0);
    r = std::max(r, e);
  }
  return r;
}

void RotorSteadyState::HubLoads() noexcept {
  const int n = p_.rotor_steps_per_rev, nb = blade_.params().blades, shift = n / nb;
  for (int k = 0; k < n; ++k) {
    Eigen::Matrix<double, 1, kLoads> sum = Eigen::Matrix<double, 1, kLoads>::Zero();
    for (int b = 0; b < nb; ++b) {
      const int kb = (k + b * shift) % n;
      const double a = dpsi_ * kb, c = std::cos(a), s = std::sin(a);
      const auto r = hist_.root_loads.row(kb);
      sum(0) += c * r(0) - s * r(1);
      sum(1) += s * r(0) + c * r(1);
      sum(2) += r(2);
      sum(3) += c * r(3) - s * r(4);
      sum(4) += s * r(3) + c * r(4);
      sum(5) += r(5);
    }
    hist_.hub_loads.row(k) = sum;
  }
}

// The vector extrapolation's bookkeeping over one Run (see the header).
struct RotorSteadyState::Extrapolation {
  int m = 0, collected = 0;
  bool accelerate = false, jumped = false;
  double last_step_norm = INFINITY;
  ModalState scale;  // [1; 1/Ω]: the rates in the units of the displacements
};

const RotorSteadyState::Result& RotorSteadyState::Run(const ModalState* z0) noexcept {
  result_ = Result{};
  z_ = z0 ? *z0 : ModalState::Zero();
  damper_->Reset();
  f_bar_ = 0;
  const double pa = std::hypot(p_.p1, p_.p2);
  result_.min_opening_analytic = 1.0 - pa;
  result_.feasible = result_.min_opening_analytic >= p_.x_v_min;
  std::int64_t step = 0;
  // Vector extrapolation (RRE) of the revolution-start states: see the header.
  Extrapolation x;
  x.m = p_.extrapolation_revolutions;
  x.accelerate = x.m > 0;
  x.scale << Eigen::Matrix<double, structures::kBladeModes, 1>::Ones(),
      Eigen::Matrix<double, structures::kBladeModes, 1>::Constant(1.0 / omega_);
  if (x.accelerate) xs_.col(x.collected++) = z_.cwiseProduct(x.scale);
  for (int rev = 1; rev <= p_.max_revolutions; ++rev) {
    peak_force_rev_ = 0;
    min_opening_rev_ = INFINITY;
    if (!Revolution(step)) {
      result_.healthy = false;
      result_.revolutions = rev;
      result_.residual = INFINITY;
      return result_;
    }
    result_.revolutions = rev;
    // Eq. (14) between two revolutions of one trajectory (not across an extrapolation jump).
    result_.residual = (rev >= 2 && !x.jumped) ? PeriodicityResidual(hist_.q, q_prev_) : INFINITY;
    q_prev_ = hist_.q;
    x.jumped = false;
    if (result_.residual <= p_.periodicity_threshold) {
      result_.converged = true;
      break;
    }
    if (stop_ && stop_->load()) break;
    if (x.accelerate) CollectRevolutionStart(x);
  }
  result_.peak_force = peak_force_rev_;
  result_.min_opening = min_opening_rev_;
  double pv = 0;
  for (double v : hist_.piston_velocity) pv = std::max(pv, std::abs(v));
  result_.peak_piston_velocity = pv;
  HubLoads();
  return result_;
}

bool RotorSteadyState::Revolution(std::int64_t& step) noexcept {
  for (int k = 0; k < p_.rotor_steps_per_rev; ++k, ++step) {
    StepRotor(step, k);
    if (!damper_->healthy() || !z_.allFinite() || !std::isfinite(f_bar_)) return false;
  }
  return true;
}

void RotorSteadyState::CollectRevolutionStart(Extrapolation& x) noexcept {
  xs_.col(x.collected++) = z_.cwiseProduct(x.scale);
  if (x.collected != x.m + 2) return;
  Extrapolate(x);
  x.collected = 0;
  if (x.accelerate) xs_.col(x.collected++) = z_.cwiseProduct(x.scale);
}

void RotorSteadyState::Extrapolate(Extrapolation& x) noexcept {
  // RRE: γ minimizing |Σ γ_i Δx_i| with Σ γ_i = 1; the new start state Σ γ_i x_i.
  const int c = x.m + 1;
  Eigen::Matrix<double, 2 * structures::kBladeModes, kMaxExtrapolation + 1> u;
  u.setZero();
  for (int i = 0; i < c; ++i) u.col(i) = xs_.col(i + 1) - xs_.col(i);
  const double step_norm = u.col(c - 1).norm();
  if (step_norm > x.last_step_norm) {
    x.accelerate = false;  // the previous jump did not help: plain iteration from here on
    return;
  }
  Eigen::Matrix<double, kMaxExtrapolation + 1, kMaxExtrapolation + 1> g =
      Eigen::Matrix<double, kMaxExtrapolation + 1, kMaxExtrapolation + 1>::Identity();
  g.topLeftCorner(c, c) = u.leftCols(c).transpose() * u.leftCols(c);
  const double ridge = 1e-14 * g.topLeftCorner(c, c).trace() + 1e-300;
  for (int i = 0; i < c; ++i) g(i, i) += ridge;
  Eigen::Matrix<double, kMaxExtrapolation + 1, 1> ones = Eigen::Matrix<double, kMaxExtrapolation + 1, 1>::Zero();
  ones.head(c).setOnes();
  Eigen::Matrix<double, kMaxExtrapolation + 1, 1> y = g.ldlt().solve(ones);
  const double sum = y.head(c).sum();
  if (std::isfinite(sum) && sum != 0) {
    ModalState z = ModalState::Zero();
    for (int i = 0; i < c; ++i) z += (y(i) / sum) * xs_.col(i);
    z_ = z.cwiseQuotient(x.scale);
    x.jumped = true;
    ++result_.extrapolations;
  }
  x.last_step_norm = step_norm;
}

Harmonic RotorSteadyState::HubHarmonic(int load, int n) const {
  return HarmonicOf(hist_.hub_loads.data() + load, p_.rotor_steps_per_rev, n, kLoads);
}

double RotorSteadyState::JXY() const {
  const int nb = blade_.params().blades;
  const Harmonic x = HubHarmonic(0, nb), y = HubHarmonic(1, nb);
  return std::sqrt(x.cos * x.cos + x.sin * x.sin + y.cos * y.cos + y.sin * y.sin);
}

}  // namespace rths::hybrid
