#include "rths/structures/rail_vehicle.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>

#include "rths/core/error.h"
#include "rths/core/testing/limit_malloc.h"

namespace rths::structures {
namespace rail_vehicle_test {

// Seed 003 Eq. (19) written out term by term (independent of the model's matrices): returns
// [y', v'] for the state (y, v) and inputs y_r, F (vehicle side, force on the carbody).
std::array<double, 6> Eq19(const RailVehicleParams& p, const std::array<double, 6>& z, double y_r,
                           double f) {
  const double yc = z[0], yf = z[1], yw = z[2], vw = z[5];
  const double fsd = f;
  const double ac = (-p.secondary_stiffness * (yc - yf) + fsd) / p.carbody_mass;
  const double af = (p.secondary_stiffness * (yc - yf) - fsd - p.primary_stiffness * (yf - yw)) /
                    p.frame_mass;
  const double aw = (p.primary_stiffness * (yf - yw) - 2.0 * p.creep_coefficient * vw / p.speed +
                     p.gravity_stiffness * (y_r - yw)) /
                    p.wheelset_mass;
  return {z[3], z[4], z[5], ac, af, aw};
}

TEST(RailVehicle, Seed003Values) {
  const RailVehicleParams p = Seed003RailVehicle();
  EXPECT_EQ(p.carbody_mass, 21582.0);
  EXPECT_EQ(p.frame_mass, 3905.0);
  EXPECT_EQ(p.wheelset_mass, 1517.0);
  EXPECT_EQ(p.secondary_stiffness, 3.5e5);
  EXPECT_EQ(p.primary_stiffness, 9e6);
  EXPECT_EQ(p.gravity_stiffness, 20e6);
  EXPECT_EQ(p.creep_coefficient, 9.98e6);
  EXPECT_NEAR(p.speed, 41.6667, 1e-4);
}

// Independent eigen-analysis: det(K − λ M) = 0 is a cubic in λ = ω², whose coefficients follow
// from the entries of K/M by hand; its three real roots by the trigonometric (Viète) formula.
TEST(RailVehicle, NaturalFrequenciesAndModesMatchCharacteristicCubic) {
  const RailVehicleParams p = Seed003RailVehicle();
  RailVehicleLateral model(p, 1e-3);
  const double mc = p.carbody_mass, mf = p.frame_mass, mw = p.wheelset_mass;
  const double ks = p.secondary_stiffness, kp = p.primary_stiffness, kg = p.gravity_stiffness;
  // det(K − λM) = −mc mf mw (λ³ + b λ² + c λ + d), expanded from the tridiagonal determinant.
  const double a11 = ks / mc, a22 = (ks + kp) / mf, a33 = (kp + kg) / mw;
  const double e12 = ks * ks / (mc * mf), e23 = kp * kp / (mf * mw);
  const double b = -(a11 + a22 + a33);
  const double c = a11 * a22 + a11 * a33 + a22 * a33 - e12 - e23;
  const double d = -(a11 * a22 * a33 - a11 * e23 - a33 * e12);
  // Depressed cubic t³ + P t + Q, λ = t − b/3.
  const double P = c - b * b / 3.0, Q = 2.0 * b * b * b / 27.0 - b * c / 3.0 + d;
  std::array<double, 3> lam{};
  for (int k = 0; k < 3; ++k) {
    lam[k] = 2.0 * std::sqrt(-P / 3.0) *
                 std::cos(std::acos(3.0 * Q / (2.0 * P) * std::sqrt(-3.0 / P)) / 3.0 -
                          2.0 * M_PI * k / 3.0) -
             b / 3.0;
  }
  std::sort(lam.begin(), lam.end());
  const Eigen::Vector3d f = model.NaturalFrequenciesHz();
  const Eigen::Matrix3d phi = model.ModeShapes();
  for (int k = 0; k < 3; ++k) {
    const double f_ref = std::sqrt(lam[k]) / (2.0 * M_PI);
    EXPECT_NEAR(f(k), f_ref, 1e-9 * f_ref) << "mode " << k;
    // Mode shape from rows 1 and 3 of (K − λ M) φ = 0 with φ_c = 1.
    const double r_f = (ks - lam[k] * mc) / ks;
    const double r_w = kp * r_f / (kp + kg - lam[k] * mw);
    Eigen::Vector3d ref(1.0, r_f, r_w);
    Eigen::Index imax = 0;
    ref.cwiseAbs().maxCoeff(&imax);
    ref /= ref(imax);
    EXPECT_NEAR((phi.col(k) - ref).norm(), 0.0, 1e-7) << "mode " << k;
  }
  // Carbody sway, frame, wheelset (reported in the header and docs).
  EXPECT_NEAR(f(0), 0.623, 0.001);
  EXPECT_NEAR(f(1), 6.394, 0.001);
  EXPECT_NEAR(f(2), 22.450, 0.001);
}

// The damped eigenvalues of A are roots of det(M s² + C s + K) (computed directly, complex).
TEST(RailVehicle, StateMatrixEigenvaluesAreRootsOfTheQuadraticEigenproblem) {
  RailVehicleLateral model(Seed003RailVehicle(), 1e-3);
  Eigen::EigenSolver<Eigen::MatrixXd> es(model.A());
  const Eigen::Matrix3cd m = model.M().cast<std::complex<double>>();
  const Eigen::Matrix3cd c = model.C().cast<std::complex<double>>();
  const Eigen::Matrix3cd k = model.K().cast<std::complex<double>>();
  double carbody_zeta = 0.0, carbody_hz = 1e9;
  for (int i = 0; i < 6; ++i) {
    const std::complex<double> s = es.eigenvalues()(i);
    const Eigen::Matrix3cd q = m * s * s + c * s + k;
    // Relative to the product of the diagonal magnitudes.
    const double scale = std::abs(q(0, 0)) * std::abs(q(1, 1)) * std::abs(q(2, 2)) +
                         std::abs(q(0, 1) * q(1, 0) * q(2, 2)) +
                         std::abs(q(1, 2) * q(2, 1) * q(0, 0));
    EXPECT_LT(std::abs(q.determinant()) / scale, 1e-9) << "eigenvalue " << s;
    if (std::abs(s) < 2.0 * M_PI * carbody_hz) {
      carbody_hz = std::abs(s) / (2.0 * M_PI);
      carbody_zeta = -s.real() / std::abs(s);
    }
  }
  EXPECT_NEAR(carbody_hz, 0.6235, 0.0005);
  EXPECT_LT(carbody_zeta, 0.001);  // 0.08 %: nearly undamped without a secondary damper
}

// Exact discretization with first-order hold against RK4 of Eq. (19) at 1/200 of the step, with
// the same piecewise-linear inputs: a random-ish track input and a force input.
TEST(RailVehicle, StepMatchesFineRk4OfEquation19) {
  RailVehicleParams p = Seed003RailVehicle();
  const double dt = 1e-3;
  RailVehicleLateral model(p, dt);
  auto y_r = [](double t) { return 0.004 * std::sin(2 * M_PI * 1.7 * t) + 0.001 * std::sin(2 * M_PI * 9.3 * t + 0.4); };
  auto f_in = [](double t) { return 800.0 * std::sin(2 * M_PI * 0.8 * t) + 300.0 * std::cos(2 * M_PI * 13.0 * t); };
  std::array<double, 6> z{};
  const int sub = 200;
  const double h = dt / sub;
  double max_err = 0.0, max_y = 0.0;
  for (int n = 0; n < 3000; ++n) {
    const double t0 = n * dt;
    const double r0 = y_r(t0), r1 = y_r(t0 + dt), f0 = f_in(t0), f1 = f_in(t0 + dt);
    for (int j = 0; j < sub; ++j) {
      auto lin = [&](double a, double b, double s) { return a + (b - a) * s; };
      const double s0 = double(j) / sub, sm = (j + 0.5) / sub, s1 = (j + 1.0) / sub;
      auto add = [](const std::array<double, 6>& x, const std::array<double, 6>& k, double w) {
        std::array<double, 6> r;
        for (int i = 0; i < 6; ++i) r[i] = x[i] + w * k[i];
        return r;
      };
      const auto k1 = Eq19(p, z, lin(r0, r1, s0), lin(f0, f1, s0));
      const auto k2 = Eq19(p, add(z, k1, h / 2), lin(r0, r1, sm), lin(f0, f1, sm));
      const auto k3 = Eq19(p, add(z, k2, h / 2), lin(r0, r1, sm), lin(f0, f1, sm));
      const auto k4 = Eq19(p, add(z, k3, h), lin(r0, r1, s1), lin(f0, f1, s1));
      for (int i = 0; i < 6; ++i) z[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
    model.Step(r0, r1, f0, f1);
    for (int i = 0; i < 3; ++i) {
      max_err = std::max(max_err, std::abs(model.state().y(i) - z[i]));
      max_y = std::max(max_y, std::abs(z[i]));
    }
  }
  EXPECT_GT(max_y, 1e-3);
  EXPECT_LT(max_err / max_y, 1e-8) << "max error " << max_err << " of " << max_y;
  // Accelerations at the end equal Eq. (19)'s at the final state and input.
  std::array<double, 6> zm{};
  for (int i = 0; i < 3; ++i) {
    zm[i] = model.state().y(i);
    zm[3 + i] = model.state().v(i);
  }
  const auto ref = Eq19(p, zm, y_r(3.0), f_in(3.0));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(model.state().a(i), ref[3 + i], 1e-9 * (1 + std::abs(ref[3 + i])));
}

TEST(RailVehicle, StaticTrackOffsetIsRigidBodyEquilibriumAndStepAllocatesNothing) {
  RailVehicleLateral model(Seed003RailVehicle(), 1e-3);
  const Eigen::Vector3d y = Eigen::Vector3d::Constant(0.01);
  EXPECT_LT(model.Accelerations(y, Eigen::Vector3d::Zero(), 0.01, 0.0).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(model.DamperElongation(), 0.0);
  testing::AllocationCounter counter;
  for (int i = 0; i < 100; ++i) model.Step(0.0, 0.0, 10.0, 10.0);
  EXPECT_EQ(counter.count(), 0u);
  // Force on the carbody positive: the carbody moves positive relative to the frame.
  EXPECT_GT(model.DamperElongation(), 0.0);
}

TEST(RailVehicle, BadParametersNameTheField) {
  RailVehicleParams p = Seed003RailVehicle();
  p.frame_mass = -1.0;
  try {
    p.Validate("rail.toml", "vehicle");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle.frame_mass"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rail.toml"), std::string::npos);
  }
  p = Seed003RailVehicle();
  p.speed = 0.0;
  EXPECT_THROW(RailVehicleLateral(p, 1e-3), ConfigError);
}

}  // namespace rail_vehicle_test
}  // namespace rths::structures
