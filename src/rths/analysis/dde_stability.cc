#include "rths/analysis/dde_stability.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string_view>

#include "rths/analysis/dde_internal.h"
#include "rths/core/error.h"

namespace rths::analysis {
namespace detail {

constexpr std::string_view kNormalizeFn = "rths::analysis::AnalyzeDelayStability";

DelaySystem NormalizeDelaySystem(const DelaySystem& in) {
  DelaySystem s = in;
  const Eigen::Index n = s.M.rows();
  if (n == 0 || s.M.cols() != n) {
    throw ConfigError::At(kNormalizeFn, "M", fmt::format("{}x{}", s.M.rows(), s.M.cols()),
                          "mass matrix must be square and non-empty", "n x n, n >= 1");
  }
  struct Named {
    const char* name;
    Eigen::MatrixXd* m;
    bool required;
  };
  for (Named x : {Named{"M", &s.M, true}, Named{"C", &s.C, false}, Named{"K", &s.K, true},
                  Named{"Cd", &s.Cd, false}, Named{"Kd", &s.Kd, false}}) {
    if (x.m->size() == 0 && !x.required) {
      *x.m = Eigen::MatrixXd::Zero(n, n);
      continue;
    }
    if (x.m->rows() != n || x.m->cols() != n) {
      throw ConfigError::At(kNormalizeFn, x.name, fmt::format("{}x{}", x.m->rows(), x.m->cols()),
                            "matrix size differs from M", fmt::format("{}x{}", n, n));
    }
    if (!x.m->allFinite()) {
      throw ConfigError::At(kNormalizeFn, x.name, "(matrix)", "entries must be finite", "finite numbers");
    }
  }
  const double scale_m = s.M.cwiseAbs().maxCoeff();
  if (!((s.M - s.M.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * scale_m)) {
    throw ConfigError::At(kNormalizeFn, "M", "(matrix)", "mass matrix must be symmetric", "M = M^T");
  }
  const double scale_k = std::max(s.K.cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
  if (!((s.K - s.K.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * scale_k)) {
    throw ConfigError::At(kNormalizeFn, "K", "(matrix)", "stiffness matrix must be symmetric", "K = K^T");
  }
  Eigen::LLT<Eigen::MatrixXd> llt(s.M);
  if (llt.info() != Eigen::Success) {
    throw ConfigError::At(kNormalizeFn, "M", "(matrix)", "mass matrix must be positive definite",
                          "symmetric positive definite M");
  }
  return s;
}

void FirstOrder(const DelaySystem& s, Eigen::MatrixXd& a0, Eigen::MatrixXd& a1) {
  const Eigen::Index n = s.M.rows();
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(s.M);
  a0 = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  a1 = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  a0.topRightCorner(n, n).setIdentity();
  a0.bottomLeftCorner(n, n) = -lu.solve(s.K);
  a0.bottomRightCorner(n, n) = -lu.solve(s.C);
  a1.bottomLeftCorner(n, n) = -lu.solve(s.Kd);
  a1.bottomRightCorner(n, n) = -lu.solve(s.Cd);
}

Eigen::MatrixXd ChebyshevD(int nn) {
  Eigen::VectorXd t(nn + 1), c(nn + 1);
  for (int j = 0; j <= nn; ++j) {
    t(j) = std::cos(std::numbers::pi * j / nn);
    c(j) = ((j == 0 || j == nn) ? 2.0 : 1.0) * ((j % 2) ? -1.0 : 1.0);
  }
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(nn + 1, nn + 1);
  for (int i = 0; i <= nn; ++i) {
    for (int j = 0; j <= nn; ++j) {
      if (i != j) d(i, j) = (c(i) / c(j)) / (t(i) - t(j));
    }
    d(i, i) = -d.row(i).sum();
  }
  return d;
}

}  // namespace detail

namespace {

using detail::ChebyshevD;
using detail::FirstOrder;

constexpr std::string_view kAnalyzeFn = "rths::analysis::AnalyzeDelayStability";
using Complex = std::complex<double>;
using CMatrix = Eigen::MatrixXcd;

double OperatorNorm(const Eigen::MatrixXd& a) {
  if (a.size() == 0) return 0.0;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a);
  return svd.singularValues()(0);
}

std::vector<Complex> SortedByReal(const Eigen::VectorXcd& v) {
  std::vector<Complex> r(v.data(), v.data() + v.size());
  std::sort(r.begin(), r.end(), [](Complex a, Complex b) { return a.real() > b.real(); });
  return r;
}

std::vector<Complex> RootsOf(const DelaySystem& s, double tau, int nn) {
  Eigen::MatrixXd a0, a1;
  FirstOrder(s, a0, a1);
  const Eigen::Index m = a0.rows();
  if (tau <= 0.0) {
    Eigen::EigenSolver<Eigen::MatrixXd> es(a0 + a1, false);
    return SortedByReal(es.eigenvalues());
  }
  const Eigen::MatrixXd d = ChebyshevD(nn) * (2.0 / tau);
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(m * (nn + 1), m * (nn + 1));
  g.topLeftCorner(m, m) = a0;
  g.block(0, m * nn, m, m) = a1;
  for (int i = 1; i <= nn; ++i) {
    for (int j = 0; j <= nn; ++j) {
      g.block(m * i, m * j, m, m) = d(i, j) * Eigen::MatrixXd::Identity(m, m);
    }
  }
  Eigen::EigenSolver<Eigen::MatrixXd> es(g, false);
  return SortedByReal(es.eigenvalues());
}

}  // namespace

std::complex<double> CharacteristicDeterminant(const DelaySystem& system, std::complex<double> sv,
                                               double tau_s) {
  const DelaySystem s = detail::NormalizeDelaySystem(system);
  const Complex e = std::exp(-sv * tau_s);
  const CMatrix delta = (sv * sv) * s.M.cast<Complex>() + sv * s.C.cast<Complex>() +
                        s.K.cast<Complex>() +
                        e * (sv * s.Cd.cast<Complex>() + s.Kd.cast<Complex>());
  return delta.determinant() / s.M.determinant();
}

std::vector<std::complex<double>> SpectralRoots(const DelaySystem& system, double tau_s,
                                                int n_nodes) {
  if (!(n_nodes >= 2 && n_nodes <= 400)) {
    throw ConfigError::At("rths::analysis::SpectralRoots", "chebyshev_nodes",
                          fmt::format("{}", n_nodes), "out of range", "integer in [2, 400]");
  }
  if (!(tau_s >= 0.0) || !std::isfinite(tau_s)) {
    throw ConfigError::At("rths::analysis::SpectralRoots", "tau", fmt::format("{}", tau_s),
                          "delay must be finite and >= 0", ">= 0 s");
  }
  return RootsOf(detail::NormalizeDelaySystem(system), tau_s, n_nodes);
}

double RightmostRealPart(const DelaySystem& system, double tau_s, int n_nodes) {
  return SpectralRoots(system, tau_s, n_nodes).front().real();
}

DdeStabilityResult AnalyzeDelayStability(const DelaySystem& system,
                                         const DdeStabilityOptions& o) {
  if (!(o.grid_points >= 10 && o.grid_points <= 1000000)) {
    throw ConfigError::At(kAnalyzeFn, "grid_points", fmt::format("{}", o.grid_points),
                          "out of range", "integer in [10, 1000000]");
  }
  if (!(o.w_min_ratio > 0.0 && o.w_min_ratio < 1.0)) {
    throw ConfigError::At(kAnalyzeFn, "w_min_ratio", fmt::format("{}", o.w_min_ratio),
                          "out of range", "(0, 1)");
  }
  if (!(o.chebyshev_nodes >= 2 && o.chebyshev_nodes <= 400)) {
    throw ConfigError::At(kAnalyzeFn, "chebyshev_nodes", fmt::format("{}", o.chebyshev_nodes),
                          "out of range", "integer in [2, 400]");
  }
  if (!(o.verify_margin > 0.0 && o.verify_margin < 0.5)) {
    throw ConfigError::At(kAnalyzeFn, "verify_margin", fmt::format("{}", o.verify_margin),
                          "out of range", "(0, 0.5)");
  }
  const DelaySystem s = detail::NormalizeDelaySystem(system);
  const Eigen::Index n = s.M.rows();
  DdeStabilityResult r;

  // Stability at tau = 0 (exact eigenvalues of the undelayed system).
  {
    const std::vector<Complex> roots0 = RootsOf(s, 0.0, 2);
    double scale = 1.0;
    for (Complex z : roots0) scale = std::max(scale, std::abs(z));
    r.rightmost_real_at_zero = roots0.front().real();
    if (!(r.rightmost_real_at_zero < -1e-10 * scale)) {
      throw ConfigError::At(
          kAnalyzeFn, "system",
          fmt::format("max Re s = {:.6g} 1/s at tau = 0", r.rightmost_real_at_zero),
          "not stable without delay", "M, C + Cd, K + Kd with all roots in the left half-plane");
    }
  }

  // Modes of (K, M), mass-normalized.
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ges(s.K, s.M);
  const Eigen::MatrixXd phi = ges.eigenvectors();
  const Eigen::MatrixXd cm = phi.transpose() * s.C * phi;
  const Eigen::MatrixXd cdm = phi.transpose() * s.Cd * phi;
  const Eigen::MatrixXd kdm = phi.transpose() * s.Kd * phi;
  for (const Eigen::MatrixXd* x : {&cm, &cdm, &kdm}) {
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) {
        if (i == j || (*x)(i, j) == 0.0) continue;
        const double d = std::sqrt(std::abs((*x)(i, i) * (*x)(j, j)));
        r.max_modal_coupling = std::max(
            r.max_modal_coupling,
            d > 0.0 ? std::abs((*x)(i, j)) / d : std::numeric_limits<double>::infinity());
      }
    }
  }
  double best_mode_tau = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < n; ++i) {
    ModeStability ms;
    ms.index = static_cast<int>(i);
    const double lam = ges.eigenvalues()(i);
    ms.natural_frequency_rad_s = std::sqrt(std::max(lam, 0.0));
    ms.modal = DelayedSdof{.m = 1.0, .c = cm(i, i), .k = lam, .c_e = cdm(i, i), .k_e = kdm(i, i)};
    ms.stable_without_delay = (ms.modal.c + ms.modal.c_e > 0.0) && (ms.modal.k + ms.modal.k_e > 0.0);
    if (ms.stable_without_delay) {
      ms.result = ComputeCriticalDelay(ms.modal);
      if (!ms.result.delay_independent && ms.result.tau_s < best_mode_tau) {
        best_mode_tau = ms.result.tau_s;
        r.limiting_mode = ms.index;
      }
    } else {
      ms.result.tau_s = std::numeric_limits<double>::quiet_NaN();
    }
    r.modes.push_back(ms);
  }

