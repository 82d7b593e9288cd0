#include "rths/structures/rotating_beam.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "rths/core/error.h"

namespace rths::structures {
namespace {

// 4-point Gauss–Legendre on [0, 1].
constexpr int kGauss = 4;
constexpr std::array<double, kGauss> kGaussX = {0.0694318442029737, 0.3300094782075719,
                                                0.6699905217924281, 0.9305681557970263};
constexpr std::array<double, kGauss> kGaussW = {0.1739274225687269, 0.3260725774312731,
                                                0.3260725774312731, 0.1739274225687269};

// Hermite cubic shape functions on an element of length h, ξ ∈ [0, 1]: [N1 N2 N3 N4] for
// (w_a, w'_a, w_b, w'_b), with first and second derivatives with respect to s.
struct Hermite {
  Eigen::Vector4d n, d1, d2;
};
Hermite HermiteAt(double xi, double h) {
  const double x2 = xi * xi, x3 = x2 * xi;
  Hermite r;
  r.n << 1 - 3 * x2 + 2 * x3, h * (xi - 2 * x2 + x3), 3 * x2 - 2 * x3, h * (-x2 + x3);
  r.d1 << (-6 * xi + 6 * x2) / h, 1 - 4 * xi + 3 * x2, (6 * xi - 6 * x2) / h, -2 * xi + 3 * x2;
  r.d2 << (-6 + 12 * xi) / (h * h), (-4 + 6 * xi) / h, (6 - 12 * xi) / (h * h), (-2 + 6 * xi) / h;
  return r;
}

std::vector<double> Nodes(double e, double R, int n) {
  std::vector<double> s(n + 1);
  for (int j = 0; j <= n; ++j) s[j] = e + (R - e) * j / n;
  s[n] = R;
  return s;
}

// Solves K q = ω² M q on the free DOFs (all but `fixed`), returns eigenvalues ascending and the
// full-length eigenvectors (zeros on the fixed DOFs).
void SolveReduced(const Eigen::MatrixXd& K, const Eigen::MatrixXd& M, const std::vector<int>& fixed,
                  Eigen::VectorXd& omega2, Eigen::MatrixXd& vectors) {
  const int n = static_cast<int>(K.rows());
  std::vector<int> free;
  for (int i = 0; i < n; ++i)
    if (std::find(fixed.begin(), fixed.end(), i) == fixed.end()) free.push_back(i);
  const int f = static_cast<int>(free.size());
  Eigen::MatrixXd Kr(f, f), Mr(f, f);
  for (int a = 0; a < f; ++a)
    for (int b = 0; b < f; ++b) {
      Kr(a, b) = K(free[a], free[b]);
      Mr(a, b) = M(free[a], free[b]);
    }
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Kr, Mr);
  if (es.info() != Eigen::Success)
    throw ConfigError("rotating beam: the generalized eigenproblem did not converge");
  omega2 = es.eigenvalues();
  vectors = Eigen::MatrixXd::Zero(n, f);
  for (int a = 0; a < f; ++a) vectors.row(free[a]) = es.eigenvectors().row(a);
}

void FillFrequencies(BeamMode& m, double omega2, double rotor_speed) {
  m.omega_squared = omega2;
  m.frequency_rad_s = omega2 >= 0 ? std::sqrt(omega2) : -std::sqrt(-omega2);
  if (rotor_speed > 0) {
    m.lambda_squared = omega2 / (rotor_speed * rotor_speed);
    m.frequency_per_rev = m.frequency_rad_s / rotor_speed;
  }
}

// Flap (lag = false) or lag (lag = true) bending modes.
std::vector<BeamMode> SolveBending(const RotatingBeamParams& p, bool lag, int count) {
  const int ne = p.bending_elements, ndof = 2 * (ne + 1);
  const std::vector<double> s = Nodes(p.hinge_offset, p.radius, ne);
  const double W2 = p.rotor_speed * p.rotor_speed;
  const double soft = lag ? 1.0 : std::pow(std::sin(p.precone), 2);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(ndof, ndof), M = Eigen::MatrixXd::Zero(ndof, ndof);
  for (int el = 0; el < ne; ++el) {
    const double h = s[el + 1] - s[el];
    Eigen::Matrix4d ke = Eigen::Matrix4d::Zero(), me = Eigen::Matrix4d::Zero();
    for (int g = 0; g < kGauss; ++g) {
      const double sg = s[el] + kGaussX[g] * h, wg = kGaussW[g] * h;
      const BladeSection c = p.SectionAt(sg);
      const double EI = lag ? c.lag_stiffness : c.flap_stiffness;
      const double T = p.CentrifugalTension(sg);
      const Hermite H = HermiteAt(kGaussX[g], h);
      ke += wg * (EI * H.d2 * H.d2.transpose() + T * H.d1 * H.d1.transpose() -
                  W2 * soft * c.mass_per_length * H.n * H.n.transpose());
      me += wg * c.mass_per_length * H.n * H.n.transpose();
    }
    K.block<4, 4>(2 * el, 2 * el) += ke;
    M.block<4, 4>(2 * el, 2 * el) += me;
  }
  std::vector<int> fixed = {0};
  if (p.root == BladeRootType::kHingeless)
    fixed.push_back(1);
  else
    K(1, 1) += lag ? p.lag_hinge_spring : p.flap_hinge_spring;
  Eigen::VectorXd omega2;
  Eigen::MatrixXd vec;
  SolveReduced(K, M, fixed, omega2, vec);
  const int n = std::min<int>(count, static_cast<int>(omega2.size()));
  const double L = p.radius - p.hinge_offset;
  std::vector<BeamMode> out(n);
  for (int k = 0; k < n; ++k) {
    BeamMode& m = out[k];
    m.kind = lag ? BladeModeKind::kLag : BladeModeKind::kFlap;
    FillFrequencies(m, omega2(k), p.rotor_speed);
    Eigen::VectorXd q = vec.col(k);
    const double tip = q(2 * ne);
    if (!(std::abs(tip) > 1e-12 * q.cwiseAbs().maxCoeff()))
      throw ConfigError(
          fmt::format("rotating beam: {} mode {} has no tip displacement to normalize to",
                      lag ? "lag" : "flap", k + 1));
    q *= L / tip;  // Φ(R) = R − e
    m.inertia = q.dot(M * q);
    m.nodes = s;
    m.value.resize(ne + 1);
    m.slope.resize(ne + 1);
    for (int j = 0; j <= ne; ++j) {
      m.value[j] = q(2 * j);
      m.slope[j] = q(2 * j + 1);
    }
  }
  return out;
}

// Flap and lag together with the principal axes turned by the collective pitch: node DOFs
// (w, w', v, v'); out.flap / out.lag get the lowest `count` modes of each class.
void SolveCoupledBending(const RotatingBeamParams& p, int count, RotatingBeamModes& out) {
  const int ne = p.bending_elements, ndof = 4 * (ne + 1);
  const std::vector<double> s = Nodes(p.hinge_offset, p.radius, ne);
  const double W2 = p.rotor_speed * p.rotor_speed;
  const double soft_w = std::pow(std::sin(p.precone), 2);
  const double c = std::cos(p.collective_pitch), sn = std::sin(p.collective_pitch);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(ndof, ndof), M = Eigen::MatrixXd::Zero(ndof, ndof);
  for (int el = 0; el < ne; ++el) {
    const double h = s[el + 1] - s[el];
    Eigen::Matrix4d kww = Eigen::Matrix4d::Zero(), kvv = kww, kwv = kww, me = kww;
    for (int g = 0; g < kGauss; ++g) {
      const double sg = s[el] + kGaussX[g] * h, wg = kGaussW[g] * h;
      const BladeSection cs = p.SectionAt(sg);
      const double eb = cs.flap_stiffness, ez = cs.lag_stiffness;
      const double T = p.CentrifugalTension(sg), m = cs.mass_per_length;
      const Hermite H = HermiteAt(kGaussX[g], h);
      const Eigen::Matrix4d bb = H.d2 * H.d2.transpose(), tt = H.d1 * H.d1.transpose(),
                            nn = H.n * H.n.transpose();
      kww += wg * ((eb * c * c + ez * sn * sn) * bb + T * tt - W2 * soft_w * m * nn);
      kvv += wg * ((eb * sn * sn + ez * c * c) * bb + T * tt - W2 * m * nn);
      kwv += wg * ((ez - eb) * sn * c) * bb;
      me += wg * m * nn;
    }
    const int w[4] = {4 * el, 4 * el + 1, 4 * el + 4, 4 * el + 5};
    const int v[4] = {4 * el + 2, 4 * el + 3, 4 * el + 6, 4 * el + 7};
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) {
        K(w[a], w[b]) += kww(a, b);
        K(v[a], v[b]) += kvv(a, b);
        K(w[a], v[b]) += kwv(a, b);
        K(v[b], w[a]) += kwv(a, b);
        M(w[a], w[b]) += me(a, b);
        M(v[a], v[b]) += me(a, b);
      }
  }
  std::vector<int> fixed = {0, 2};
  if (p.root == BladeRootType::kHingeless) {
    fixed.push_back(1);
    fixed.push_back(3);
  } else {
    K(1, 1) += p.flap_hinge_spring;
    K(3, 3) += p.lag_hinge_spring;
  }
  Eigen::VectorXd omega2;
  Eigen::MatrixXd vec;
  SolveReduced(K, M, fixed, omega2, vec);
  const double L = p.radius - p.hinge_offset;
  out.flap.clear();
  out.lag.clear();
  for (int k = 0; k < omega2.size(); ++k) {
    Eigen::VectorXd q = vec.col(k);
    Eigen::VectorXd qw = Eigen::VectorXd::Zero(ndof), qv = qw;
    for (int j = 0; j <= ne; ++j) {
      qw.segment<2>(4 * j) = q.segment<2>(4 * j);
      qv.segment<2>(4 * j + 2) = q.segment<2>(4 * j + 2);
    }
    const bool is_lag = qv.dot(M * qv) > qw.dot(M * qw);
    std::vector<BeamMode>& dest = is_lag ? out.lag : out.flap;
    if (static_cast<int>(dest.size()) >= count) continue;
    const int off = is_lag ? 2 : 0, cross = is_lag ? 0 : 2;
    const double tip = q(4 * ne + off);
    if (!(std::abs(tip) > 1e-12 * q.cwiseAbs().maxCoeff()))
      throw ConfigError(
          fmt::format("rotating beam: coupled {} mode {} has no tip displacement to normalize to",
                      is_lag ? "lag" : "flap", dest.size() + 1));
    q *= L / tip;
    BeamMode m;
    m.kind = is_lag ? BladeModeKind::kLag : BladeModeKind::kFlap;
    FillFrequencies(m, omega2(k), p.rotor_speed);
    m.inertia = q.dot(M * q);
    m.nodes = s;
    for (int j = 0; j <= ne; ++j) {
      m.value.push_back(q(4 * j + off));
      m.slope.push_back(q(4 * j + off + 1));
      m.cross_value.push_back(q(4 * j + cross));
      m.cross_slope.push_back(q(4 * j + cross + 1));
    }
    dest.push_back(std::move(m));
    if (static_cast<int>(out.flap.size()) >= count && static_cast<int>(out.lag.size()) >= count)
      break;
  }
}

