#include "rths/integrators/chen_ricles.h"

#include <Eigen/LU>

#include "rths/core/error.h"
#include "rths/core/small_product.h"

namespace rths::integrators {

ChenRicles::ChenRicles(const Eigen::MatrixXd& M, const Eigen::MatrixXd& C, const Eigen::MatrixXd& K,
                       double h, const StructuralIntegratorOptions& options)
    : StructuralIntegrator("cr", M, C, K, h), alpha_a_(Eigen::VectorXd::Zero(M.rows())) {
  // Model-based coefficient matrix alpha = 4 (4 M + 2 h C_m + h^2 K_m)^-1 M.
  const Eigen::MatrixXd c_model =
      internal::WithSpecimenEstimate(c_, options.specimen_damping, "specimen_damping");
  const Eigen::MatrixXd k_model =
      internal::WithSpecimenEstimate(k_, options.specimen_stiffness, "specimen_stiffness");
  const Eigen::MatrixXd d = 4.0 * m_ + (2.0 * h_) * c_model + (h_ * h_) * k_model;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(d);
  if (!lu.isInvertible()) {
    throw ConfigError::At("", "K, C, M", "", "CR matrix 4 M + 2 h C + h^2 K is singular");
  }
  alpha_ = 4.0 * lu.solve(m_);
}

void ChenRicles::Predict(const Eigen::Ref<const Eigen::VectorXd>& /*p_k*/,
                         const Eigen::Ref<const Eigen::VectorXd>& /*p_next_estimate*/) {
  AssignProduct(alpha_a_, alpha_, a_);
  // Element by element, the arithmetic of v + h αa and (x + h v) + h² αa (core/small_product.h).
  const double h = h_, hh = h_ * h_;
  for (Eigen::Index i = 0; i < x_.size(); ++i) {
    v_next_[i] = v_[i] + h * alpha_a_[i];
    x_next_[i] = x_[i] + h * v_[i] + hh * alpha_a_[i];
  }
}

}  // namespace rths::integrators
