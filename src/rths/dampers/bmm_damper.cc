#include "rths/dampers/bmm_damper.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

#include "rths/core/error.h"
#include "rths/dampers/sdirk2.h"

namespace rths::dampers {
namespace {

constexpr double kKelvin = 273.15;
// Newton scaling of [P1, P2, Q, x_r, v_r]: a typical magnitude of each change.
constexpr std::array<double, 5> kScale = {1e5, 1e5, 1e-5, 1e-3, 1e-2};
// Floor of P2 in the gas law (Pa): keeps Vg finite if a wild input drives P2 to 0.
constexpr double kMinGasPressure = 1e3;

using Mat5 = Eigen::Matrix<double, 5, 5>;
using Vec5 = Eigen::Matrix<double, 5, 1>;

}  // namespace

// --- parameters ---------------------------------------------------------------------------------

void BmmParams::Validate(std::string_view file, std::string_view prefix) const {
  const auto key = [&](const char* f) { return fmt::format("{}.{}", prefix, f); };
  const auto positive = [&](const char* f, double v, double max) {
    if (!(v > 0.0 && v <= max)) {
      throw ConfigError::At(file, key(f), fmt::format("{}", v), "out of range",
                            fmt::format("a number in (0, {}] (SI)", max));
    }
  };
  const auto nonneg = [&](const char* f, double v, double max) {
    if (!(v >= 0.0 && v <= max)) {
      throw ConfigError::At(file, key(f), fmt::format("{}", v), "out of range",
                            fmt::format("a number in [0, {}] (SI)", max));
    }
  };
  positive("annulus_length", annulus_length, 10.0);
  positive("effective_length", effective_length, 10.0);
  positive("gap", gap, 0.1);
  positive("piston_area", piston_area, 10.0);
  positive("rod_area", rod_area, 10.0);
  if (!(rod_area < piston_area)) {
    throw ConfigError::At(file, key("rod_area"), fmt::format("{}", rod_area),
                          fmt::format("must be smaller than piston_area = {}", piston_area),
                          "0 < rod_area < piston_area (m²)");
  }
  positive("gap_area", gap_area, 10.0);
  positive("bulk_modulus", bulk_modulus, 1e12);
  if (!(adiabatic_index >= 1.0 && adiabatic_index <= 2.0)) {
    throw ConfigError::At(file, key("adiabatic_index"), fmt::format("{}", adiabatic_index),
                          "out of range", "[1, 2] (1 isothermal, 1.4 diatomic adiabatic)");
  }
  positive("equivalent_mass", equivalent_mass, 1e4);
  positive("density", density, 1e5);
  positive("chamber1_volume", chamber1_volume, 10.0);
  positive("chamber2_volume", chamber2_volume, 10.0);
  positive("gas_volume", gas_volume, 10.0);
  positive("gas_pressure", gas_pressure, 1e9);
  positive("tanh_gain", tanh_gain, 1e15);
  positive("friction_gain", friction_gain, 1e9);
  nonneg("friction_force", friction_force, 1e9);
  if (!(std::isfinite(correction_force) && std::abs(correction_force) <= 1e9)) {
    throw ConfigError::At(file, key("correction_force"), fmt::format("{}", correction_force),
                          "out of range", "a finite force in [-1e9, 1e9] N");
  }
  positive("maxwell_stiffness", maxwell_stiffness, 1e15);
  if (!(delta > 0.0 && delta < 1.0)) {
    throw ConfigError::At(file, key("delta"), fmt::format("{}", delta), "out of range",
                          "0 < δ = τ1/τ3 < 1");
  }
  if (!(alpha > 0.0 && alpha <= 1.0)) {
    throw ConfigError::At(file, key("alpha"), fmt::format("{}", alpha), "out of range",
                          "0 < α = μ2/μ1 <= 1");
  }
  positive("viscosity", viscosity, 1e6);
  positive("i_max", i_max, 100.0);
  for (double a : yield_stress_cubic) {
    if (!std::isfinite(a)) {
      throw ConfigError::At(file, key("yield_stress_cubic"), fmt::format("{}", a),
                            "coefficients must be finite", "[a0, a1, a2, a3] in Pa, Pa/A, ...");
    }
  }
  // τ1(I) >= 0 on [0, i_max] (sampled densely; a cubic has at most two extrema).
  for (int k = 0; k <= 1000; ++k) {
    const double i = i_max * k / 1000.0;
    const auto& a = yield_stress_cubic;
    const double t = a[0] + i * (a[1] + i * (a[2] + i * a[3]));
    if (t < -1e-9 * (std::abs(a[0]) + std::abs(a[1]) + std::abs(a[2]) + std::abs(a[3]))) {
      throw ConfigError::At(
          file, key("yield_stress_cubic"),
          fmt::format("[{}, {}, {}, {}]", a[0], a[1], a[2], a[3]),
          fmt::format("τ1({:.4g} A) = {:.4g} Pa is negative", i, t),
          fmt::format("a cubic in |I| that is >= 0 on [0, {}] A", i_max));
    }
  }
  if (!(temperature_C >= -60.0 && temperature_C <= 200.0)) {
    throw ConfigError::At(file, key("temperature_C"), fmt::format("{}", temperature_C),
                          "out of range", "[-60, 200] °C");
  }
  if (!(reference_temperature_C >= -60.0 && reference_temperature_C <= 200.0)) {
    throw ConfigError::At(file, key("reference_temperature_C"),
                          fmt::format("{}", reference_temperature_C), "out of range",
                          "[-60, 200] °C");
  }
  nonneg("viscosity_activation_K", viscosity_activation_K, 1e5);
  if (viscosity_law == ViscosityLaw::kAstmD341) {
    // Walther's form holds for ν >= 2 mm²/s (header comment); the points must be distinct and
    // the viscosity must fall with temperature (B > 0).
    const auto point = [&](const char* tk, double t, const char* vk, double v) {
      if (!(t >= -60.0 && t <= 200.0)) {
        throw ConfigError::At(file, key(tk), fmt::format("{}", t), "out of range", "[-60, 200] °C");
      }
      if (!(v >= 2.0 && v <= 1e6)) {
        throw ConfigError::At(file, key(vk), fmt::format("{}", v), "out of range",
                              "a kinematic viscosity in [2, 1e6] mm²/s (Walther/ASTM D341 form)");
      }
    };
    point("carrier_kv1_C", carrier_kv1_C, "carrier_kv1_mm2_s", carrier_kv1_mm2_s);
    point("carrier_kv2_C", carrier_kv2_C, "carrier_kv2_mm2_s", carrier_kv2_mm2_s);
    if (!(std::abs(carrier_kv2_C - carrier_kv1_C) >= 1.0)) {
      throw ConfigError::At(file, key("carrier_kv2_C"), fmt::format("{}", carrier_kv2_C),
                            fmt::format("must differ from carrier_kv1_C = {} by at least 1 K",
                                        carrier_kv1_C),
                            "two distinct temperatures, °C");
    }
    const bool hot2 = carrier_kv2_C > carrier_kv1_C;
    const double v_cold = hot2 ? carrier_kv1_mm2_s : carrier_kv2_mm2_s;
    const double v_hot = hot2 ? carrier_kv2_mm2_s : carrier_kv1_mm2_s;
    if (!(v_cold > v_hot)) {
      throw ConfigError::At(file, key("carrier_kv2_mm2_s"), fmt::format("{}", carrier_kv2_mm2_s),
                            fmt::format("the viscosity at the higher temperature must be the lower "
                                        "({} mm²/s at {} °C, {} mm²/s at {} °C)",
                                        carrier_kv1_mm2_s, carrier_kv1_C, carrier_kv2_mm2_s,
                                        carrier_kv2_C),
                            "a liquid whose viscosity falls as it warms");
    }
  }
  if (!(yield_stress_temp_coeff >= 0.0 && yield_stress_temp_coeff <= 0.05)) {
    throw ConfigError::At(file, key("yield_stress_temp_coeff"),
                          fmt::format("{}", yield_stress_temp_coeff), "out of range",
                          "[0, 0.05] per K");
  }
  nonneg("field_time_constant", field_time_constant, 10.0);
  if (substeps < 1 || substeps > 1024) {
    throw ConfigError::At(file, key("substeps"), fmt::format("{}", substeps), "out of range",
                          "integer 1..1024");
  }
  if (newton_max_iterations < 2 || newton_max_iterations > 200) {
    throw ConfigError::At(file, key("newton_max_iterations"),
                          fmt::format("{}", newton_max_iterations), "out of range",
                          "integer 2..200");
  }
  if (!(newton_tolerance > 0.0 && newton_tolerance <= 1e-3)) {
    throw ConfigError::At(file, key("newton_tolerance"), fmt::format("{}", newton_tolerance),
                          "out of range", "(0, 1e-3]");
  }
}

double BmmParams::YieldStressAt(double current) const noexcept {
  const double i = std::clamp(std::abs(current), 0.0, i_max);
  const auto& a = yield_stress_cubic;
  return std::max(0.0, a[0] + i * (a[1] + i * (a[2] + i * a[3])));
}

double BmmParams::CarrierKinematicViscosity(double t) const noexcept {
  // Walther / ASTM D341: log10 log10(ν + 0.7) = A − B log10 T (header comment).
  const auto z = [](double v) { return std::log10(std::log10(v + 0.7)); };
  const double x1 = std::log10(carrier_kv1_C + kKelvin), x2 = std::log10(carrier_kv2_C + kKelvin);
  const double b = (z(carrier_kv1_mm2_s) - z(carrier_kv2_mm2_s)) / (x2 - x1);
  const double a = z(carrier_kv1_mm2_s) + b * x1;
  return std::pow(10.0, std::pow(10.0, a - b * std::log10(t + kKelvin))) - 0.7;
}

double BmmParams::ViscosityFactor(double t) const noexcept {
  if (viscosity_law == ViscosityLaw::kAstmD341) {
    if (t == reference_temperature_C) return 1.0;
    return CarrierKinematicViscosity(t) / CarrierKinematicViscosity(reference_temperature_C);
  }
  return std::exp(viscosity_activation_K *
                  (1.0 / (t + kKelvin) - 1.0 / (reference_temperature_C + kKelvin)));
}

double BmmParams::YieldStressFactor(double t) const noexcept {
  return std::max(0.0, 1.0 - yield_stress_temp_coeff * (t - reference_temperature_C));
}

BmmParams Seed003BmmParams() { return BmmParams{}; }

// --- Eq. (9): the bi-plastic Bingham wall stress -----------------------------------------------

double BiplasticWallStress(const BmmFluid& f, double n, double* slope, int* iterations) noexcept {
  if (iterations) *iterations = 0;
  n = std::max(0.0, n);
  const double d = f.delta;
  const double n3 = f.tau3 * (1.0 - 1.5 * d + 0.5 * d * d * d);
  double b, c, db;
  if (n <= n3) {
    b = 1.5 * f.tau1 + n;
    c = 0.5 * f.tau1 * f.tau1 * f.tau1;
    db = 1.0;
  } else {
    b = 1.5 * f.tau2 + f.alpha * n;
    c = 0.5 * f.tau3 * f.tau3 * f.tau3 * (1.0 - f.alpha * (1.0 - d * d * d));
    db = f.alpha;
  }
  if (!(b > 0.0)) {  // τ1 = 0 and no flow
    if (slope) *slope = db;
    return 0.0;
  }
  if (c <= 0.0) {  // τ1 = 0: Newtonian, τ_w = B
    if (slope) *slope = db;
    return b;
  }
  // Start on the right of the largest root, where the cubic is increasing and convex.
  double tau = b;
  if (n <= n3 && f.tau1 > 0.0) {
    // Near the double root at N = 0: τ_w <= τ1 (1 + s/(1 − s)), s = √(2N/(3τ1)) (there f = ε³ >= 0).
    const double s = std::sqrt(2.0 * n / (3.0 * f.tau1));
    if (s < 0.5) tau = std::min(b, f.tau1 / (1.0 - s));
    if (n == 0.0) {
      if (slope) *slope = 0.0;  // unbounded (∝ N^-1/2); callers multiply it by tanh(k_p Q) = 0
      return f.tau1;
    }
  }
  int it = 0;
  for (; it < 100; ++it) {
    const double fv = tau * tau * (tau - b) + c;
    const double fp = tau * (3.0 * tau - 2.0 * b);
    if (!(fp > 0.0)) break;
    const double step = fv / fp;
    tau -= step;
    if (std::abs(step) <= 1e-15 * tau) break;
  }
  if (iterations) *iterations = it + 1;
  if (slope) {
    const double den = 3.0 * tau - 2.0 * b;
    *slope = den > 0.0 ? db * tau / den : 0.0;
  }
  return tau;
}

// --- the damper ---------------------------------------------------------------------------------

BmmDamper::BmmDamper(const BmmParams& params) : params_((params.Validate(), params)) {
  width_ = params_.gap_area / params_.gap;
  Reset();
}

void BmmDamper::Reset() {
  const auto& p = params_;
  y_ = {p.gas_pressure, p.gas_pressure, 0.0, -p.correction_force / p.maxwell_stiffness, 0.0};
  i_f_ = 0.0;
  current_ = 0.0;
  force_ = p.correction_force;
  healthy_ = true;
  newton_failures_ = 0;
  newton_iterations_ = 0;
}

void BmmDamper::set_temperature_C(double t) noexcept {
  if (std::isfinite(t)) params_.temperature_C = std::clamp(t, -60.0, 200.0);
}

BmmFluid BmmDamper::FluidAt(double i) const noexcept {
  const auto& p = params_;
  BmmFluid f;
  f.tau1 = p.YieldStressAt(i) * p.YieldStressFactor(p.temperature_C);
  f.tau3 = f.tau1 / p.delta;
  f.tau2 = f.tau3 * (1.0 - p.alpha * (1.0 - p.delta));
  f.mu1 = p.viscosity * p.ViscosityFactor(p.temperature_C);
  f.alpha = p.alpha;
  f.delta = p.delta;
  return f;
}

double BmmDamper::GapPressureDrop(const BmmFluid& f, double q, double* derivative) const noexcept {
  const auto& p = params_;
  const double dn_dq = 6.0 * f.mu1 / (width_ * p.gap * p.gap);
  double slope = 0.0;
  const double tau = BiplasticWallStress(f, dn_dq * std::abs(q), derivative ? &slope : nullptr);
  const double k = 2.0 * p.effective_length / p.gap;
  const double dpl = k * tau;
  const double th = std::tanh(p.tanh_gain * q);
  if (derivative) {
    // d/dQ [Δp_L(|Q|) tanh(k_p Q)] = Δp_L k_p sech² + Δp_L'(|Q|) |tanh(k_p Q)|.
    *derivative = dpl * p.tanh_gain * (1.0 - th * th) + k * slope * dn_dq * std::abs(th);
  }
  return dpl * th;
}

double BmmDamper::BinghamForce(const State& y) const noexcept {
  const auto& p = params_;
  return (p.piston_area - p.rod_area) * (y[0] - y[1]) +
         p.friction_force * std::tanh(p.friction_gain * y[4]) + p.correction_force;
}

void BmmDamper::Rhs(const State& y, double xk, const BmmFluid& fl, State* f,
                    Jacobian* jac) const noexcept {
  const auto& p = params_;
  const double aa = p.piston_area - p.rod_area;
  const double p1 = y[0], p2 = y[1], q = y[2], xr = y[3], vr = y[4];
  // Chamber 1, Eq. (3): the volume kept positive (1 % of V10) against wild inputs.
  const double v1 = std::max(p.chamber1_volume - xr * aa, 0.01 * p.chamber1_volume);
  const double n1 = vr * aa - q;
  // Chamber 2 with the gas accumulator, Eq. (5)–(7).
  const bool clamped = p2 < kMinGasPressure;
  const double p2c = clamped ? kMinGasPressure : p2;
  const double n = p.adiabatic_index;
  const double vg = p.gas_volume * std::pow(p.gas_pressure / p2c, 1.0 / n);
  const double d2 = std::max(p.chamber2_volume + xr * p.piston_area + p.gas_volume - vg +
                                 p.bulk_modulus * vg / (n * p2c),
                             0.01 * p.chamber2_volume);
  const double n2 = p.bulk_modulus * (q - p.piston_area * vr);
  // Gap, Eq. (8)–(11).
  double ddp = 0.0;
  const double dp = GapPressureDrop(fl, q, jac ? &ddp : nullptr);
  const double g = p.gap_area / (p.density * p.annulus_length);
  // Piston, Eq. (13)–(14).
  const double thf = std::tanh(p.friction_gain * vr);
  const double m = p.equivalent_mass;
  (*f)[0] = p.bulk_modulus / v1 * n1;
  (*f)[1] = n2 / d2;
  (*f)[2] = g * (p1 - p2 - dp);
  (*f)[3] = vr;
  (*f)[4] = (p.maxwell_stiffness * (xk - xr) - aa * (p1 - p2) - p.friction_force * thf -
             p.correction_force) / m;
  if (!jac) return;
  auto& j = *jac;
  for (auto& row : j) row.fill(0.0);
  j[0][2] = -p.bulk_modulus / v1;
  j[0][3] = p.bulk_modulus * n1 * aa / (v1 * v1);
  j[0][4] = p.bulk_modulus * aa / v1;
  // dD2/dP2 = −dVg/dP2 + (β/n)(dVg/dP2 / P2 − Vg/P2²), dVg/dP2 = −Vg/(n P2).
  const double dvg = clamped ? 0.0 : -vg / (n * p2c);
  const double dd2 = clamped ? 0.0 : -dvg + p.bulk_modulus / n * (dvg / p2c - vg / (p2c * p2c));
  j[1][1] = -n2 * dd2 / (d2 * d2);
  j[1][2] = p.bulk_modulus / d2;
  j[1][3] = -n2 * p.piston_area / (d2 * d2);
  j[1][4] = -p.bulk_modulus * p.piston_area / d2;
  j[2][0] = g;
  j[2][1] = -g;
  j[2][2] = -g * ddp;
  j[3][4] = 1.0;
  j[4][0] = -aa / m;
  j[4][1] = aa / m;
  j[4][3] = -p.maxwell_stiffness / m;
  j[4][4] = -p.friction_force * p.friction_gain * (1.0 - thf * thf) / m;
}

void BmmDamper::SolveStage(double a, const State& b, double xk, const BmmFluid& fl,
                           State* y) noexcept {
  State f;
  Jacobian jac;
  // Scaled residual r = D⁻¹ (Y − b − a f(Y)).
  const auto residual = [&](const State& yy, State* ff, Jacobian* jj, Vec5* r) {
    Rhs(yy, xk, fl, ff, jj);
    for (int i = 0; i < kStates; ++i) (*r)(i) = (yy[i] - b[i] - a * (*ff)[i]) / kScale[i];
  };
  Vec5 r;
  residual(*y, &f, &jac, &r);
  bool converged = false;
  for (int it = 0; it < params_.newton_max_iterations; ++it) {
    ++newton_iterations_;
    // Scaled Newton matrix D⁻¹ (I − a J) D.
    Mat5 m;
    for (int i = 0; i < kStates; ++i) {
      for (int k = 0; k < kStates; ++k) {
        m(i, k) = ((i == k ? 1.0 : 0.0) - a * jac[i][k]) * kScale[k] / kScale[i];
      }
    }
    const Vec5 dz = m.partialPivLu().solve(-r);
    if (!dz.allFinite()) break;
    // Backtracking on the scaled residual norm (at most 6 halvings).
    const double r0 = r.squaredNorm();
    double lambda = 1.0;
    State trial;
    Vec5 rt;
    for (int ls = 0; ls < 7; ++ls) {
      for (int i = 0; i < kStates; ++i) trial[i] = (*y)[i] + lambda * dz(i) * kScale[i];
      residual(trial, &f, nullptr, &rt);
      if (rt.allFinite() && (rt.squaredNorm() < r0 || ls == 6)) break;
      lambda *= 0.5;
    }
    *y = trial;
    if (lambda * dz.cwiseAbs().maxCoeff() <= params_.newton_tolerance) {
      converged = true;
      break;
    }
    residual(*y, &f, &jac, &r);
  }
  if (!converged) ++newton_failures_;
}

void BmmDamper::Substep(double h, double xk0, double xk1, double i0, double i1) noexcept {
  const double a = h * kSdirk2Gamma;
  // Stage 1 at t_n + γh.
  const BmmFluid f1 = FluidAt(i0 + kSdirk2Gamma * (i1 - i0));
  State y1 = y_;
  SolveStage(a, y_, xk0 + kSdirk2Gamma * (xk1 - xk0), f1, &y1);
  State k1;
  for (int i = 0; i < kStates; ++i) k1[i] = (y1[i] - y_[i]) / a;
  // Stage 2 at t_n + h; stiffly accurate: the new state is the stage value.
  const BmmFluid f2 = FluidAt(i1);
  State b;
  for (int i = 0; i < kStates; ++i) b[i] = y_[i] + h * (1.0 - kSdirk2Gamma) * k1[i];
  State y2 = b;
  SolveStage(a, b, xk1, f2, &y2);
  y_ = y2;
  force_ = params_.maxwell_stiffness * (xk1 - y_[3]);
}

void BmmDamper::Advance(double h, const Motion& m0, const Motion& m1, double command) noexcept {
  if (!healthy_ || !(h > 0.0) || !std::isfinite(h)) return;
  const double cmd = std::isfinite(command) ? std::min(std::abs(command), params_.i_max) : 0.0;
  current_ = cmd;
  const int ns = params_.substeps;
  const double hs = h / ns;
  const double tf = params_.field_time_constant;
  const double decay = tf > 0.0 ? std::exp(-hs / tf) : 0.0;
  for (int k = 0; k < ns; ++k) {
    const double s0 = static_cast<double>(k) / ns;
    const double s1 = static_cast<double>(k + 1) / ns;
    const double i0 = i_f_;
    i_f_ = cmd + (i_f_ - cmd) * decay;  // exact for a held command
    Substep(hs, m0.x + s0 * (m1.x - m0.x), m0.x + s1 * (m1.x - m0.x), i0, i_f_);
  }
  bool finite = std::isfinite(force_);
  for (double v : y_) finite = finite && std::isfinite(v);
  if (!finite) healthy_ = false;
}

}  // namespace rths::dampers