std::vector<BeamMode> SolveTorsion(const RotatingBeamParams& p, int count) {
  const int ne = p.torsion_elements, ndof = ne + 1;
  const std::vector<double> s = Nodes(p.hinge_offset, p.radius, ne);
  const double W2 = p.rotor_speed * p.rotor_speed;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(ndof, ndof), M = Eigen::MatrixXd::Zero(ndof, ndof);
  for (int el = 0; el < ne; ++el) {
    const double h = s[el + 1] - s[el];
    Eigen::Matrix2d ke = Eigen::Matrix2d::Zero(), me = Eigen::Matrix2d::Zero();
    for (int g = 0; g < kGauss; ++g) {
      const double xi = kGaussX[g], wg = kGaussW[g] * h;
      const BladeSection c = p.SectionAt(s[el] + xi * h);
      const Eigen::Vector2d n(1 - xi, xi), d(-1 / h, 1 / h);
      ke +=
          wg * (c.torsion_stiffness * d * d.transpose() + W2 * c.polar_inertia * n * n.transpose());
      me += wg * c.polar_inertia * n * n.transpose();
    }
    K.block<2, 2>(el, el) += ke;
    M.block<2, 2>(el, el) += me;
  }
  std::vector<int> fixed;
  if (std::isinf(p.pitch_link_stiffness))
    fixed.push_back(0);
  else
    K(0, 0) += p.pitch_link_stiffness;
  Eigen::VectorXd omega2;
  Eigen::MatrixXd vec;
  SolveReduced(K, M, fixed, omega2, vec);
  const int n = std::min<int>(count, static_cast<int>(omega2.size()));
  std::vector<BeamMode> out(n);
  for (int k = 0; k < n; ++k) {
    BeamMode& m = out[k];
    m.kind = BladeModeKind::kTwist;
    FillFrequencies(m, omega2(k), p.rotor_speed);
    Eigen::VectorXd q = vec.col(k);
    const double tip = q(ne);
    if (!(std::abs(tip) > 1e-12 * q.cwiseAbs().maxCoeff()))
      throw ConfigError(
          fmt::format("rotating beam: twist mode {} has no tip twist to normalize to", k + 1));
    q /= tip;  // Θ(R) = 1 rad
    m.inertia = q.dot(M * q);
    m.nodes = s;
    m.value.assign(q.data(), q.data() + ndof);
  }
  return out;
}

