#include "rths/dampers/hydraulic_damper.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "rths/core/error.h"

namespace rths::dampers {
namespace {

bool Pos(double v) { return std::isfinite(v) && v > 0; }

[[noreturn]] void Bad(std::string_view file, const std::string& key, double v,
                      std::string_view allowed) {
  throw ConfigError::At(file, key, fmt::format("{}", v), "out of range", allowed);
}

// Orifice law with transition: Δp = a Q sqrt(Q^2 + Qt^2), a = ρ/(2 cda^2), a Qt^2 = p_t.
double OrificeFlow(double dp_abs, double cda, double rho, double pt) noexcept {
  if (cda <= 0) return 0.0;
  const double a = rho / (2 * cda * cda);
  const double qt2 = pt / a;
  const double r = dp_abs / a;
  const double q2 = 2 * r * r / (qt2 + std::sqrt(qt2 * qt2 + 4 * r * r));
  return std::sqrt(q2);
}

}  // namespace

void HydraulicDamperParams::Validate(std::string_view file, std::string_view prefix) const {
  const std::string k(prefix);
  if (!Pos(piston_area)) Bad(file, k + ".piston_area", piston_area, "> 0 (m^2)");
  if (!Pos(bulk_modulus)) Bad(file, k + ".bulk_modulus", bulk_modulus, "> 0 (Pa)");
  if (!Pos(fluid_density)) Bad(file, k + ".fluid_density", fluid_density, "> 0 (kg/m^3)");
  if (!Pos(volume1)) Bad(file, k + ".volume1", volume1, "> 0 (m^3)");
  if (!Pos(volume2)) Bad(file, k + ".volume2", volume2, "> 0 (m^3)");
  if (!Pos(transition_pressure))
    Bad(file, k + ".transition_pressure", transition_pressure, "> 0 (Pa)");
  if (!Pos(max_substep) || max_substep > 1e-2)
    Bad(file, k + ".max_substep", max_substep, "in (0, 0.01] s");
  if (branches.empty() || branches.size() > HydraulicDamper::kMaxBranches)
    Bad(file, k + ".branches", static_cast<double>(branches.size()),
        fmt::format("1 to {} parallel branches", HydraulicDamper::kMaxBranches));
  if (valves.size() > HydraulicDamper::kMaxValves)
    Bad(file, k + ".valves", static_cast<double>(valves.size()),
        fmt::format("at most {} relief valves", HydraulicDamper::kMaxValves));
  std::vector<int> uses(valves.size(), 0);
  for (std::size_t b = 0; b < branches.size(); ++b) {
    const auto& ch = branches[b].chain;
    const std::string bk = fmt::format("{}.branches[{}]", k, b);
    if (ch.empty() || ch.size() > HydraulicDamper::kMaxChain)
      Bad(file, bk + ".chain", static_cast<double>(ch.size()),
          fmt::format("1 to {} restrictors in series", HydraulicDamper::kMaxChain));
    int n_valve = 0;
    for (std::size_t j = 0; j < ch.size(); ++j) {
      const auto& r = ch[j];
      const std::string rk = fmt::format("{}.chain[{}]", bk, j);
      switch (r.kind) {
        case RestrictorKind::kOrifice:
          if (!Pos(r.area)) Bad(file, rk + ".area", r.area, "> 0 (m^2)");
          if (!Pos(r.discharge_coefficient) || r.discharge_coefficient > 1)
            Bad(file, rk + ".discharge_coefficient", r.discharge_coefficient, "in (0, 1]");
          break;
        case RestrictorKind::kLaminar:
          if (!Pos(r.resistance)) Bad(file, rk + ".resistance", r.resistance, "> 0 (Pa s/m^3)");
          break;
        case RestrictorKind::kReliefValve:
          if (r.valve < 0 || r.valve >= static_cast<int>(valves.size()))
            Bad(file, rk + ".valve", r.valve,
                fmt::format("an index into {}.valves (0 to {})", k,
                            static_cast<int>(valves.size()) - 1));
          ++uses[r.valve];
          ++n_valve;
          break;
        case RestrictorKind::kControllable:
          if (!(std::isfinite(r.area_min) && r.area_min >= 0))
            Bad(file, rk + ".area_min", r.area_min, ">= 0 (m^2)");
          if (!(std::isfinite(r.area_max) && r.area_max > r.area_min))
            Bad(file, rk + ".area_max", r.area_max, "> area_min (m^2)");
          if (!Pos(r.discharge_coefficient) || r.discharge_coefficient > 1)
            Bad(file, rk + ".discharge_coefficient", r.discharge_coefficient, "in (0, 1]");
          break;
      }
    }
    if (n_valve > 1) Bad(file, bk + ".chain", n_valve, "at most one relief valve per branch");
  }
  for (std::size_t v = 0; v < valves.size(); ++v) {
    const auto& rv = valves[v];
    const std::string vk = fmt::format("{}.valves[{}]", k, v);
    if (uses[v] != 1) Bad(file, vk, uses[v], "each valve must sit in exactly one branch");
    if (rv.direction != 1 && rv.direction != -1)
      Bad(file, vk + ".direction", rv.direction, "+1 or -1");
    if (!Pos(rv.mass)) Bad(file, vk + ".mass", rv.mass, "> 0 (kg)");
    if (!(std::isfinite(rv.damping) && rv.damping >= 0))
      Bad(file, vk + ".damping", rv.damping, ">= 0 (N s/m)");
    if (!Pos(rv.stiffness)) Bad(file, vk + ".stiffness", rv.stiffness, "> 0 (N/m)");
    if (!Pos(rv.cracking_pressure))
      Bad(file, vk + ".cracking_pressure", rv.cracking_pressure, "> 0 (Pa)");
    if (!Pos(rv.seat_diameter)) Bad(file, vk + ".seat_diameter", rv.seat_diameter, "> 0 (m)");
    if (!Pos(rv.cd0) || rv.cd0 > 1) Bad(file, vk + ".cd0", rv.cd0, "in (0, 1]");
    if (!Pos(rv.gamma)) Bad(file, vk + ".gamma", rv.gamma, "> 0 (1/m)");
    if (!Pos(rv.half_angle) || rv.half_angle >= std::numbers::pi / 2)
      Bad(file, vk + ".half_angle", rv.half_angle, "in (0, pi/2) rad");
  }
}

HydraulicDamper::HydraulicDamper(const HydraulicDamperParams& p, std::string_view name)
    : p_(p), name_(name) {
  p_.Validate();
  n_valves_ = static_cast<int>(p_.valves.size());
  n_branches_ = static_cast<int>(p_.branches.size());
  loss_index_ = 1 + 2 * n_valves_;
  n_state_ = loss_index_ + 1;
  for (int b = 0; b < n_branches_; ++b) {
    Branch& br = branches_[b];
    br.n = static_cast<int>(p_.branches[b].chain.size());
    for (int j = 0; j < br.n; ++j) {
      const RestrictorParams& r = p_.branches[b].chain[j];
      br.r[j] = {r.kind,    r.discharge_coefficient * r.area, r.resistance,
                 r.valve,   r.discharge_coefficient,          r.area_min,
                 r.area_max};
      if (r.kind == RestrictorKind::kReliefValve) br.valve = r.valve;
    }
  }
  for (int v = 0; v < n_valves_; ++v) {
    const ReliefValveParams& rv = p_.valves[v];
    seat_area_[v] = std::numbers::pi * rv.seat_diameter * rv.seat_diameter / 4;
    preload_x_[v] = rv.cracking_pressure * seat_area_[v] / rv.stiffness;
    flow_gain_[v] = std::numbers::pi * rv.seat_diameter * std::sin(rv.half_angle);
  }
  Reset();
}

void HydraulicDamper::Reset() {
  x_.fill(0.0);
  open_.fill(false);
  healthy_ = true;
  step_index_ = 0;
  event_count_ = 0;
}

bool HydraulicDamper::SaveState() noexcept {
  saved_.x = x_;
  saved_.open = open_;
  saved_.healthy = healthy_;
  saved_.step_index = step_index_;
  saved_.event_count = event_count_;
  saved_.events = events_;
  return true;
}

void HydraulicDamper::RestoreState() noexcept {
  x_ = saved_.x;
  open_ = saved_.open;
  healthy_ = saved_.healthy;
  step_index_ = saved_.step_index;
  event_count_ = saved_.event_count;
  events_ = saved_.events;
}

int HydraulicDamper::structural_case() const noexcept {
  for (int v = 0; v < n_valves_; ++v)
    if (open_[v]) return p_.valves[v].direction < 0 ? 1 : 2;
  return 3;
}

double HydraulicDamper::stored_energy() const noexcept {
  const double cinv = p_.bulk_modulus * (1 / p_.volume1 + 1 / p_.volume2);
  return 0.5 * x_[0] * x_[0] / cinv;
}

double HydraulicDamper::Cda(const Restrictor& r, const State& s, double u) const noexcept {
  switch (r.kind) {
    case RestrictorKind::kOrifice:
      return r.cda;
    case RestrictorKind::kControllable:
      if (p_.command_is_area) return r.cd * std::clamp(u, r.area_min, r.area_max);
      return r.cd * (r.area_min + std::clamp(u, 0.0, 1.0) * (r.area_max - r.area_min));
    case RestrictorKind::kReliefValve: {
      if (!open_[r.valve]) return 0.0;
      const double x = s[1 + 2 * r.valve];
      if (!(x > 0)) return 0.0;
      const ReliefValveParams& rv = p_.valves[r.valve];
      const double gx = rv.gamma * x;
      return rv.cd0 * gx / (1 + gx) * flow_gain_[r.valve] * x;
    }
    case RestrictorKind::kLaminar:
      break;
  }
  return 0.0;
}

double HydraulicDamper::BranchFlow(const Branch& b, double dp, const State& s, double u,
                                   double* dp_valve) const noexcept {
  const double adp = std::abs(dp);
  const double sgn = dp < 0 ? -1.0 : 1.0;
  const double rho = p_.fluid_density, pt = p_.transition_pressure;
  std::array<double, kMaxChain> cda{};
  // Upper bracket: each restrictor alone under the full |Δp|.
  double hi = INFINITY;
  for (int j = 0; j < b.n; ++j) {
    const Restrictor& r = b.r[j];
    double q;
    if (r.kind == RestrictorKind::kLaminar) {
      q = adp / r.resistance;
    } else {
      cda[j] = Cda(r, s, u);
      q = OrificeFlow(adp, cda[j], rho, pt);
    }
    hi = std::min(hi, q);
  }
  if (dp_valve) *dp_valve = dp;
  if (!(hi > 0)) return 0.0;
  if (b.n == 1) return sgn * hi;
  // Inverse characteristic of restrictor j and its derivative at Q >= 0.
  auto inv = [&](int j, double q, double* dq) {
    const Restrictor& r = b.r[j];
    if (r.kind == RestrictorKind::kLaminar) {
      *dq = r.resistance;
      return r.resistance * q;
    }
    const double a = rho / (2 * cda[j] * cda[j]);
    const double qt2 = pt / a;
    const double root = std::sqrt(q * q + qt2);
    *dq = a * (root + q * q / root);
    return a * q * root;
  };
  // f(Q) = Σ inv_j(Q) - |Δp|: increasing and convex, f(0) < 0 <= f(hi). Newton from hi with a
  // bisection safeguard on [lo, hi].
  // Start from the turbulent + laminar estimate Σ a_j Q^2 + Σ R_j Q = |Δp| (it ignores the
  // transition, which only adds drop, so it lies right of the root: Newton stays monotone).
  double sa = 0, sr = 0;
  for (int j = 0; j < b.n; ++j) {
    if (b.r[j].kind == RestrictorKind::kLaminar) {
      sr += b.r[j].resistance;
    } else {
      sa += rho / (2 * cda[j] * cda[j]);
    }
  }
  const double q0 = 2 * adp / (sr + std::sqrt(sr * sr + 4 * sa * adp));
  double lo = 0.0, q = std::min(hi, q0);
  for (int it = 0; it < 100; ++it) {
    double f = -adp, df = 0.0;
    for (int j = 0; j < b.n; ++j) {
      double d;
      f += inv(j, q, &d);
      df += d;
    }
    if (f > 0)
      hi = q;
    else
      lo = q;
    if (f == 0) break;
    double qn = q - f / df;
    if (std::abs(qn - q) <= 1e-14 * q) {  // converged (checked before the bracket test)
      q = std::clamp(qn, lo, hi);
      break;
    }
    if (!(qn > lo && qn < hi)) qn = 0.5 * (lo + hi);
    q = qn;
    if (hi - lo <= 1e-15 * hi) break;
  }
  if (dp_valve && b.valve >= 0) {
    for (int j = 0; j < b.n; ++j) {
      if (b.r[j].kind == RestrictorKind::kReliefValve) {
        double d;
        *dp_valve = sgn * inv(j, q, &d);
      }
    }
  }
  return sgn * q;
}

double HydraulicDamper::TotalFlow(double delta_p, double command) const noexcept {
  const double u = std::isfinite(command) ? command : 0.0;
  double q = 0;
  for (int b = 0; b < n_branches_; ++b) q += BranchFlow(branches_[b], delta_p, x_, u, nullptr);
  return q;
}

double HydraulicDamper::ValvePressure(int j, double command) const noexcept {
  const double u = std::isfinite(command) ? command : 0.0;
  for (int b = 0; b < n_branches_; ++b) {
    if (branches_[b].valve == j) {
      double dpv;
      BranchFlow(branches_[b], x_[0], x_, u, &dpv);
      return dpv;
    }
  }
  return x_[0];
}

void HydraulicDamper::Derivative(const State& s, double y, double v, double u,
                                 State& ds) const noexcept {
  const double dp = s[0];
  std::array<double, kMaxValves> dpv{};
  double qsum = 0, loss = 0;
  for (int b = 0; b < n_branches_; ++b) {
    double dv;
    const double q = BranchFlow(branches_[b], dp, s, u, &dv);
    if (branches_[b].valve >= 0) dpv[branches_[b].valve] = dv;
    qsum += q;
    loss += dp * q;
  }
  double v1 = p_.volume1, v2 = p_.volume2;
  if (p_.volumes_vary) {
    v1 += p_.piston_area * y;
    v2 -= p_.piston_area * y;
  }
  ds[0] = p_.bulk_modulus * (1 / v1 + 1 / v2) * (p_.piston_area * v - qsum);
  for (int j = 0; j < n_valves_; ++j) {
    const int i = 1 + 2 * j;
    if (!open_[j]) {
      ds[i] = 0;
      ds[i + 1] = 0;
      continue;
    }
    const ReliefValveParams& rv = p_.valves[j];
    const double x = s[i], xd = s[i + 1];
    const double ax = std::abs(x), gx = rv.gamma * ax;
    const double fh =
        rv.direction * dpv[j] * seat_area_[j] *
        (1 - 4 * rv.cd0 * gx / (1 + gx) * (ax / rv.seat_diameter) * std::sin(2 * rv.half_angle));
    ds[i] = xd;
    ds[i + 1] = (fh - rv.damping * xd - rv.stiffness * (x + preload_x_[j])) / rv.mass;
  }
  ds[loss_index_] = loss;
}

void HydraulicDamper::Rk4(const State& s, double tau, double t0, double h, const Motion& m0,
                          const Motion& m1, double u, State& out) const noexcept {
  auto motion = [&](double t, double* y, double* v) {
    const double th = t / tau;
    *y = m0.x + th * (m1.x - m0.x);
    *v = m0.v + th * (m1.v - m0.v);
  };
  State k1{}, k2{}, k3{}, k4{}, tmp{};
  double y, v;
  motion(t0, &y, &v);
  Derivative(s, y, v, u, k1);
  for (int i = 0; i < n_state_; ++i) tmp[i] = s[i] + 0.5 * h * k1[i];
  motion(t0 + 0.5 * h, &y, &v);
  Derivative(tmp, y, v, u, k2);
  for (int i = 0; i < n_state_; ++i) tmp[i] = s[i] + 0.5 * h * k2[i];
  Derivative(tmp, y, v, u, k3);
  for (int i = 0; i < n_state_; ++i) tmp[i] = s[i] + h * k3[i];
  motion(t0 + h, &y, &v);
  Derivative(tmp, y, v, u, k4);
  for (int i = 0; i < n_state_; ++i)
    out[i] = s[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  for (int i = n_state_; i < kMaxState; ++i) out[i] = 0;
}

double HydraulicDamper::EventValue(int j, const State& s) const noexcept {
  if (open_[j]) return s[1 + 2 * j];
  return p_.valves[j].direction * s[0] - p_.valves[j].cracking_pressure;
}

void HydraulicDamper::LogEvent(double offset, int valve, bool opened) noexcept {
  events_[event_count_ % kEventLogSize] = {step_index_, offset, valve, opened, x_[0]};
  ++event_count_;
}

void HydraulicDamper::Advance(double h, const Motion& m0, const Motion& m1,
                              double command) noexcept {
  if (!healthy_ || !(h > 0)) return;
  const double u = std::isfinite(command) ? command : 0.0;
  // Substeps of at most max_substep (capped at 1e8 per call so the count cannot overflow).
  const int n = static_cast<int>(std::clamp(std::ceil(h / p_.max_substep - 1e-9), 1.0, 1e8));
  constexpr int kMaxEventsPerSubstep = 16;
  State xn{};
  double t = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t_end = h * (i + 1) / n;
    for (int events = 0;; ++events) {
      const double dt = t_end - t;
      if (!(dt > 0)) break;
      // A seated valve already beyond its cracking pressure (after a seat impact) opens now.
      int now = -1;
      for (int j = 0; j < n_valves_ && events < kMaxEventsPerSubstep; ++j)
        if (!open_[j] && EventValue(j, x_) > 0) {
          now = j;
          break;
        }
      if (now >= 0) {
        open_[now] = true;
        LogEvent(t, now, true);
        continue;
      }
      Rk4(x_, h, t, dt, m0, m1, u, xn);
      // Earliest sign change of an event function over [t, t_end].
      int first = -1;
      double theta_first = 2.0;
      State x_first{};
      for (int j = 0; j < n_valves_ && events < kMaxEventsPerSubstep; ++j) {
        const double g0 = EventValue(j, x_), g1 = EventValue(j, xn);
        const bool crosses = open_[j] ? (g1 < 0) : (g1 > 0);
        if (!crosses) continue;
        // Illinois regula falsi on θ -> g(RK4 step of θ dt), bracket [0, 1].
        double a = 0, b = 1, ga = g0, gb = g1;
        State xb = xn, xt{};
        int side = 0;
        for (int it = 0; it < 200 && (b - a) * dt > 1e-13; ++it) {
          double th = (ga == gb) ? 0.5 * (a + b) : b - gb * (b - a) / (gb - ga);
          if (!(th > a && th < b)) th = 0.5 * (a + b);
          Rk4(x_, h, t, th * dt, m0, m1, u, xt);
          const double gt = EventValue(j, xt);
          const bool crossed = open_[j] ? (gt < 0) : (gt > 0);
          if (crossed) {
            b = th;
            gb = gt;
            xb = xt;
            if (side == +1) ga *= 0.5;
            side = +1;
          } else {
            a = th;
            ga = gt;
            if (side == -1) gb *= 0.5;
            side = -1;
          }
        }
        if (b < theta_first) {
          theta_first = b;
          first = j;
          x_first = xb;
        }
      }
      if (first < 0) {
        x_ = xn;
        t = t_end;
        break;
      }
      // Restart at the event with the switched structure.
      x_ = x_first;
      t += theta_first * dt;
      if (open_[first]) {
        x_[1 + 2 * first] = 0;
        x_[2 + 2 * first] = 0;
        open_[first] = false;
        LogEvent(t, first, false);
      } else {
        open_[first] = true;
        LogEvent(t, first, true);
      }
    }
  }
  for (int i = 0; i < n_state_; ++i)
    if (!std::isfinite(x_[i])) healthy_ = false;
  ++step_index_;
}

// Representative EH101-class lag damper (the real parameters are commercially sensitive; seed
// 000 Sec. 2.3 and seed 001 Sec. III only give shapes). Chosen so that:
//  - piston area 2e-3 m^2 (50 mm bore less rod), so 15 kN is Δp = 7.5 MPa;
//  - relief valves crack at ΔP_C = 5 MPa, F_c = 10 kN; the main orifice C_D A_O = 5.1e-7 m^2
//    passes Q = 5.5e-5 m^3/s at 5 MPa, i.e. cracking at a damper speed of 27 mm/s (seed 000:
//    the 25 mm/s test is "just before the critical relief valve value");
//  - valve: d_V = 6 mm, α = 45°, k_V = 25 kN/m (X_C = 5.7 mm), m_V = 10 g, b_V = 100 N s/m
//    (f_n ~ 250 Hz, overdamped: lighter damping makes the valve chatter, see the header),
//    C_D,V,0 = 0.7, γ = 5000 1/m; 14.8 kN at 350 mm/s (hydraulic_damper_test prints the curve);
//  - refined: sleeve holes C_D,V,O A_V,O = 0.7 x 1.6e-5 m^2 in series with each valve, +18 % force
//    at 350 mm/s (seed 001 Fig. 7: the baseline underestimates at high piston speed);
//  - semi-active: A_A(1) = 8e-6 m^2 (C_D 0.7): 13.6 kN at 350 mm/s fully open, ∝ 1/A_A^2;
//  - orifice transition pressure p_t = 1 kPa (finite conductance at Δp = 0, no stiffness blow-up);
//  - B0 = 1 GPa effective with V1 = V2 = 100 cm^3: fluid time constant ~9 ms below cracking, so
//    the force lags the velocity visibly after reversal at 3.5 Hz.
LagDamperSpec RepresentativeLagDamper() { return LagDamperSpec{}; }

namespace {
HydraulicDamperParams Common(const LagDamperSpec& s) {
  HydraulicDamperParams p;
  p.piston_area = s.piston_area;
  p.bulk_modulus = s.bulk_modulus;
  p.fluid_density = s.fluid_density;
  p.volume1 = s.volume1;
  p.volume2 = s.zeta * s.volume1;
  p.volumes_vary = false;
  p.transition_pressure = s.transition_pressure;
  p.max_substep = s.max_substep;
  ReliefValveParams up = s.valve, down = s.valve;
  up.direction = +1;
  down.direction = -1;
  p.valves = {down, up};  // valve 0: x_V,1 (opens for Δp < 0), valve 1: x_V,2 (Δp > 0)
  return p;
}
RestrictorParams Orifice(double cd, double area) {
  RestrictorParams r;
  r.kind = RestrictorKind::kOrifice;
  r.discharge_coefficient = cd;
  r.area = area;
  return r;
}
RestrictorParams Valve(int j) {
  RestrictorParams r;
  r.kind = RestrictorKind::kReliefValve;
  r.valve = j;
  return r;
}
}  // namespace

HydraulicDamperParams MakeBaselineHydraulic(const LagDamperSpec& s) {
  HydraulicDamperParams p = Common(s);
  p.branches = {{{Orifice(s.orifice_cd, s.orifice_area)}}, {{Valve(0)}}, {{Valve(1)}}};
  return p;
}

HydraulicDamperParams MakeRefinedHydraulic(const LagDamperSpec& s) {
  HydraulicDamperParams p = Common(s);
  p.branches = {{{Orifice(s.orifice_cd, s.orifice_area)}},
                {{Valve(0), Orifice(s.bypass_cd, s.bypass_area)}},
                {{Valve(1), Orifice(s.bypass_cd, s.bypass_area)}}};
  return p;
}

HydraulicDamperParams MakeSemiActiveHydraulic(const LagDamperSpec& s,
                                              double valve_cracking_pressure) {
  HydraulicDamperParams p = Common(s);
  for (auto& v : p.valves) v.cracking_pressure = valve_cracking_pressure;
  p.volumes_vary = true;
  p.volume2 = s.volume1;  // symmetric rod: equal volumes at mid stroke
  RestrictorParams a;
  a.kind = RestrictorKind::kControllable;
  a.discharge_coefficient = s.orifice_cd;
  a.area_min = s.restrictor_area_min;
  a.area_max = s.restrictor_area_max;
  p.branches = {{{a}}, {{Valve(0)}}, {{Valve(1)}}};
  return p;
}

}  // namespace rths::dampers
