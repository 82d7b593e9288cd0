#include "rths/structures/linear_mdof.h"

#include <fmt/format.h>

#include <cmath>

#include "rths/core/error.h"
#include "rths/core/small_product.h"
#include "rths/core/units.h"

namespace rths::structures {
namespace {

void Require(bool ok, std::string_view where, std::string_view key, const std::string& problem) {
  if (!ok) throw ConfigError::At(where, key, "", problem);
}

bool AllFinite(const Eigen::MatrixXd& m) { return m.allFinite(); }

}  // namespace

void LinearMdofParams::Validate(std::string_view where) const {
  const auto n = M.rows();
  Require(n > 0 && M.cols() == n, where, "M", fmt::format("must be square and non-empty, got {}x{}", M.rows(), M.cols()));
  Require(C.rows() == n && C.cols() == n, where, "C", fmt::format("must be {}x{} like M, got {}x{}", n, n, C.rows(), C.cols()));
  Require(K.rows() == n && K.cols() == n, where, "K", fmt::format("must be {}x{} like M, got {}x{}", n, n, K.rows(), K.cols()));
  Require(G.size() == n, where, "G", fmt::format("must have {} entries like M, got {}", n, G.size()));
  Require(L.size() == n, where, "L", fmt::format("must have {} entries like M, got {}", n, L.size()));
  for (auto [m, key] : {std::pair{&M, "M"}, {&C, "C"}, {&K, "K"}}) {
    Require(AllFinite(*m), where, key, "has a non-finite entry");
    Require((*m - m->transpose()).norm() <= 1e-9 * (1.0 + m->norm()), where, key, "must be symmetric");
  }
  Require(G.allFinite(), where, "G", "has a non-finite entry");
  Require(L.allFinite(), where, "L", "has a non-finite entry");
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> em(M), ec(C), ek(K);
  Require(em.eigenvalues().minCoeff() > 0, where, "M", "must be positive definite");
  Require(ec.eigenvalues().minCoeff() >= -1e-9 * (1.0 + C.norm()), where, "C", "must be positive semi-definite");
  Require(ek.eigenvalues().minCoeff() >= -1e-9 * (1.0 + K.norm()), where, "K", "must be positive semi-definite");
}

LinearMdofParams BenchmarkBuilding3Dof() {
  using units::kKNperMm;
  LinearMdofParams p;
  p.name = "benchmark_3dof";
  p.M = 1e-3 * Eigen::Vector3d(20.25, 20.25, 20.25).asDiagonal().toDenseMatrix() * kKNperMm;
  p.C.resize(3, 3);
  p.C << 7.242, -2.069, 0, -2.069, 4.139, -2.069, 0, -2.069, 2.069;
  p.C *= 1e-3 * kKNperMm;
  p.K.resize(3, 3);
  p.K << 9.933, -5.662, 0, -5.662, 11.34, -5.662, 0, -5.662, 5.662;
  p.K *= kKNperMm;
  p.G = Eigen::Vector3d(-1, 0, 0);
  p.L = Eigen::Vector3d(1, 1, 1);
  return p;
}

LinearMdof::LinearMdof(LinearMdofParams p) : p_(std::move(p)) {
  p_.Validate(p_.name);
  const int nn = n();
  minv_ = p_.M.inverse();
  minv_c_ = minv_ * p_.C;
  minv_k_ = minv_ * p_.K;
  minv_g_ = minv_ * p_.G;
  ml_ = p_.M * p_.L;
  a_ = Eigen::MatrixXd::Zero(2 * nn, 2 * nn);
  a_.topRightCorner(nn, nn).setIdentity();
  a_.bottomLeftCorner(nn, nn) = -minv_k_;
  a_.bottomRightCorner(nn, nn) = -minv_c_;
  b_ = Eigen::MatrixXd::Zero(2 * nn, 2);
  b_.bottomRows(nn).col(0) = -p_.L;
  b_.bottomRows(nn).col(1) = minv_g_;
  // y = [x''_abs (n); d = −Gᵀx ; f]: seed 002 Eq. (13)–(15) (for G = [−1,0,0], d = x_1).
  cmeas_ = Eigen::MatrixXd::Zero(nn + 2, 2 * nn);
  cmeas_.topLeftCorner(nn, nn) = -minv_k_;
  cmeas_.topRightCorner(nn, nn) = -minv_c_;
  cmeas_.row(nn).head(nn) = -p_.G.transpose();
  dmeas_ = Eigen::MatrixXd::Zero(nn + 2, 2);
  dmeas_.topRows(nn).col(1) = minv_g_;
  dmeas_(nn + 1, 1) = 1.0;
}

void LinearMdof::Load(double f, double ag, Eigen::Ref<Eigen::VectorXd> out) const noexcept {
  // Element by element, Eigen's arithmetic of out = G f; out -= ml ag (core/small_product.h).
  for (Eigen::Index i = 0; i < out.size(); ++i) {
    out[i] = p_.G[i] * f;
    out[i] -= ml_[i] * ag;
  }
}

void LinearMdof::AbsoluteAcceleration(const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const Eigen::Ref<const Eigen::VectorXd>& v, double f,
                                      Eigen::Ref<Eigen::VectorXd> out) const noexcept {
  for (Eigen::Index i = 0; i < out.size(); ++i) out[i] = minv_g_[i] * f;
  SubtractProduct(out, minv_c_, v);
  SubtractProduct(out, minv_k_, x);
}

Eigen::VectorXd LinearMdof::NaturalFrequenciesHz() const {
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(p_.K, p_.M);
  Eigen::VectorXd w2 = es.eigenvalues();
  Eigen::VectorXd f(w2.size());
  for (int i = 0; i < w2.size(); ++i) f(i) = std::sqrt(std::max(0.0, w2(i))) / (2 * M_PI);
  return f;
}

}  // namespace rths::structures