// Element index and local coordinate of s on the uniform mesh `nodes`.
std::pair<int, double> Locate(const std::vector<double>& nodes, double s) {
  const int ne = static_cast<int>(nodes.size()) - 1;
  const double h = (nodes.back() - nodes.front()) / ne;
  int el = static_cast<int>(std::floor((s - nodes.front()) / h));
  el = std::clamp(el, 0, ne - 1);
  return {el, (s - nodes[el]) / (nodes[el + 1] - nodes[el])};
}

}  // namespace

void RotatingBeamParams::Validate(std::string_view where) const {
  RequireValue(std::isfinite(hinge_offset) && hinge_offset >= 0, where, "hinge_offset",
               hinge_offset, "must be finite and non-negative (m)");
  RequireValue(std::isfinite(radius) && radius > hinge_offset, where, "radius", radius,
               "must be finite and larger than hinge_offset (m)");
  RequireValue(std::isfinite(rotor_speed) && rotor_speed >= 0, where, "rotor_speed", rotor_speed,
               "must be finite and non-negative (rad/s)");
  RequireValue(std::isfinite(precone) && std::abs(precone) < std::numbers::pi / 4, where, "precone",
               precone, "must be finite and below pi/4 in magnitude (rad)");
  RequireValue(std::isfinite(flap_hinge_spring) && flap_hinge_spring >= 0, where,
               "flap_hinge_spring", flap_hinge_spring, "must be finite and non-negative (N m/rad)");
  RequireValue(std::isfinite(lag_hinge_spring) && lag_hinge_spring >= 0, where, "lag_hinge_spring",
               lag_hinge_spring, "must be finite and non-negative (N m/rad)");
  RequireValue(!std::isnan(pitch_link_stiffness) && pitch_link_stiffness > 0, where,
               "pitch_link_stiffness", pitch_link_stiffness,
               "must be positive (N m/rad; inf clamps)");
  RequireValue(std::isfinite(collective_pitch) && std::abs(collective_pitch) < std::numbers::pi / 2,
               where, "collective_pitch", collective_pitch,
               "must be finite and below pi/2 in magnitude (rad)");
  RequireValue(bending_elements >= 1 && bending_elements <= 2000, where, "bending_elements",
               bending_elements, "must be in [1, 2000]");
  RequireValue(torsion_elements >= 1 && torsion_elements <= 4000, where, "torsion_elements",
               torsion_elements, "must be in [1, 4000]");
  RequireValue(!sections.empty(), where, "sections", 0.0, "at least one section is needed");
  for (std::size_t j = 0; j < sections.size(); ++j) {
    const BladeSection& c = sections[j];
    const std::string k = fmt::format("sections[{}]", j);
    RequireValue(std::isfinite(c.s), where, k + ".s", c.s, "must be finite (m)");
    if (j > 0)
      RequireValue(c.s > sections[j - 1].s, where, k + ".s", c.s,
                   "stations must increase strictly");
    RequireValue(std::isfinite(c.mass_per_length) && c.mass_per_length > 0, where,
                 k + ".mass_per_length", c.mass_per_length, "must be finite and positive (kg/m)");
    RequireValue(std::isfinite(c.flap_stiffness) && c.flap_stiffness >= 0, where,
                 k + ".flap_stiffness", c.flap_stiffness,
                 "must be finite and non-negative (N m^2)");
    RequireValue(std::isfinite(c.lag_stiffness) && c.lag_stiffness >= 0, where,
                 k + ".lag_stiffness", c.lag_stiffness, "must be finite and non-negative (N m^2)");
    RequireValue(std::isfinite(c.torsion_stiffness) && c.torsion_stiffness > 0, where,
                 k + ".torsion_stiffness", c.torsion_stiffness,
                 "must be finite and positive (N m^2)");
    RequireValue(std::isfinite(c.polar_inertia) && c.polar_inertia > 0, where, k + ".polar_inertia",
                 c.polar_inertia, "must be finite and positive (kg m^2/m)");
  }
  if (sections.size() > 1) {
    RequireValue(sections.front().s <= hinge_offset * (1 + 1e-12), where, "sections[0].s",
                 sections.front().s, "the stations must cover the blade from hinge_offset");
    RequireValue(sections.back().s >= radius * (1 - 1e-12), where, "sections[].s",
                 sections.back().s, "the stations must cover the blade to radius");
  }
}

