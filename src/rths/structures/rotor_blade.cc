#include "rths/structures/rotor_blade.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "rths/core/error.h"

namespace rths::structures {
void RotorBladeParams::Validate(std::string_view where) const {
  RequireValue(blades >= 1, where, "blades", blades, "must be at least 1");
  RequireValue(std::isfinite(rotor_speed) && rotor_speed > 0, where, "rotor_speed", rotor_speed,
               "must be a finite positive angular speed (rad/s)");
  for (int i = 0; i < kBladeModes; ++i) {
    const BladeMode& m = modes[i];
    const std::string k = fmt::format("modes[{}]", i);
    RequireValue(std::isfinite(m.frequency_per_rev) && m.frequency_per_rev > 0, where,
                 k + ".frequency_per_rev", m.frequency_per_rev, "must be finite and positive");
    RequireValue(std::isfinite(m.damping_ratio) && m.damping_ratio >= 0 && m.damping_ratio < 1,
                 where, k + ".damping_ratio", m.damping_ratio, "must be in [0, 1)");
    RequireValue(std::isfinite(m.inertia) && m.inertia > 0, where, k + ".inertia", m.inertia,
                 "must be finite and positive (kg m^2)");
    RequireValue(std::isfinite(m.flap_rotation), where, k + ".flap_rotation", m.flap_rotation,
                 "must be finite");
    RequireValue(std::isfinite(m.lag_rotation), where, k + ".lag_rotation", m.lag_rotation,
                 "must be finite");
    RequireValue(std::isfinite(m.twist_rotation), where, k + ".twist_rotation", m.twist_rotation,
                 "must be finite");
  }
  int flap = 0, lag = 0, twist = 0;
  for (const BladeMode& m : modes)
    (m.kind == BladeModeKind::kFlap ? flap : m.kind == BladeModeKind::kLag ? lag : twist) += 1;
  if (flap != 4 || lag != 3 || twist != 1)
    throw ConfigError::At(where, "modes[].kind",
                          fmt::format("{} flap, {} lag, {} twist", flap, lag, twist),
                          "the blade model has eight modes", "4 flap, 3 lag, 1 twist (any order)");
  for (auto [v, key] :
       {std::pair{beta0, "beta0"}, {zeta0, "zeta0"}, {theta0, "theta0"}, {a1, "a1"}, {b1, "b1"}})
    RequireValue(std::isfinite(v) && std::abs(v) < std::numbers::pi / 2, where, key, v,
                 "must be a finite angle below pi/2 in magnitude (rad)");
  RequireValue(hinge.allFinite() && hub_attachment.allFinite() && damper_arm.allFinite(), where,
               "geometry", 0.0, "hinge, hub_attachment and damper_arm must be finite");
  RequireValue((hinge + damper_arm - hub_attachment).norm() > 1e-3, where, "hub_attachment",
               (hinge + damper_arm - hub_attachment).norm(),
               "damper attachment points must be at least 1 mm apart");
  if (rf_cos.rows() != kBladeModes || rf_sin.rows() != kBladeModes ||
      rf_cos.cols() != rf_sin.cols() || rf_cos.cols() < 1)
    throw ConfigError::At(
        where, "rf_cos/rf_sin",
        fmt::format("{}x{} and {}x{}", rf_cos.rows(), rf_cos.cols(), rf_sin.rows(), rf_sin.cols()),
        "must both be 8 x (K+1) with K >= 0");
  RequireValue(rf_cos.allFinite() && rf_sin.allFinite(), where, "rf_cos/rf_sin", 0.0,
               "have a non-finite entry");
  if (root_load_cos.size() > 0 || root_load_sin.size() > 0) {
    if (root_load_cos.rows() != 6 || root_load_sin.rows() != 6 ||
        root_load_cos.cols() != root_load_sin.cols())
      throw ConfigError::At(where, "root_load_cos/root_load_sin",
                            fmt::format("{}x{} and {}x{}", root_load_cos.rows(),
                                        root_load_cos.cols(), root_load_sin.rows(),
                                        root_load_sin.cols()),
                            "must both be 6 x (K+1)");
    RequireValue(root_load_cos.allFinite() && root_load_sin.allFinite(), where,
                 "root_load_cos/root_load_sin", 0.0, "have a non-finite entry");
  }
  RequireValue(root_load_steady.allFinite() && root_load_displacement.allFinite() &&
                   root_load_acceleration.allFinite(),
               where, "root_load", 0.0, "has a non-finite entry");
}

RotorBladeParams RepresentativeBlade5b3p5Hz() {
  // Representative, not measured: a medium/heavy articulated five-bladed rotor, R ≈ 9.3 m,
  // 210 rpm, blade mass ≈ 150 kg, hinge offset 0.28 m. Modes ordered by frequency; the
  // inertias are per unit modal coordinate, the rotations are those at the damper arm.
  RotorBladeParams p;
  p.name = "blade_5b_3p5hz";
  p.blades = 5;
  p.rotor_speed = 2.0 * std::numbers::pi * 3.5;
  using K = BladeModeKind;
  //          name      kind       λ/rev  ν     I(kg m²) w      v      t
  p.modes = {{{"lag1", K::kLag, 0.27, 0.010, 4200.0, 0.00, 1.00, 0.00},
              {"flap1", K::kFlap, 1.03, 0.300, 4200.0, 1.00, 0.02, 0.00},
              {"flap2", K::kFlap, 2.75, 0.100, 900.0, 0.12, 0.01, 0.01},
              {"lag2", K::kLag, 4.30, 0.020, 1500.0, 0.00, 0.10, 0.00},
              {"flap3", K::kFlap, 4.95, 0.060, 700.0, -0.06, 0.00, 0.02},
              {"twist1", K::kTwist, 5.60, 0.040, 2.5, 0.00, 0.00, 0.05},
              {"flap4", K::kFlap, 8.20, 0.050, 500.0, 0.04, 0.00, 0.01},
              {"lag3", K::kLag, 12.60, 0.030, 1000.0, 0.00, 0.05, 0.00}}};
  p.beta0 = 0.07;   // 4.0° coning
  p.zeta0 = -0.02;  // 1.1° steady lag
  p.theta0 = 0.14;  // 8.0° collective
  p.a1 = 0.03;      // lateral cyclic
  p.b1 = -0.05;     // longitudinal cyclic
  p.hinge = {0.28, 0.0, 0.0};
  p.damper_arm = {0.32, 0.17, -0.02};
  p.hub_attachment = {0.12, 0.19, 0.0};
  // RF harmonics k = 0..6 (units of I_i): 1/rev dominant, 4–6/rev for the 5/rev hub loads.
  p.rf_cos.resize(kBladeModes, 7);
  p.rf_sin.resize(kBladeModes, 7);
  p.rf_cos << 0.0, 273.0, 20.0, 8.0, 4.0, 3.0, 2.0,  //
      0.0, 30.0, 40.0, 12.0, 6.0, 4.0, 2.0,          //
      0.0, 10.0, 25.0, 15.0, 8.0, 4.0, 2.0,          //
      0.0, 15.0, 10.0, 8.0, 10.0, 6.0, 4.0,          //
      0.0, 4.0, 6.0, 6.0, 8.0, 6.0, 3.0,             //
      0.0, 0.05, 0.03, 0.02, 0.02, 0.015, 0.01,      //
      0.0, 2.0, 2.0, 3.0, 3.0, 4.0, 3.0,             //
      0.0, 3.0, 2.0, 2.0, 2.0, 3.0, 3.0;
  p.rf_sin << 0.0, 150.0, -10.0, 5.0, -3.0, 2.0, -1.5,  //
      0.0, -20.0, 25.0, -8.0, 5.0, -3.0, 1.5,           //
      0.0, -6.0, 15.0, -10.0, 6.0, -3.0, 1.5,           //
      0.0, 8.0, -6.0, 5.0, -7.0, 4.0, -3.0,             //
      0.0, -3.0, 4.0, -4.0, 5.0, -4.0, 2.0,             //
      0.0, 0.03, -0.02, 0.015, -0.015, 0.01, -0.01,     //
      0.0, -1.5, 1.5, -2.0, 2.0, -3.0, 2.0,             //
      0.0, 2.0, -1.5, 1.5, -1.5, 2.0, -2.0;
  // Root loads at the hub centre, rotating frame. Steady: centrifugal 290 kN, thrust share 26 kN,
  // in-plane drag 2 kN, moments from the hinge offset e: M_y = −e F_z, M_z = e F_y.
  const double e = p.hinge.x(), fcf = 290e3, rg = 7.0;
  p.root_load_steady << fcf, -2.0e3, 26.0e3, 0.0, -e * 26.0e3, e * -2.0e3;
  ApplyHingeRootLoadModel(p, fcf, e, rg);
  return p;
}

void ApplyHingeRootLoadModel(RotorBladeParams& p, double fcf, double e, double rg) {
  p.root_load_displacement.setZero();
  p.root_load_acceleration.setZero();
  for (int i = 0; i < kBladeModes; ++i) {
    const BladeMode& m = p.modes[i];
    // Tension tilted by the hinge rotations: F_z = F_cf β, F_y = F_cf ζ; moments through e.
    p.root_load_displacement(2, i) = fcf * m.flap_rotation;
    p.root_load_displacement(1, i) = fcf * m.lag_rotation;
    p.root_load_displacement(4, i) = -e * fcf * m.flap_rotation;
    p.root_load_displacement(5, i) = e * fcf * m.lag_rotation;
    // Inertial shears −S_i φ̈ with first mass moments S_i = I_i·(rotation)/r_g.
    p.root_load_acceleration(2, i) = -m.inertia * m.flap_rotation / rg;
    p.root_load_acceleration(1, i) = -m.inertia * m.lag_rotation / rg;
    p.root_load_acceleration(4, i) = e * m.inertia * m.flap_rotation / rg;
    p.root_load_acceleration(5, i) = -e * m.inertia * m.lag_rotation / rg;
  }
}

RotorBlade::RotorBlade(RotorBladeParams p) : p_(std::move(p)) {
  p_.Validate(p_.name);
  for (int i = 0; i < kBladeModes; ++i) {
    const BladeMode& m = p_.modes[i];
    lambda_omega_(i) = m.frequency_per_rev * p_.rotor_speed;
    two_nu_lambda_omega_(i) = 2.0 * m.damping_ratio * lambda_omega_(i);
    inv_inertia_(i) = 1.0 / m.inertia;
    w_(i) = m.flap_rotation;
    v_(i) = m.lag_rotation;
    t_(i) = m.twist_rotation;
  }
}

ModalVector RotorBlade::NaturalFrequencies() const { return lambda_omega_; }

Eigen::Matrix3d RotorBlade::FlapRotation(double b) {
  const double c = std::cos(b), s = std::sin(b);
  return (Eigen::Matrix3d() << c, 0, -s, 0, 1, 0, s, 0, c).finished();
}
Eigen::Matrix3d RotorBlade::LagRotation(double z) {
  const double c = std::cos(z), s = std::sin(z);
  return (Eigen::Matrix3d() << c, -s, 0, s, c, 0, 0, 0, 1).finished();
}
Eigen::Matrix3d RotorBlade::PitchRotation(double t) {
  const double c = std::cos(t), s = std::sin(t);
  return (Eigen::Matrix3d() << 1, 0, 0, 0, c, -s, 0, s, c).finished();
}
Eigen::Matrix3d RotorBlade::DamperGammaRotation(double g) { return LagRotation(g); }
Eigen::Matrix3d RotorBlade::DamperDeltaRotation(double d) { return FlapRotation(d); }
Eigen::Matrix3d RotorBlade::FlapRotationDerivative(double b) {
  const double c = std::cos(b), s = std::sin(b);
  return (Eigen::Matrix3d() << -s, 0, -c, 0, 0, 0, c, 0, -s).finished();
}
Eigen::Matrix3d RotorBlade::LagRotationDerivative(double z) {
  const double c = std::cos(z), s = std::sin(z);
  return (Eigen::Matrix3d() << -s, -c, 0, c, -s, 0, 0, 0, 0).finished();
}
Eigen::Matrix3d RotorBlade::PitchRotationDerivative(double t) {
  const double c = std::cos(t), s = std::sin(t);
  return (Eigen::Matrix3d() << 0, 0, 0, 0, -s, -c, 0, c, -s).finished();
}

void RotorBlade::RotorForcing(double psi, ModalVector& out) const noexcept {
  out.setZero();
  const int nk = static_cast<int>(p_.rf_cos.cols());
  for (int k = 0; k < nk; ++k) {
    const double c = std::cos(k * psi), s = std::sin(k * psi);
    for (int i = 0; i < kBladeModes; ++i) out(i) += p_.rf_cos(i, k) * c + p_.rf_sin(i, k) * s;
  }
}

HingeAngles RotorBlade::Angles(double psi, const ModalVector& phi,
                               const ModalVector& phi_dot) const noexcept {
  HingeAngles a;
  const double cp = std::cos(psi), sp = std::sin(psi), om = p_.rotor_speed;
  // Seed 000 Eq. (2)–(7).
  a.beta = p_.beta0 + w_.dot(phi);
  a.zeta = p_.zeta0 + v_.dot(phi);
  a.theta = p_.theta0 + t_.dot(phi) - p_.a1 * cp - p_.b1 * sp;
  a.beta_dot = w_.dot(phi_dot);
  a.zeta_dot = v_.dot(phi_dot);
  a.theta_dot = t_.dot(phi_dot) + om * (p_.a1 * sp - p_.b1 * cp);
  return a;
}

void RotorBlade::Kinematics(double psi, const ModalVector& phi, const ModalVector& phi_dot,
                            DamperKinematics& k) const noexcept {
  k.angles = Angles(psi, phi, phi_dot);
  const HingeAngles& a = k.angles;
  const Eigen::Matrix3d tb = FlapRotation(a.beta), tz = LagRotation(a.zeta),
                        tt = PitchRotation(a.theta);
  const Eigen::Matrix3d db = FlapRotationDerivative(a.beta), dzm = LagRotationDerivative(a.zeta),
                        dt = PitchRotationDerivative(a.theta);
  const Eigen::Vector3d& r = p_.damper_arm;
  // Eq. (8): D = B + T_β T_ζ T_θ r.
  const Eigen::Vector3d ttr = tt * r;
  const Eigen::Vector3d tzttr = tz * ttr;
  k.d = p_.hinge + tb * tzttr;
  // Partial derivatives of D with respect to β, ζ, θ (product rule, seed 001 Eq. 2).
  const Eigen::Vector3d d_beta = db * tzttr;
  const Eigen::Vector3d d_zeta = tb * (dzm * ttr);
  const Eigen::Vector3d d_theta = tb * (tz * (dt * r));
  k.d_dot = d_beta * a.beta_dot + d_zeta * a.zeta_dot + d_theta * a.theta_dot;
  k.jacobian = d_beta * w_.transpose() + d_zeta * v_.transpose() + d_theta * t_.transpose();
  // Eq. (11)–(13).
  const Eigen::Vector3d de = k.d - p_.hub_attachment;
  k.length = de.norm();
  k.delta = std::atan2(de.z(), de.x());
  k.gamma = std::atan2(de.y(), std::hypot(de.x(), de.z()));
  const Eigen::Matrix3d tdg = DamperDeltaRotation(k.delta) * DamperGammaRotation(k.gamma);
  k.axis = tdg.col(0);
  // Eq. (10): V_d = [T_γ⁻¹ T_δ⁻¹ Ḋ]_X.
  k.piston_velocity = tdg.col(0).dot(k.d_dot);
}

void RotorBlade::ModalForceExact(const DamperKinematics& k, double f,
                                 ModalVector& q) const noexcept {
  // FC = T_δ T_γ [−F_D, 0, 0]ᵀ = −F_D e;  Q = J_Dᵀ FC.
  const Eigen::Vector3d fc = -f * k.axis;
  q.noalias() = k.jacobian.transpose() * fc;
}

void RotorBlade::ModalForceSmallAngle(const DamperKinematics& k, double f,
                                      ModalVector& q) const noexcept {
  const Eigen::Vector3d fc = -f * k.axis;
  const Eigen::Vector3d& r = p_.damper_arm;
  const double be = k.angles.beta, ze = k.angles.zeta, th = k.angles.theta;
  // Seed 000 Eq. (26), T3's sign restored, T4/T6 with modal displacements r_X v_i, r_X w_i.
  const double cw = fc.x() * (-th * r.y() - r.z() - r.x() * be) + fc.z() * r.x();
  const double cv = fc.x() * (th * r.z() - r.y() - r.x() * ze) + fc.y() * r.x();
  const double ct = fc.x() * (-be * r.y() + ze * r.z()) - fc.y() * r.z() + fc.z() * r.y();
  q = cw * w_ + cv * v_ + ct * t_;
}

void RotorBlade::Acceleration(double psi, const ModalState& z, const ModalVector& q,
                              ModalVector& a) const noexcept {
  RotorForcing(psi, a);
  const double om2 = p_.rotor_speed * p_.rotor_speed;
  const auto phi = z.head<kBladeModes>();
  const auto phid = z.tail<kBladeModes>();
  // φ̈ = (Ω² RF + Q)/I − 2νλΩ φ̇ − (λΩ)² φ.
  a = (om2 * a + q).cwiseProduct(inv_inertia_) - two_nu_lambda_omega_.cwiseProduct(phid) -
      lambda_omega_.cwiseProduct(lambda_omega_).cwiseProduct(phi);
}

void RotorBlade::Derivative(double t, const ModalState& z, double f, DamperForcing forcing,
                            ModalState& dz) const noexcept {
  const double psi = p_.rotor_speed * t;
  const ModalVector phi = z.head<kBladeModes>();
  const ModalVector phid = z.tail<kBladeModes>();
  ModalVector q = ModalVector::Zero();
  if (f != 0.0) {
    DamperKinematics k;
    Kinematics(psi, phi, phid, k);
    if (forcing == DamperForcing::kExact)
      ModalForceExact(k, f, q);
    else
      ModalForceSmallAngle(k, f, q);
  }
  ModalVector acc;
  Acceleration(psi, z, q, acc);
  dz.head<kBladeModes>() = phid;
  dz.tail<kBladeModes>() = acc;
}

void RotorBlade::DamperHubReaction(const DamperKinematics& k, double f,
                                   RootLoadVector& out) const noexcept {
  const Eigen::Vector3d force = f * k.axis;
  out.head<3>() = force;
  out.tail<3>() = p_.hub_attachment.cross(force);
}

void RotorBlade::RootLoads(const ModalVector& phi, const ModalVector& phi_ddot,
                           RootLoadVector& out) const noexcept {
  out = p_.root_load_steady;
  out.noalias() += p_.root_load_displacement * phi;
  out.noalias() += p_.root_load_acceleration * phi_ddot;
}

void RotorBlade::RootLoads(double psi, const ModalVector& phi, const ModalVector& phi_ddot,
                           RootLoadVector& out) const noexcept {
  RootLoads(phi, phi_ddot, out);
  const int nk = static_cast<int>(p_.root_load_cos.cols());
  for (int k = 1; k < nk; ++k) {
    const double c = std::cos(k * psi), s = std::sin(k * psi);
    for (int l = 0; l < 6; ++l) out(l) += p_.root_load_cos(l, k) * c + p_.root_load_sin(l, k) * s;
  }
}

}  // namespace rths::structures
