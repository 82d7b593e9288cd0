#include "rths/analysis/phase_delay.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>
#include <string_view>

#include "rths/core/error.h"

namespace rths::analysis {
namespace {

constexpr std::string_view kPhaseDelayFn = "rths::analysis::PhaseDelay";

// Index of the first non-zero coefficient; throws when none or a coefficient is not finite.
std::size_t Leading(const std::vector<double>& p, std::string_view key) {
  for (double c : p) {
    if (!std::isfinite(c)) {
      throw ConfigError::At(kPhaseDelayFn, key, fmt::format("{}", c), "coefficient not finite",
                            "finite numbers");
    }
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i] != 0.0) return i;
  }
  throw ConfigError::At(kPhaseDelayFn, key, fmt::format("[{}]", fmt::join(p, ", ")),
                        "polynomial is empty or all zero",
                        "coefficients in descending powers of s, one non-zero");
}

double ArgSum(const std::vector<double>& p, std::size_t lead, double w) {
  double a = 0.0;
  for (std::complex<double> r : PolynomialRoots(std::vector<double>(p.begin() + lead, p.end()))) {
    a += std::arg(std::complex<double>(0.0, w) - r);
  }
  return a;
}

}  // namespace

std::vector<std::complex<double>> PolynomialRoots(const std::vector<double>& c) {
  std::size_t lead = 0;
  while (lead < c.size() && c[lead] == 0.0) ++lead;
  if (lead == c.size()) return {};
  const int n = static_cast<int>(c.size() - lead) - 1;
  if (n <= 0) return {};
  Eigen::MatrixXd comp = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) comp(0, j) = -c[lead + 1 + j] / c[lead];
  for (int i = 1; i < n; ++i) comp(i, i - 1) = 1.0;
  Eigen::EigenSolver<Eigen::MatrixXd> es(comp, false);
  std::vector<std::complex<double>> r(es.eigenvalues().data(),
                                      es.eigenvalues().data() + n);
  return r;
}

std::complex<double> Evaluate(const TransferFunction& g, std::complex<double> s) {
  Leading(g.num, "num");
  Leading(g.den, "den");
  std::complex<double> nv = 0.0, dv = 0.0;
  for (double b : g.num) nv = nv * s + b;
  for (double a : g.den) dv = dv * s + a;
  return nv / dv;
}

double Phase(const TransferFunction& g, double w) {
  const std::size_t ln = Leading(g.num, "num");
  const std::size_t ld = Leading(g.den, "den");
  const double gain = g.num[ln] / g.den[ld];
  return (gain < 0.0 ? std::numbers::pi : 0.0) + ArgSum(g.num, ln, w) - ArgSum(g.den, ld, w);
}

double PhaseDelay(const TransferFunction& g, double w) {
  if (!(w > 0.0) || !std::isfinite(w)) {
    throw ConfigError::At(kPhaseDelayFn, "omega", fmt::format("{}", w),
                          "frequency must be positive", "> 0 rad/s");
  }
  return -Phase(g, w) / w;
}

double ResidualDelay(const TransferFunction& compensator, const TransferFunction& plant, double w,
                     double extra_delay_s) {
  if (!(w > 0.0) || !std::isfinite(w)) {
    throw ConfigError::At(kPhaseDelayFn, "omega", fmt::format("{}", w),
                          "frequency must be positive", "> 0 rad/s");
  }
  return -(Phase(compensator, w) + Phase(plant, w)) / w + extra_delay_s;
}

}  // namespace rths::analysis