BladeSection RotatingBeamParams::SectionAt(double s) const {
  if (sections.size() == 1) return sections.front();
  auto it = std::upper_bound(sections.begin(), sections.end(), s,
                             [](double v, const BladeSection& c) { return v < c.s; });
  if (it == sections.begin()) return sections.front();
  if (it == sections.end()) return sections.back();
  const BladeSection& a = *(it - 1);
  const BladeSection& b = *it;
  const double f = (s - a.s) / (b.s - a.s);
  auto lerp = [f](double x, double y) { return x + f * (y - x); };
  BladeSection c;
  c.s = s;
  c.mass_per_length = lerp(a.mass_per_length, b.mass_per_length);
  c.flap_stiffness = lerp(a.flap_stiffness, b.flap_stiffness);
  c.lag_stiffness = lerp(a.lag_stiffness, b.lag_stiffness);
  c.torsion_stiffness = lerp(a.torsion_stiffness, b.torsion_stiffness);
  c.polar_inertia = lerp(a.polar_inertia, b.polar_inertia);
  return c;
}

double RotatingBeamParams::CentrifugalTension(double s) const {
  if (rotor_speed == 0.0 || s >= radius) return 0.0;
  const double cb = std::cos(precone);
  // Breakpoints: s, the stations inside (s, R), R; on each piece m x is quadratic, so 2-point
  // Gauss is exact.
  std::vector<double> b = {s};
  for (const BladeSection& c : sections)
    if (c.s > s && c.s < radius) b.push_back(c.s);
  b.push_back(radius);
  constexpr double g = 0.21132486540518713;  // (1 − 1/√3)/2
  double sum = 0.0;
  for (std::size_t j = 0; j + 1 < b.size(); ++j) {
    const double a = b[j], h = b[j + 1] - b[j];
    for (double xi : {g, 1 - g}) {
      const double sg = a + xi * h;
      const double x = hinge_offset + (sg - hinge_offset) * cb;
      sum += 0.5 * h * SectionAt(sg).mass_per_length * x;
    }
  }
  return rotor_speed * rotor_speed * cb * sum;
}

