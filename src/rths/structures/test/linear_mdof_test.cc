#include "rths/structures/linear_mdof.h"

#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include "rths/core/error.h"
#include "rths/core/testing/limit_malloc.h"

namespace rths::structures {
namespace linear_mdof_test {

TEST(LinearMdof, BenchmarkPresetIsSeed002InSI) {
  LinearMdof s(BenchmarkBuilding3Dof());
  // 20.25e-3 kN s^2/mm = 20250 kg per floor: total weight 3 * 20250 * 9.81 = 596 kN (seed 002 text).
  EXPECT_NEAR(s.M().trace() * 9.80665 / 1e3, 595.7, 0.2);
  EXPECT_DOUBLE_EQ(s.K()(1, 1), 11.34e6);
  EXPECT_DOUBLE_EQ(s.C()(0, 0), 7.242e3);
}

TEST(LinearMdof, NaturalFrequenciesMatchHandCalculation) {
  LinearMdof s(BenchmarkBuilding3Dof());
  // Independent check: eigenvalues of M^-1 K via the characteristic polynomial of the
  // tridiagonal matrix K/m (m = 20250 kg), computed with the closed-form trace identities.
  Eigen::Matrix3d km = s.K() / 20250.0;
  double c2 = -km.trace();
  double c1 = 0.5 * (km.trace() * km.trace() - (km * km).trace());
  double c0 = -km.determinant();
  Eigen::VectorXd f = s.NaturalFrequenciesHz();
  for (int i = 0; i < 3; ++i) {
    double lam = std::pow(2 * M_PI * f(i), 2);
    double residual = lam * lam * lam + c2 * lam * lam + c1 * lam + c0;
    EXPECT_NEAR(residual / std::abs(c0), 0.0, 1e-9) << "mode " << i;
  }
  EXPECT_LT(f(0), f(1));
  EXPECT_LT(f(1), f(2));
}

TEST(LinearMdof, StateSpaceMatchesSecondOrderForm) {
  LinearMdof s(BenchmarkBuilding3Dof());
  Eigen::VectorXd x(3), v(3);
  x << 0.01, -0.02, 0.03;
  v << 0.1, 0.2, -0.3;
  double f = 12e3, ag = 2.0;
  Eigen::VectorXd z(6);
  z << x, v;
  Eigen::Vector2d u(ag, f);
  Eigen::VectorXd zdot = s.A() * z + s.B() * u;
  // Second-order form solved directly.
  Eigen::VectorXd p(3);
  s.Load(f, ag, p);
  Eigen::VectorXd acc = s.M().ldlt().solve(p - s.C() * v - s.K() * x);
  EXPECT_LT((zdot.tail(3) - acc).norm(), 1e-9 * acc.norm());
  // Absolute acceleration = relative + ground.
  Eigen::VectorXd aabs(3);
  s.AbsoluteAcceleration(x, v, f, aabs);
  EXPECT_LT((aabs - (acc + s.L() * ag)).norm(), 1e-9 * aabs.norm());
  // Measurement equation (seed 002 Eq. 12–15).
  Eigen::VectorXd y = s.Cmeas() * z + s.Dmeas() * u;
  EXPECT_LT((y.head(3) - aabs).norm(), 1e-9 * aabs.norm());
  EXPECT_DOUBLE_EQ(y(3), x(0));
  EXPECT_DOUBLE_EQ(y(4), f);
  EXPECT_DOUBLE_EQ(s.InterfaceDisplacement(x), x(0));
}

TEST(LinearMdof, ZeroInputEnergyDecaysAtTheDissipationRate) {
  // Energy balance: dE/dt = −vᵀ C v for the free structure (E = ½vᵀMv + ½xᵀKx).
  LinearMdof s(BenchmarkBuilding3Dof());
  Eigen::VectorXd z0(6);
  z0 << 0.01, 0.02, 0.03, 0, 0, 0;
  const double h = 1e-3;
  Eigen::MatrixXd Ad = (s.A() * h).exp();
  Eigen::VectorXd z = z0;
  double dissipated = 0;
  auto energy = [&](const Eigen::VectorXd& zz) {
    return 0.5 * zz.tail(3).dot(s.M() * zz.tail(3)) + 0.5 * zz.head(3).dot(s.K() * zz.head(3));
  };
  for (int k = 0; k < 2000; ++k) {
    Eigen::VectorXd zn = Ad * z;
    // trapezoid on the dissipation power
    dissipated += 0.5 * h * (z.tail(3).dot(s.C() * z.tail(3)) + zn.tail(3).dot(s.C() * zn.tail(3)));
    z = zn;
  }
  EXPECT_NEAR(energy(z0) - energy(z), dissipated, 1e-4 * energy(z0));
}

TEST(LinearMdof, LoadAndAccelerationAllocateNothing) {
  LinearMdof s(BenchmarkBuilding3Dof());
  Eigen::VectorXd x = Eigen::VectorXd::Ones(3), v = Eigen::VectorXd::Ones(3), out(3), p(3);
  testing::AllocationCounter c;
  s.Load(1.0, 2.0, p);
  s.AbsoluteAcceleration(x, v, 1.0, out);
  EXPECT_EQ(c.count(), 0u);
}

TEST(LinearMdof, ValidationNamesTheBadMatrix) {
  auto p = BenchmarkBuilding3Dof();
  p.K(0, 1) = 1.0;  // not symmetric
  try {
    LinearMdof s(p);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'K'"), std::string::npos) << e.what();
  }
  auto q = BenchmarkBuilding3Dof();
  q.G.resize(2);
  EXPECT_THROW(LinearMdof{q}, ConfigError);
}

}  // namespace linear_mdof_test
}  // namespace rths::structures
