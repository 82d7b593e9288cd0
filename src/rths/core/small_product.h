// Matrix–vector products of the step path's small dense matrices (structural integrators,
// linear structures). Eigen's dynamic-size product calls its general matrix–vector kernel
// whatever the size; for 3 × 3 (the seed-002 building) these do the kernel's arithmetic in the
// kernel's order — c = a₀x₀ + a₁x₁ + a₂x₂ accumulated column by column from the first, then
// y ∓ c — on fixed-size vectors, without the kernel's call and blocking, so the results are the
// same to the last bit (test: core/test/core_test.cc; measured: docs/performance.md, "The whole
// job"). Other sizes take Eigen's product. y and x have unit inner stride (Eigen vectors,
// Ref<VectorXd>) and do not alias a.
//
// The step's element-wise vector work (the integrators' state updates and copies, the structure's
// load vector) is written as plain loops next to it for the same reason: Eigen's dynamic-size
// expression costs 30-110 instructions on a 3-vector (callgrind, docs/performance.md) and a loop
// a tenth of that, with each element's arithmetic exactly Eigen's (the same operations in the
// same order, so the same bits).
#pragma once

#include <Eigen/Core>

namespace rths {
namespace internal {

// c = a x for 3 × 3 a, column by column.
inline Eigen::Vector3d Product3(const Eigen::MatrixXd& a, const double* x) noexcept {
  const Eigen::Map<const Eigen::Matrix3d> m(a.data());
  Eigen::Vector3d c = m.col(0) * x[0];
  c += m.col(1) * x[1];
  c += m.col(2) * x[2];
  return c;
}

}  // namespace internal

// y = a x
template <class Y, class X>
void AssignProduct(Y&& y, const Eigen::MatrixXd& a, const X& x) noexcept {
  if (a.rows() == 3 && a.cols() == 3) {
    Eigen::Map<Eigen::Vector3d>(y.data()) = internal::Product3(a, x.data());
  } else {
    y.noalias() = a * x;
  }
}

// y -= a x
template <class Y, class X>
void SubtractProduct(Y&& y, const Eigen::MatrixXd& a, const X& x) noexcept {
  if (a.rows() == 3 && a.cols() == 3) {
    Eigen::Map<Eigen::Vector3d>(y.data()) -= internal::Product3(a, x.data());
  } else {
    y.noalias() -= a * x;
  }
}

// y = x for vectors of the same size, without Eigen's resize check and vector loop (the step's
// state copies; exact).
template <class Y, class X>
void CopyVector(Y& y, const X& x) noexcept {
  const double* src = x.data();
  double* dst = y.data();
  for (Eigen::Index i = 0; i < x.size(); ++i) dst[i] = src[i];
}

}  // namespace rths
