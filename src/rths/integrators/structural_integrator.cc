#include "rths/integrators/structural_integrator.h"

#include <fmt/format.h>

#include <Eigen/LU>
#include <cassert>
#include <cmath>
#include <utility>

#include "rths/core/error.h"
#include "rths/core/small_product.h"
#include "rths/integrators/chen_ricles.h"
#include "rths/integrators/kr_alpha.h"
#include "rths/integrators/newmark.h"
#include "rths/integrators/structural_exact.h"
#include "rths/integrators/structural_rk4.h"

namespace rths::integrators {
namespace {

std::string SizeOf(const Eigen::MatrixXd& m) { return fmt::format("{}x{}", m.rows(), m.cols()); }

void CheckSquare(const Eigen::MatrixXd& m, Eigen::Index n, std::string_view key) {
  if (m.rows() != n || m.cols() != n) {
    throw ConfigError::At("", key, SizeOf(m), fmt::format("must be {}x{} like M", n, n));
  }
  if (!m.allFinite()) throw ConfigError::At("", key, "", "entries must be finite");
}

}  // namespace

StructuralIntegrator::StructuralIntegrator(std::string name, const Eigen::MatrixXd& M,
                                           const Eigen::MatrixXd& C, const Eigen::MatrixXd& K,
                                           double h)
    : name_(std::move(name)), h_(h), m_(M), c_(C), k_(K) {
  const Eigen::Index n = M.rows();
  if (n == 0 || M.cols() != n) {
    throw ConfigError::At("", "M", SizeOf(M), "mass matrix must be square and non-empty");
  }
  CheckSquare(M, n, "M");
  CheckSquare(C, n, "C");
  CheckSquare(K, n, "K");
  if (!(h > 0.0) || !std::isfinite(h)) {
    throw ConfigError::At("", "h", fmt::format("{}", h), "time step must be finite", "h > 0");
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
  if (!lu.isInvertible()) {
    throw ConfigError::At("", "M", SizeOf(M), "mass matrix is singular",
                          "an invertible mass matrix (no massless DOF)");
  }
  m_inv_ = lu.inverse();
  x_ = v_ = a_ = x_next_ = v_next_ = a_next_ = residual_ = Eigen::VectorXd::Zero(n);
}

void StructuralIntegrator::Initialize(const Eigen::Ref<const Eigen::VectorXd>& x0,
                                      const Eigen::Ref<const Eigen::VectorXd>& v0,
                                      const Eigen::Ref<const Eigen::VectorXd>& p0) {
  const Eigen::Index n = x_.size();
  for (auto [vec, key] : {std::pair{&x0, "x0"}, std::pair{&v0, "v0"}, std::pair{&p0, "p0"}}) {
    if (vec->size() != n) {
      throw ConfigError::At("", key, fmt::format("size {}", vec->size()),
                            fmt::format("initial vector must have n = {} entries", n));
    }
  }
  x_ = x0;
  v_ = v0;
  EquilibriumAcceleration(p0, x_, v_, a_);
  x_next_ = x_;
  v_next_ = v_;
  a_next_ = a_;
  OnInitialize();
}

void StructuralIntegrator::Correct(const Eigen::Ref<const Eigen::VectorXd>& p_next) {
  assert(p_next.size() == n());
  EquilibriumAcceleration(p_next, x_next_, v_next_, a_next_);
  Commit();
}

void StructuralIntegrator::EquilibriumAcceleration(const Eigen::Ref<const Eigen::VectorXd>& p,
                                                   const Eigen::VectorXd& x,
                                                   const Eigen::VectorXd& v,
                                                   Eigen::VectorXd& a_out) {
  CopyVector(residual_, p);
  SubtractProduct(residual_, c_, v);
  SubtractProduct(residual_, k_, x);
  AssignProduct(a_out, m_inv_, residual_);
}

void StructuralIntegrator::Commit() {
  CopyVector(x_, x_next_);
  CopyVector(v_, v_next_);
  CopyVector(a_, a_next_);
}

namespace internal {

Eigen::MatrixXd WithSpecimenEstimate(const Eigen::MatrixXd& base, const Eigen::MatrixXd& estimate,
                                     std::string_view key) {
  if (estimate.size() == 0) return base;
  CheckSquare(estimate, base.rows(), key);
  return base + estimate;
}

}  // namespace internal

std::string_view StructuralIntegratorNames() {
  return "rk4, exact_zoh, exact_foh, newmark, cr, kr_alpha";
}

std::unique_ptr<StructuralIntegrator> MakeStructuralIntegrator(
    std::string_view name, const Eigen::MatrixXd& M, const Eigen::MatrixXd& C,
    const Eigen::MatrixXd& K, double h, const StructuralIntegratorOptions& options) {
  if (name == "rk4") return std::make_unique<StructuralRk4>(M, C, K, h);
  if (name == "exact_zoh") return std::make_unique<StructuralExact>(M, C, K, h, Hold::kZeroOrder);
  if (name == "exact_foh") return std::make_unique<StructuralExact>(M, C, K, h, Hold::kFirstOrder);
  if (name == "newmark") return std::make_unique<NewmarkAverageAcceleration>(M, C, K, h);
  if (name == "cr") return std::make_unique<ChenRicles>(M, C, K, h, options);
  if (name == "kr_alpha") return std::make_unique<KrAlpha>(M, C, K, h, options);
  throw ConfigError::At("", "integrator", fmt::format("\"{}\"", name), "unknown integrator",
                        StructuralIntegratorNames());
}

}  // namespace rths::integrators