  // Frequency bound of every crossing.
  const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(s.M, Eigen::EigenvaluesOnly)
                          .eigenvalues()(0);
  const double bc = OperatorNorm(s.C) + OperatorNorm(s.Cd);
  const double bk = OperatorNorm(s.K) + OperatorNorm(s.Kd);
  r.omega_max_rad_s = 1.05 * (bc + std::sqrt(bc * bc + 4.0 * lmin * bk)) / (2.0 * lmin);
  // The same bound in mass-normalized coordinates (L L^T = M, X~ = L^-1 X L^-T) is tighter when
  // M is badly scaled (|K~| is the largest w_i^2 instead of |K| / lambda_min(M)); both hold, so
  // the smaller one is used.
  {
    const Eigen::LLT<Eigen::MatrixXd> llt(s.M);
    auto tilde = [&](const Eigen::MatrixXd& x) {
      const Eigen::MatrixXd y = llt.matrixL().solve(x);
      return Eigen::MatrixXd(llt.matrixL().solve(y.transpose()).transpose());
    };
    const double tc = OperatorNorm(tilde(s.C)) + OperatorNorm(tilde(s.Cd));
    const double tk = OperatorNorm(tilde(s.K)) + OperatorNorm(tilde(s.Kd));
    const double w_norm = 1.05 * 0.5 * (tc + std::sqrt(tc * tc + 4.0 * tk));
    if (std::isfinite(w_norm) && w_norm > 0.0) r.omega_max_rad_s = std::min(r.omega_max_rad_s, w_norm);
  }
  if (!(r.omega_max_rad_s > 0.0)) r.omega_max_rad_s = 1.0;

  // Grid: log-spaced plus the natural frequencies (centres of narrow crossing bands).
  std::vector<double> grid;
  const double w_lo = o.w_min_ratio * r.omega_max_rad_s;
  for (int j = 0; j < o.grid_points; ++j) {
    grid.push_back(w_lo * std::pow(r.omega_max_rad_s / w_lo,
                                   static_cast<double>(j) / (o.grid_points - 1)));
  }
  for (const auto& ms : r.modes) {
    if (ms.natural_frequency_rad_s > w_lo && ms.natural_frequency_rad_s < r.omega_max_rad_s) {
      grid.push_back(ms.natural_frequency_rad_s);
    }
  }
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());

  detail::SearchCrossings(s, grid, r);
  if (r.stable_for_all_delays) {
    r.rightmost_real_below = r.rightmost_real_above = std::numeric_limits<double>::quiet_NaN();
    r.verified = false;
    return r;
  }
  detail::CrossingMode(s, phi, r);
  if (!o.verify) return r;
  detail::VerifyCrossing(s, o, r);
  return r;
}

}  // namespace rths::analysis