namespace {
double HermiteValue(const std::vector<double>& nodes, const std::vector<double>& v,
                    const std::vector<double>& d, double s, bool derivative) {
  const auto [el, xi] = Locate(nodes, s);
  const double h = nodes[el + 1] - nodes[el];
  const Hermite H = HermiteAt(xi, h);
  const Eigen::Vector4d q(v[el], d[el], v[el + 1], d[el + 1]);
  return derivative ? H.d1.dot(q) : H.n.dot(q);
}
}  // namespace

double BeamMode::CrossValue(double s) const {
  return cross_value.empty() ? 0.0 : HermiteValue(nodes, cross_value, cross_slope, s, false);
}

double BeamMode::CrossDerivative(double s) const {
  return cross_value.empty() ? 0.0 : HermiteValue(nodes, cross_value, cross_slope, s, true);
}

double BeamMode::Value(double s) const {
  const auto [el, xi] = Locate(nodes, s);
  if (slope.empty()) return value[el] + xi * (value[el + 1] - value[el]);
  const Hermite H = HermiteAt(xi, nodes[el + 1] - nodes[el]);
  return H.n.dot(Eigen::Vector4d(value[el], slope[el], value[el + 1], slope[el + 1]));
}

double BeamMode::Derivative(double s) const {
  const auto [el, xi] = Locate(nodes, s);
  const double h = nodes[el + 1] - nodes[el];
  if (slope.empty()) return (value[el + 1] - value[el]) / h;
  const Hermite H = HermiteAt(xi, h);
  return H.d1.dot(Eigen::Vector4d(value[el], slope[el], value[el + 1], slope[el + 1]));
}

