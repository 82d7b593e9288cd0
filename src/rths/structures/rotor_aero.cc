#include "rths/structures/rotor_aero.h"

#include <fmt/format.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <string>

#include "rths/core/error.h"

namespace rths::structures {
namespace {

// Cos/sin harmonics of N samples: k = 0 the mean, k ≥ 1 (2/N) Σ x cos kψ, (2/N) Σ x sin kψ.
void Harmonics(const Eigen::MatrixXd& x, int col, int kmax, double* c, double* s) {
  const int n = static_cast<int>(x.rows());
  for (int k = 0; k <= kmax; ++k) {
    double a = 0, b = 0;
    for (int j = 0; j < n; ++j) {
      const double psi = 2.0 * std::numbers::pi * j / n;
      a += x(j, col) * std::cos(k * psi);
      b += x(j, col) * std::sin(k * psi);
    }
    c[k] = k == 0 ? a / n : 2.0 * a / n;
    s[k] = k == 0 ? 0.0 : 2.0 * b / n;
  }
}

}  // namespace

void RotorAeroParams::Validate(std::string_view where) const {
  RequireValue(std::isfinite(chord) && chord > 0, where, "chord", chord, "must be positive (m)");
  RequireValue(std::isfinite(twist) && std::abs(twist) < 1.0, where, "twist", twist,
               "must be finite and below 1 rad in magnitude");
  RequireValue(std::isfinite(root_cutout) && root_cutout >= 0, where, "root_cutout", root_cutout,
               "must be finite and non-negative (m)");
  RequireValue(std::isfinite(tip_loss) && tip_loss > 0.5 && tip_loss <= 1.0, where, "tip_loss",
               tip_loss, "must be in (0.5, 1]");
  RequireValue(std::isfinite(airfoil.lift_slope) && airfoil.lift_slope > 0, where, "lift_slope",
               airfoil.lift_slope, "must be positive (1/rad)");
  RequireValue(std::isfinite(airfoil.cl_max) && airfoil.cl_max > 0, where, "cl_max", airfoil.cl_max,
               "must be positive");
  RequireValue(std::isfinite(airfoil.cd0) && airfoil.cd0 >= 0, where, "cd0", airfoil.cd0,
               "must be non-negative");
  RequireValue(std::isfinite(airfoil.cd1), where, "cd1", airfoil.cd1, "must be finite");
  RequireValue(std::isfinite(airfoil.cd2) && airfoil.cd2 >= 0, where, "cd2", airfoil.cd2,
               "must be non-negative");
  RequireValue(std::isfinite(air_density) && air_density > 0, where, "air_density", air_density,
               "must be positive (kg/m^3)");
  RequireValue(std::isfinite(flight_speed) && flight_speed >= 0, where, "flight_speed",
               flight_speed, "must be non-negative (m/s)");
  RequireValue(std::isfinite(weight) && weight >= 0, where, "weight", weight,
               "must be non-negative (N)");
  RequireValue(std::isfinite(fuselage_drag_area) && fuselage_drag_area >= 0, where,
               "fuselage_drag_area", fuselage_drag_area, "must be non-negative (m^2)");
  RequireValue(azimuth_steps >= 8 && azimuth_steps % 2 == 0 && azimuth_steps <= 4096, where,
               "azimuth_steps", azimuth_steps, "must be even, 8 to 4096");
  RequireValue(radial_stations >= 4 && radial_stations <= 4000, where, "radial_stations",
               radial_stations, "must be 4 to 4000");
  RequireValue(flap_harmonics >= 0 && flap_harmonics < azimuth_steps / 2, where, "flap_harmonics",
               flap_harmonics, "must be 0 (all) or below azimuth_steps / 2");
  RequireValue(harmonics >= 1 && 2 * harmonics < azimuth_steps, where, "harmonics", harmonics,
               "must be at least 1 and below azimuth_steps / 2");
}

RotorAero::RotorAero(const RotatingBeamParams& beam, const RotatingBeamModes& modes,
                     const std::array<BladeMode, kBladeModes>& blade_modes, int blades,
                     RotorAeroParams p, std::string_view where)
    : beam_(beam), p_(p), blades_(blades), modes_(blade_modes) {
  p_.Validate(where);
  beam_.Validate(where);
  RequireValue(blades >= 1, where, "blades", blades, "must be at least 1");
  RequireValue(beam.rotor_speed > 0, where, "rotor_speed", beam.rotor_speed,
               "the aerodynamics needs a rotating blade (rad/s)");
  RequireValue(beam.root == BladeRootType::kArticulated, where, "root", 0.0,
               "the hub loads are computed through the hinge: articulated blades only");
  omega_ = beam.rotor_speed;
  radius_ = beam.radius;
  e_ = beam.hinge_offset;
  const int nr = p_.radial_stations;
  const double dr = (radius_ - e_) / nr;
  st_.resize(nr);
  w_ = wp_ = v_ = Eigen::MatrixXd::Zero(kBladeModes, nr);
  for (int j = 0; j < nr; ++j) {
    Station& s = st_[j];
    s.r = e_ + (j + 0.5) * dr;
    s.dr = dr;
    s.m = beam_.SectionAt(s.r).mass_per_length;
    s.aero = s.r >= p_.root_cutout;
  }
  for (int i = 0; i < kBladeModes; ++i) {
    const BladeMode& bm = modes_[i];
    const std::vector<BeamMode>* set = bm.kind == BladeModeKind::kFlap  ? &modes.flap
                                       : bm.kind == BladeModeKind::kLag ? &modes.lag
                                                                        : &modes.twist;
    const std::string prefix = bm.kind == BladeModeKind::kFlap  ? "flap"
                               : bm.kind == BladeModeKind::kLag ? "lag"
                                                                : "twist";
    int index = -1;
    if (bm.name.rfind(prefix, 0) == 0) {
      try {
        index = std::stoi(bm.name.substr(prefix.size())) - 1;
      } catch (...) {
        index = -1;
      }
    }
    if (index < 0 || index >= static_cast<int>(set->size()))
      throw ConfigError::At(where, fmt::format("modes[{}].name", i), bm.name,
                            "the aerodynamics needs the solved mode shapes: names flapK, lagK, "
                            "twistK as ToBladeModes gives them");
    if (bm.kind == BladeModeKind::kTwist) continue;
    const BeamMode& m = (*set)[index];
    for (int j = 0; j < nr; ++j) {
      const double r = st_[j].r;
      if (bm.kind == BladeModeKind::kFlap) {
        w_(i, j) = m.Value(r);
        wp_(i, j) = m.Derivative(r);
        v_(i, j) = m.CrossValue(r);
      } else {
        v_(i, j) = m.Value(r);
        w_(i, j) = m.CrossValue(r);
        wp_(i, j) = m.CrossDerivative(r);
      }
    }
    if (bm.kind == BladeModeKind::kFlap) flap_.push_back(i);
  }
}

double RotorAero::solidity() const { return blades_ * p_.chord / (std::numbers::pi * radius_); }

RotorAero::SectionLoad RotorAero::Section(double r, double ut, double up, double theta) const {
  SectionLoad out;
  const AirfoilParams& a = p_.airfoil;
  const double half_rho_c = 0.5 * p_.air_density * p_.chord;
  const bool lift = r >= p_.root_cutout && r <= p_.tip_loss * radius_;
  if (r < p_.root_cutout) return out;
  if (p_.small_angle) {
    const double al = theta - (ut != 0 ? up / ut : 0.0);
    out.cl = lift ? a.lift_slope * al : 0.0;
    out.fz = lift ? half_rho_c * a.lift_slope * (theta * ut * ut - up * ut) : 0.0;
    out.fy = -half_rho_c * ((lift ? a.lift_slope * (theta * up * ut - up * up) : 0.0) +
                            (a.cd0 + a.cd1 * al + a.cd2 * al * al) * ut * ut);
    return out;
  }
  const double u2 = ut * ut + up * up;
  if (u2 <= 0) return out;
  const double u = std::sqrt(u2);
  double alpha = theta - std::atan2(up, ut);
  alpha = std::remainder(alpha, 2.0 * std::numbers::pi);  // (−π, π]
  double ae = alpha;
  if (ae > std::numbers::pi / 2) ae -= std::numbers::pi;
  if (ae < -std::numbers::pi / 2) ae += std::numbers::pi;
  double cl = lift ? a.lift_slope * ae : 0.0;
  cl = std::clamp(cl, -a.cl_max, a.cl_max);
  const double cd = a.cd0 + a.cd1 * ae + a.cd2 * ae * ae;
  const double q = half_rho_c * u2;
  out.cl = cl;
  out.fy = q * (-cl * up - cd * ut) / u;
  out.fz = q * (cl * ut - cd * up) / u;
  return out;
}

double RotorAero::Inflow(const RotorFlow& f, double lambda_total, double r, double psi) const {
  const double climb = f.mu * std::tan(f.shaft_angle);
  if (p_.inflow == InflowModel::kUniform) return climb + f.lambda_induced;
  const double chi = std::atan2(f.mu, lambda_total);
  const double kx = std::sin(chi) > 1e-9
                        ? (4.0 / 3.0) * (1.0 - std::cos(chi) - 1.8 * f.mu * f.mu) / std::sin(chi)
                        : 0.0;
  const double ky = -2.0 * f.mu;
  const double x = r / radius_;
  return climb + f.lambda_induced * (1.0 + kx * x * std::cos(psi) + ky * x * std::sin(psi));
}

void RotorAero::Loads(const RotorControls& c, const RotorFlow& f, double lambda_total, double psi,
                      const double* q, const double* qp, double* modal, double* root,
                      double* cl_abs) const {
  const double om = omega_, vr = om * radius_;
  const double cp = std::cos(psi), sp = std::sin(psi);
  const double beta_p = beam_.precone;
  for (int i = 0; i < kBladeModes; ++i) modal[i] = 0.0;
  double fx = 0, fy = 0, fz = 0, cum = 0;
  for (std::size_t j = 0; j < st_.size(); ++j) {
    const Station& s = st_[j];
    double slope = beta_p, wdot = 0, slope_dot = 0;
    for (int i : flap_) {
      slope += q[i] * wp_(i, j);
      wdot += om * qp[i] * w_(i, j);
      slope_dot += om * qp[i] * wp_(i, j);
    }
    // Coriolis: cumulative ∫_e^r w' ∂w'/∂t, midpoint of the panel.
    cum += 0.5 * slope * slope_dot * s.dr;
    const double fcor = 2.0 * s.m * om * cum;
    cum += 0.5 * slope * slope_dot * s.dr;
    double fya = 0, fza = 0;
    if (s.aero) {
      const double ut = om * s.r + f.mu * vr * sp;
      const double ur = f.mu * vr * cp;
      const double up = vr * Inflow(f, lambda_total, s.r, psi) + wdot + ur * slope;
      const double theta =
          c.theta0 + p_.twist * s.r / radius_ + c.theta1c * cp + c.theta1s * sp;
      const SectionLoad sl = Section(s.r, ut, up, theta);
      fya = sl.fy;
      fza = sl.fz;
      if (cl_abs) *cl_abs = std::max(*cl_abs, std::abs(sl.cl));
    }
    const double fr = -fza * slope;
    const double x = e_ + (s.r - e_) * std::cos(beta_p);
    for (int i = 0; i < kBladeModes; ++i)
      modal[i] += (fza * w_(i, j) + (fya + fcor) * v_(i, j)) * s.dr;
    fx += (s.m * om * om * x + fr) * s.dr;
    fy += (fya + fcor) * s.dr;
    fz += fza * s.dr;
  }
  root[0] = fx;
  root[1] = fy;
  root[2] = fz;
  root[3] = 0.0;
  root[4] = -e_ * fz;
  root[5] = e_ * fy;
}

RotorAeroSolution RotorAero::Solve(const RotorControls& c, const RotorFlow& f,
                                   const RotorAeroSolution* warm) const {
  const int n = p_.azimuth_steps, nf = static_cast<int>(flap_.size());
  RotorAeroSolution s;
  s.controls = c;
  s.flow = f;
  s.lambda = f.lambda_induced + f.mu * std::tan(f.shaft_angle);
  s.q = Eigen::MatrixXd::Zero(n, kBladeModes);
  s.q_prime = Eigen::MatrixXd::Zero(n, kBladeModes);
  if (warm && warm->q.rows() == n) {
    s.q = warm->q;
    s.q_prime = warm->q_prime;
  }
  s.modal_force = Eigen::MatrixXd::Zero(n, kBladeModes);
  s.root_load = Eigen::MatrixXd::Zero(n, 6);
  const double om = omega_;
  auto psi_of = [n](int k) { return 2.0 * std::numbers::pi * k / n; };
  auto eval_all = [&](const Eigen::MatrixXd& q, const Eigen::MatrixXd& qp, Eigen::MatrixXd& mf,
                      Eigen::MatrixXd& rl, double* cl) {
    double modal[kBladeModes], root[6];
    for (int k = 0; k < n; ++k) {
      const Eigen::RowVectorXd qk = q.row(k), qpk = qp.row(k);
      Loads(c, f, s.lambda, psi_of(k), qk.data(), qpk.data(), modal, root, cl);
      for (int i = 0; i < kBladeModes; ++i) mf(k, i) = modal[i];
      for (int i = 0; i < 6; ++i) rl(k, i) = root[i];
    }
  };
  // Mean aerodynamic damping C̄ = −⟨∂Q/∂q̇⟩ over the flap modes (central differences in q').
  auto damping = [&](const Eigen::MatrixXd& q, const Eigen::MatrixXd& qp) {
    Eigen::MatrixXd cbar = Eigen::MatrixXd::Zero(nf, nf);
    double mp[kBladeModes], mm[kBladeModes], root[6];
    const double h = 1e-5;
    for (int k = 0; k < n; ++k) {
      Eigen::RowVectorXd qk = q.row(k), qpk = qp.row(k);
      for (int b = 0; b < nf; ++b) {
        const int jb = flap_[b];
        const double keep = qpk(jb);
        qpk(jb) = keep + h;
        Loads(c, f, s.lambda, psi_of(k), qk.data(), qpk.data(), mp, root, nullptr);
        qpk(jb) = keep - h;
        Loads(c, f, s.lambda, psi_of(k), qk.data(), qpk.data(), mm, root, nullptr);
        qpk(jb) = keep;
        for (int a = 0; a < nf; ++a)
          cbar(a, b) -= (mp[flap_[a]] - mm[flap_[a]]) / (2.0 * h * om) / n;
      }
    }
    return cbar;
  };
  const Eigen::MatrixXd cbar = damping(s.q, s.q_prime);
  // Harmonic operators H(k)⁻¹ = I Ω²(λ² − k²) + i k Ω (C_s + C̄), k = 0..n/2 − 1.
  std::vector<Eigen::PartialPivLU<Eigen::MatrixXcd>> lu;
  for (int k = 0; k < n / 2; ++k) {
    Eigen::MatrixXcd a = Eigen::MatrixXcd::Zero(nf, nf);
    for (int x = 0; x < nf; ++x) {
      const BladeMode& m = modes_[flap_[x]];
      const double lam = m.frequency_per_rev;
      a(x, x) += m.inertia * om * om * (lam * lam - double(k) * k);
      a(x, x) += std::complex<double>(0, k * om * 2.0 * m.damping_ratio * lam * om * m.inertia);
      for (int y = 0; y < nf; ++y) a(x, y) += std::complex<double>(0, k * om * cbar(x, y));
    }
    lu.emplace_back(a);
  }
  Eigen::MatrixXcd rhs_hat(n / 2, nf);
  const double relax = 0.8;
  for (int it = 0; it < p_.max_balance_iterations; ++it) {
    eval_all(s.q, s.q_prime, s.modal_force, s.root_load, nullptr);
    // Right-hand side Q + C̄ Ω q' (explicit), harmonics.
    for (int x = 0; x < nf; ++x) {
      for (int k = 0; k < n / 2; ++k) rhs_hat(k, x) = 0;
      for (int j = 0; j < n; ++j) {
        double r = s.modal_force(j, flap_[x]);
        for (int y = 0; y < nf; ++y) r += cbar(x, y) * om * s.q_prime(j, flap_[y]);
        for (int k = 0; k < n / 2; ++k)
          rhs_hat(k, x) += r * std::polar(1.0, -k * psi_of(j)) * (k == 0 ? 1.0 / n : 2.0 / n);
      }
    }
    Eigen::MatrixXd qn = Eigen::MatrixXd::Zero(n, kBladeModes), qpn = qn;
    const int kmax = p_.flap_harmonics > 0 ? std::min(p_.flap_harmonics + 1, n / 2) : n / 2;
    for (int k = 0; k < kmax; ++k) {
      const Eigen::VectorXcd qh = lu[k].solve(rhs_hat.row(k).transpose());
      for (int j = 0; j < n; ++j) {
        const std::complex<double> e = std::polar(1.0, k * psi_of(j));
        for (int x = 0; x < nf; ++x) {
          qn(j, flap_[x]) += (qh(x) * e).real();
          qpn(j, flap_[x]) += (std::complex<double>(0, k) * qh(x) * e).real();
        }
      }
    }
    const double change = (qn - s.q).cwiseAbs().maxCoeff();
    s.q += relax * (qn - s.q);
    s.q_prime += relax * (qpn - s.q_prime);
    s.balance_iterations = it + 1;
    if (!std::isfinite(change)) break;
    if (change < p_.balance_tolerance) {
      s.balanced = true;
      break;
    }
  }
  eval_all(s.q, s.q_prime, s.modal_force, s.root_load, &s.max_abs_cl);
  const Eigen::MatrixXd ca = damping(s.q, s.q_prime);
  for (int x = 0; x < nf; ++x) s.aero_damping(flap_[x]) = ca(x, x);
  // Rotor forces from the aerodynamic section loads alone: T along the shaft (root F_z is
  // aerodynamic only), H rearward in the disk, shaft torque.
  double t = 0, h = 0, torque = 0;
  for (int k = 0; k < n; ++k) {
    const double psi = psi_of(k), cp = std::cos(psi), sp = std::sin(psi), vr = om * radius_;
    t += s.root_load(k, 2);
    for (std::size_t j = 0; j < st_.size(); ++j) {
      const Station& st = st_[j];
      if (!st.aero) continue;
      double slope = beam_.precone, wdot = 0;
      for (int i : flap_) {
        slope += s.q(k, i) * wp_(i, j);
        wdot += om * s.q_prime(k, i) * w_(i, j);
      }
      const double ut = om * st.r + f.mu * vr * sp;
      const double up = vr * Inflow(f, s.lambda, st.r, psi) + wdot + f.mu * vr * cp * slope;
      const double theta =
          c.theta0 + p_.twist * st.r / radius_ + c.theta1c * cp + c.theta1s * sp;
      const SectionLoad sl = Section(st.r, ut, up, theta);
      h += (-sl.fz * slope * cp - sl.fy * sp) * st.dr;
      torque += -sl.fy * st.r * st.dr;
    }
  }
  s.thrust = blades_ * t / n;
  s.h_force = blades_ * h / n;
  s.torque = blades_ * torque / n;
  const double area = std::numbers::pi * radius_ * radius_, vt = omega_ * radius_;
  s.ct = s.thrust / (p_.air_density * area * vt * vt);
  s.ct_over_sigma = s.ct / solidity();
  Eigen::MatrixXd tip(n, 1);
  for (int k = 0; k < n; ++k) {
    double b = 0;
    for (int i : flap_) b += s.q(k, i);
    tip(k, 0) = b;
  }
  double hc[2], hs[2];
  Harmonics(tip, 0, 1, hc, hs);
  s.beta0 = hc[0];
  s.beta1c = hc[1];
  s.beta1s = hs[1];
  return s;
}

RotorTrimResult RotorAero::Trim() const {
  RotorTrimResult r;
  const double rho = p_.air_density, v = p_.flight_speed;
  const double area = std::numbers::pi * radius_ * radius_, vt = omega_ * radius_;
  const double sigma = solidity(), a = p_.airfoil.lift_slope;
  r.drag = 0.5 * rho * v * v * p_.fuselage_drag_area;
  auto flow_for = [&](double thrust_required, double alpha, double lambda_guess) {
    RotorFlow f;
    f.shaft_angle = alpha;
    f.mu = v * std::cos(alpha) / vt;
    const double ct = thrust_required / (rho * area * vt * vt);
    double lam = lambda_guess > 0 ? lambda_guess : std::sqrt(ct / 2.0);
    for (int i = 0; i < 200; ++i) {
      const double li = ct / (2.0 * std::sqrt(f.mu * f.mu + lam * lam));
      const double next = li + f.mu * std::tan(alpha);
      if (std::abs(next - lam) < 1e-14) {
        lam = next;
        break;
      }
      lam = 0.5 * (lam + next);
    }
    f.lambda_induced = lam - f.mu * std::tan(alpha);
    return f;
  };
  const double w = p_.weight;
  double alpha = std::atan2(r.drag, w);
  r.required_thrust = std::hypot(w, r.drag);
  RotorFlow flow = flow_for(r.required_thrust, alpha, -1);
  const double lam0 = flow.lambda_induced + flow.mu * std::tan(alpha);
  const double mu = flow.mu;
  const double ct_req0 = r.required_thrust / (rho * area * vt * vt);
  RotorControls c;
  c.theta0 = (2.0 * ct_req0 / (sigma * a) - p_.twist / 4.0 * (1.0 + mu * mu) + lam0 / 2.0) * 3.0 /
             (1.0 + 1.5 * mu * mu);
  RotorAeroSolution sol = Solve(c, flow);
  auto residual = [&](const RotorAeroSolution& s) {
    const double ct_req = r.required_thrust / (rho * area * vt * vt);
    return Eigen::Vector3d(s.ct_over_sigma - ct_req / sigma, s.beta1c, s.beta1s);
  };
  // Outer loop: the flow (shaft angle from the H force, thrust, inflow); inner: Newton on the
  // controls at that flow with a finite-difference Jacobian.
  for (int outer = 0; outer < p_.max_trim_iterations; ++outer) {
    Eigen::Vector3d res = residual(sol);
    for (int inner = 0; inner < 12 && res.cwiseAbs().maxCoeff() >= 0.1 * p_.trim_tolerance;
         ++inner) {
      Eigen::Matrix3d jac;
      const double d = 1e-5;
      for (int k = 0; k < 3; ++k) {
        RotorControls cp = c;
        (k == 0 ? cp.theta0 : k == 1 ? cp.theta1c : cp.theta1s) += d;
        jac.col(k) = (residual(Solve(cp, flow, &sol)) - res) / d;
      }
      const Eigen::Vector3d step = jac.fullPivLu().solve(-res);
      c.theta0 += step(0);
      c.theta1c += step(1);
      c.theta1s += step(2);
      sol = Solve(c, flow, &sol);
      res = residual(sol);
    }
    r.iterations = outer + 1;
    const double h = sol.h_force;
    const double alpha_new = std::atan2(r.drag, w) + std::atan2(h, r.required_thrust);
    const double t_new = std::sqrt(std::max(w * w + r.drag * r.drag - h * h, 0.0));
    const double flow_change = std::abs(alpha_new - alpha) +
                               std::abs(t_new - r.required_thrust) / std::max(t_new, 1.0);
    if (res.cwiseAbs().maxCoeff() < p_.trim_tolerance && flow_change < p_.trim_tolerance &&
        sol.balanced) {
      r.trimmed = true;
      break;
    }
    alpha = alpha_new;
    r.required_thrust = t_new;
    flow = flow_for(r.required_thrust, alpha, sol.lambda);
    sol = Solve(c, flow, &sol);
  }
  r.solution = sol;
  return r;
}

void RotorAero::ApplyTo(const RotorAeroSolution& s, RotorBladeParams& b) const {
  const int kmax = p_.harmonics, n = p_.azimuth_steps;
  const double om = omega_;
  b.rf_cos = Eigen::MatrixXd::Zero(kBladeModes, kmax + 1);
  b.rf_sin = Eigen::MatrixXd::Zero(kBladeModes, kmax + 1);
  Eigen::MatrixXd g(n, kBladeModes);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < kBladeModes; ++i)
      g(j, i) = (s.modal_force(j, i) + s.aero_damping(i) * om * s.q_prime(j, i)) / (om * om);
  std::vector<double> hc(kmax + 1), hs(kmax + 1);
  for (int i = 0; i < kBladeModes; ++i) {
    Harmonics(g, i, kmax, hc.data(), hs.data());
    for (int k = 0; k <= kmax; ++k) {
      b.rf_cos(i, k) = hc[k];
      b.rf_sin(i, k) = hs[k];
    }
    BladeMode& m = b.modes[i];
    m.damping_ratio += s.aero_damping(i) / (2.0 * m.frequency_per_rev * om * m.inertia);
  }
  b.root_load_cos = Eigen::MatrixXd::Zero(6, kmax + 1);
  b.root_load_sin = Eigen::MatrixXd::Zero(6, kmax + 1);
  for (int l = 0; l < 6; ++l) {
    Harmonics(s.root_load, l, kmax, hc.data(), hs.data());
    b.root_load_steady(l) = hc[0];
    for (int k = 1; k <= kmax; ++k) {
      b.root_load_cos(l, k) = hc[k];
      b.root_load_sin(l, k) = hs[k];
    }
  }
  b.root_load_displacement.setZero();
  b.root_load_acceleration.setZero();
  for (int i = 0; i < kBladeModes; ++i) {
    double mv = 0, mw = 0;
    for (std::size_t j = 0; j < st_.size(); ++j) {
      mv += st_[j].m * v_(i, j) * st_[j].dr;
      mw += st_[j].m * w_(i, j) * st_[j].dr;
    }
    b.root_load_displacement(1, i) = om * om * mv;
    b.root_load_displacement(5, i) = e_ * om * om * mv;
    b.root_load_acceleration(1, i) = -mv;
    b.root_load_acceleration(2, i) = -mw;
    b.root_load_acceleration(4, i) = e_ * mw;
    b.root_load_acceleration(5, i) = -e_ * mv;
  }
  b.theta0 = s.controls.theta0 + p_.twist * e_ / radius_;
  b.a1 = -s.controls.theta1c;
  b.b1 = -s.controls.theta1s;
  b.beta0 = beam_.precone;
  b.zeta0 = 0.0;
  // Steady deflection u_0 (seed 001 Eq. 3): the static response φ̄_i = RF_i0/(I_i λ_i²) moves into
  // the steady angles and root loads, RF keeps k ≥ 1 (exact: the modal equations, the hinge
  // angles and the root loads are linear in φ); the damper's mid-stroke is then at the trim.
  ModalVector bar;
  for (int i = 0; i < kBladeModes; ++i) {
    const BladeMode& m = b.modes[i];
    bar(i) = b.rf_cos(i, 0) / (m.inertia * m.frequency_per_rev * m.frequency_per_rev);
    b.rf_cos(i, 0) = 0.0;
    b.beta0 += m.flap_rotation * bar(i);
    b.zeta0 += m.lag_rotation * bar(i);
    b.theta0 += m.twist_rotation * bar(i);
  }
  b.root_load_steady += b.root_load_displacement * bar;
}

}  // namespace rths::structures
