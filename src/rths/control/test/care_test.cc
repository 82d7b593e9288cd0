// CARE solver: against scipy (regulator, filter, cross term), an analytic scalar solution,
// residuals, closed-loop stability and error reporting.
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>

#include "rths/control/care.h"
#include "rths/control/lqg.h"
#include "rths/core/error.h"
#include "test_support.h"

namespace rths::control {
namespace care_test {

double RelDiff(const Eigen::MatrixXd& x, const Eigen::MatrixXd& ref) {
  return (x - ref).norm() / ref.norm();
}

TEST(Care, ScalarMatchesAnalyticRoot) {
  // 2 a p − b² p² / r + q = 0  →  p = (a r + sqrt(a² r² + b² q r)) / b².
  for (double a : {-3.0, 0.0, 2.5}) {
    const double b = 0.7, q = 4.0, r = 0.3;
    Eigen::MatrixXd am(1, 1), bm(1, 1), qm(1, 1), rm(1, 1);
    am << a;
    bm << b;
    qm << q;
    rm << r;
    const CareResult res = SolveCare(am, bm, qm, rm);
    const double exact = (a * r + std::sqrt(a * a * r * r + b * b * q * r)) / (b * b);
    EXPECT_NEAR(res.p(0, 0), exact, 1e-13 * exact) << "a=" << a;
  }
}

TEST(Care, DoubleIntegratorMatchesAnalytic) {
  // A = [0 1; 0 0], B = [0; 1], Q = I, R = 1: P = [√3 1; 1 √3].
  Eigen::MatrixXd a(2, 2), b(2, 1), q = Eigen::MatrixXd::Identity(2, 2), r(1, 1);
  a << 0, 1, 0, 0;
  b << 0, 1;
  r << 1;
  const CareResult res = SolveCare(a, b, q, r);
  Eigen::MatrixXd exact(2, 2);
  exact << std::sqrt(3.0), 1.0, 1.0, std::sqrt(3.0);
  EXPECT_LT((res.p - exact).norm(), 1e-13);
}

struct LqrCase {
  const char* tag;
  double force_weight;
  int floor;
};

void PrintTo(const LqrCase& c, std::ostream* os) { *os << c.tag; }

class Seed002Riccati : public ::testing::TestWithParam<LqrCase> {};

TEST_P(Seed002Riccati, RegulatorMatchesScipyAndStabilizes) {
  const LqrCase c = GetParam();
  LqgSpec spec;
  spec.force_weight = c.force_weight;
  spec.regulated_floor = c.floor;
  const LqgDesign d = DesignLqg(spec);
  const Eigen::VectorXd bf = d.b.col(1);
  const Eigen::MatrixXd q = d.output_weight * d.c_z.transpose() * d.c_z;
  Eigen::MatrixXd r(1, 1);
  r << d.force_weight + d.output_weight * d.d_z * d.d_z;
  const Eigen::MatrixXd n = d.output_weight * d.d_z * d.c_z.transpose();
  // scipy runs in the paper's units (kN, mm, s; accelerations mm/s²): z and the weighted
  // acceleration scale alike, f_kN = 1e-3 f_N, so B → 1e6 B, D_z → 1e6 D_z, R → 1e12 R, N → 1e6 N
  // and J → 1e6 J: P is numerically unchanged. In SI the bang-bang weight R = 1e-15 leaves
  // scipy itself only ~2e-8 accurate (checked against a 40-digit Newton solution); in paper
  // units it is ~1e-13.
  constexpr double kIn = 1e6;
  const Eigen::MatrixXd ref = test::ScipyCare(d.a, kIn * bf, q, kIn * kIn * r,
                                              d.d_z != 0.0 ? Eigen::MatrixXd(kIn * n)
                                                           : Eigen::MatrixXd(),
                                              c.tag);
  ASSERT_EQ(ref.rows(), 6);
  const double rel = RelDiff(d.lqr_care.p, ref);
  RecordProperty("relative_difference_to_scipy", std::to_string(rel));
  std::printf("[%s] LQR ‖P − P_scipy‖/‖P_scipy‖ = %.3e, relative residual %.3e, sign its %d, "
              "refinements %d\n",
              c.tag, rel, d.lqr_care.relative_residual, d.lqr_care.sign_iterations,
              d.lqr_care.refinement_steps);
  EXPECT_LT(rel, 1e-8);
  // Rounding floor: the residual's terms are ~cond(P) larger than Q (cond P ≈ 2e8 bang-bang).
  EXPECT_LT(d.lqr_care.relative_residual, 1e-11);
  // Gain: K = R⁻¹(bᵀP + Nᵀ) reproduces with the scipy P.
  const Eigen::RowVectorXd k_ref = (bf.transpose() * ref + n.transpose()) / r(0, 0);
  EXPECT_LT((d.lqr_gain - k_ref).norm() / k_ref.norm(), 1e-8);
  // Closed loop A − b_f K is Hurwitz.
  EXPECT_LT(SpectralAbscissa(d.a - bf * d.lqr_gain), 0.0);
  // P symmetric positive semi-definite (positive definite: (A, C_z) observable here).
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(d.lqr_care.p);
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(
    Weights, Seed002Riccati,
    ::testing::Values(LqrCase{"force_tracking", kForceTrackingForceWeight, -1},
                      LqrCase{"bang_bang", kBangBangForceWeight, -1},
                      // Floor 1's absolute acceleration depends on f directly: D_z ≠ 0, the
                      // cross term N = C_zᵀ Q D_z is exercised.
                      LqrCase{"cross_term", kForceTrackingForceWeight, 0}),
    [](const auto& info) { return std::string(info.param.tag); });

TEST(Seed002Riccati, CrossTermCaseHasNonzeroFeedthrough) {
  LqgSpec spec;
  spec.regulated_floor = 0;
  const LqgDesign d = DesignLqg(spec);
  EXPECT_NE(d.d_z, 0.0);
  spec.regulated_floor = -1;
  EXPECT_EQ(DesignLqg(spec).d_z, 0.0);  // the top floor is not directly driven by f
}

TEST(Seed002Riccati, KalmanFilterMatchesScipyAndObserverIsStable) {
  const LqgDesign d = DesignLqg(LqgSpec{});
  const Eigen::VectorXd bg = d.b.col(0);
  const Eigen::MatrixXd w = d.noise_ratio * bg * bg.transpose();
  const Eigen::MatrixXd v = Eigen::MatrixXd::Identity(5, 5);
  // Filter equation = regulator equation of the dual (Aᵀ, Cᵀ).
  const Eigen::MatrixXd ref =
      test::ScipyCare(d.a.transpose(), d.c_meas.transpose(), w, v, Eigen::MatrixXd(), "kalman");
  ASSERT_EQ(ref.rows(), 6);
  const double rel = RelDiff(d.kalman_care.p, ref);
  std::printf("Kalman ‖P − P_scipy‖/‖P_scipy‖ = %.3e, relative residual %.3e\n", rel,
              d.kalman_care.relative_residual);
  EXPECT_LT(rel, 1e-8);
  EXPECT_LT(d.kalman_care.relative_residual, 1e-12);
  // Direct filter-form residual A P + P Aᵀ − P Cᵀ V⁻¹ C P + W.
  const Eigen::MatrixXd& p = d.kalman_care.p;
  const Eigen::MatrixXd res =
      d.a * p + p * d.a.transpose() - p * d.c_meas.transpose() * d.c_meas * p + w;
  EXPECT_LT(res.norm() / (w.norm() + 2 * (d.a * p).norm()), 1e-12);
  // Observer A − L C is Hurwitz; L = P Cᵀ V⁻¹; the force channel carries no gain.
  const double abscissa = SpectralAbscissa(d.observer_a);
  std::printf("observer spectral abscissa %.4f 1/s\n", abscissa);
  EXPECT_LT(abscissa, 0.0);
  EXPECT_LT(d.kalman_gain.col(4).norm(), 1e-12 * d.kalman_gain.norm());
}

TEST(Care, RejectsIndefiniteWeightAndUnstabilizableSystem) {
  Eigen::MatrixXd a(1, 1), b(1, 1), q(1, 1), r(1, 1);
  a << 1;
  b << 1;
  q << 1;
  r << -1;
  EXPECT_THROW(SolveCare(a, b, q, r), ConfigError);
  r << 1;
  b << 0;  // unstable mode, no input: no stabilizing solution
  try {
    SolveCare(a, b, q, r, Eigen::MatrixXd(), "lqr");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("lqr"), std::string::npos) << e.what();
  }
  Eigen::MatrixXd bad(2, 1);
  EXPECT_THROW(SolveCare(a, bad, q, r), ConfigError);
}

}  // namespace care_test
}  // namespace rths::control