RotatingBeamModes SolveRotatingBeam(const RotatingBeamParams& p, int count,
                                    std::string_view where) {
  p.Validate(where);
  RequireValue(count >= 1, where, "count", count, "must be at least 1");
  RotatingBeamModes r;
  if (p.collective_pitch != 0.0) {
    SolveCoupledBending(p, count, r);
  } else {
    r.flap = SolveBending(p, false, count);
    r.lag = SolveBending(p, true, count);
  }
  r.twist = SolveTorsion(p, count);
  return r;
}

std::array<BladeMode, kBladeModes> ToBladeModes(const RotatingBeamModes& modes,
                                                const RotatingBeamParams& p,
                                                const BladeModeSelection& sel,
                                                std::string_view where) {
  RequireValue(sel.flap >= 0 && sel.lag >= 0 && sel.twist >= 0 &&
                   sel.flap + sel.lag + sel.twist == kBladeModes,
               where, "modes", sel.flap + sel.lag + sel.twist,
               "flap + lag + twist mode counts must be 8");
  RequireValue(std::isfinite(sel.damper_station) && sel.damper_station >= p.hinge_offset &&
                   sel.damper_station <= p.radius,
               where, "damper_station", sel.damper_station,
               "must lie on the blade, between hinge_offset and radius (m)");
  for (auto [v, key] : {std::pair{sel.flap_damping_ratio, "flap_damping_ratio"},
                        {sel.lag_damping_ratio, "lag_damping_ratio"},
                        {sel.twist_damping_ratio, "twist_damping_ratio"}})
    RequireValue(std::isfinite(v) && v >= 0 && v < 1, where, key, v, "must be in [0, 1)");
  struct Pick {
    const BeamMode* m;
    int order;  // flap, lag, twist for ties
    std::string name;
  };
  std::vector<Pick> picks;
  auto take = [&](const std::vector<BeamMode>& v, int n, const char* kind, int order) {
    RequireValue(static_cast<int>(v.size()) >= n, where, kind, static_cast<double>(v.size()),
                 "too few modes solved for the selection");
    for (int k = 0; k < n; ++k) picks.push_back({&v[k], order, fmt::format("{}{}", kind, k + 1)});
  };
  take(modes.flap, sel.flap, "flap", 0);
  take(modes.lag, sel.lag, "lag", 1);
  take(modes.twist, sel.twist, "twist", 2);
  std::stable_sort(picks.begin(), picks.end(), [](const Pick& a, const Pick& b) {
    if (a.m->frequency_per_rev != b.m->frequency_per_rev)
      return a.m->frequency_per_rev < b.m->frequency_per_rev;
    return a.order < b.order;
  });
  std::array<BladeMode, kBladeModes> out;
  for (int i = 0; i < kBladeModes; ++i) {
    const BeamMode& m = *picks[i].m;
    RequireValue(m.frequency_per_rev > 0, where, picks[i].name + ".frequency_per_rev",
                 m.frequency_per_rev,
                 "the blade model needs a positive frequency (per rev, Ω > 0)");
    BladeMode& b = out[i];
    b.name = picks[i].name;
    b.kind = m.kind;
    b.frequency_per_rev = m.frequency_per_rev;
    b.inertia = m.inertia;
    b.flap_rotation = b.lag_rotation = b.twist_rotation = 0.0;
    switch (m.kind) {
      case BladeModeKind::kFlap:
        b.flap_rotation = m.Derivative(sel.damper_station);
        b.lag_rotation = m.CrossDerivative(sel.damper_station);
        b.damping_ratio = sel.flap_damping_ratio;
        break;
      case BladeModeKind::kLag:
        b.lag_rotation = m.Derivative(sel.damper_station);
        b.flap_rotation = m.CrossDerivative(sel.damper_station);
        b.damping_ratio = sel.lag_damping_ratio;
        break;
      case BladeModeKind::kTwist:
        b.twist_rotation = m.Value(sel.damper_station);
        b.damping_ratio = sel.twist_damping_ratio;
        break;
    }
  }
  return out;
}

ModalVector DamperStrokePerMode(const RotorBladeParams& p) {
  const Eigen::Matrix3d Tb = RotorBlade::FlapRotation(p.beta0),
                        Tz = RotorBlade::LagRotation(p.zeta0),
                        Tt = RotorBlade::PitchRotation(p.theta0);
  const Eigen::Vector3d r = p.damper_arm;
  const Eigen::Vector3d d = p.hinge + Tb * Tz * Tt * r;
  const Eigen::Vector3d axis = (d - p.hub_attachment).normalized();
  const Eigen::Vector3d db = RotorBlade::FlapRotationDerivative(p.beta0) * Tz * Tt * r;
  const Eigen::Vector3d dz = Tb * RotorBlade::LagRotationDerivative(p.zeta0) * Tt * r;
  const Eigen::Vector3d dt = Tb * Tz * RotorBlade::PitchRotationDerivative(p.theta0) * r;
  ModalVector out;
  for (int i = 0; i < kBladeModes; ++i) {
    const BladeMode& m = p.modes[i];
    out(i) = axis.dot(m.flap_rotation * db + m.lag_rotation * dz + m.twist_rotation * dt);
  }
  return out;
}

}  // namespace rths::structures
