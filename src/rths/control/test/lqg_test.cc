// LQG design and the discrete observer: model matrices against an independent construction,
// the ZOH step against a fine RK4 integration of the continuous observer, and state
// estimation on noise-free simulated building data.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "rths/control/lqg.h"
#include "rths/core/error.h"
#include "test_support.h"

namespace rths::control {
namespace lqg_test {

constexpr double kDt = 1e-3;

TEST(LqgDesign, ModelMatricesMatchSeed002Equations) {
  const LqgDesign d = DesignLqg(LqgSpec{});
  const test::Plant p = test::MakePlant(kDt);
  EXPECT_LT((d.a - p.a).norm(), 1e-9 * p.a.norm());
  EXPECT_LT((d.b - p.b).norm(), 1e-12 * p.b.norm());
  EXPECT_LT((d.c_meas - p.c).norm(), 1e-9 * p.c.norm());
  EXPECT_LT((d.d_meas - p.d).norm(), 1e-12 * p.d.norm());
  // Undamped first mode of the benchmark building: sqrt(λ_min(M⁻¹K)) ≈ 6.87 rad/s.
  Eigen::EigenSolver<Eigen::MatrixXd> es(d.a);
  double wmin = 1e9;
  for (auto l : es.eigenvalues()) wmin = std::min(wmin, std::abs(l));
  EXPECT_NEAR(wmin, 6.872, 0.01);
}

// dẑ/dt = A_o ẑ + B_o u with u constant, integrated by RK4 with h = dt/200.
Eigen::VectorXd Rk4(const LqgDesign& d, Eigen::VectorXd z, const Eigen::VectorXd& u) {
  const int n = 200;
  const double h = d.dt / n;
  auto f = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    return d.observer_a * x + d.observer_b * u;
  };
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd k1 = f(z), k2 = f(z + 0.5 * h * k1), k3 = f(z + 0.5 * h * k2),
                          k4 = f(z + h * k3);
    z += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return z;
}

TEST(LqgDesign, ZohStepMatchesFineRk4OfContinuousObserver) {
  const auto d = std::make_shared<const LqgDesign>(DesignLqg(LqgSpec{}));
  LqgEstimator est(d);
  // y = [a1 a2 a3 (m/s²), x1 (m), F (N)]; observer input [y_meas; f] with f = s F in both slots.
  const std::vector<double> y = {1.3, -0.7, 2.1, 0.012, 80e3};
  Eigen::VectorXd u(6);
  const double f = d->force_scale * y[4];
  u << y[0], y[1], y[2], y[3], f, f;
  Eigen::VectorXd z = Eigen::VectorXd::Zero(6);
  for (int k = 0; k < 5; ++k) {
    z = Rk4(*d, z, u);
    est.Advance(y);
  }
  EXPECT_LT((est.state() - z).norm(), 1e-10 * z.norm()) << est.state().transpose() << "\n"
                                                        << z.transpose();
}

// The five measurements of the building at state z with inputs (ag, f), from the test plant.
std::vector<double> Measure(const test::Plant& p, const Eigen::VectorXd& z, double ag, double f,
                            double force_scale) {
  Eigen::Vector2d u(ag, f);
  const Eigen::VectorXd y = p.c * z + p.d * u;
  return {y(0), y(1), y(2), y(3), f / force_scale};
}

struct FreeVibration {
  double e0, e_end, z_end;
};

// Known damper force, no ground motion: the only unknown is the initial state, so the error
// obeys e' = (A − L C) e and dies out at the observer's slowest decay rate (4.4 1/s), down to
// the floor left by holding each sampled measurement over a step, which is O(dt).
FreeVibration RunFreeVibration(double dt) {
  LqgSpec spec;
  spec.dt = dt;
  const auto d = std::make_shared<const LqgDesign>(DesignLqg(spec));
  const test::Plant p = test::MakePlant(dt);
  LqgEstimator est(d);
  Eigen::VectorXd z(6);
  z << 0.05, 0.08, 0.10, 0.0, -0.1, 0.2;  // m, m/s
  FreeVibration r{};
  r.e0 = z.norm();
  const auto steps = static_cast<int>(std::lround(4.0 / dt));
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    const double f = 30e3 * std::sin(2 * M_PI * 1.5 * t);  // structure-scale force, N
    const auto y = Measure(p, z, 0.0, f, d->force_scale);
    est.Advance(y);
    z = p.phi * z + p.gamma * Eigen::Vector2d(0.0, f);
  }
  r.e_end = (z - est.state()).norm();
  r.z_end = z.norm();
  return r;
}

TEST(LqgEstimator, ConvergesToTrueStatesOnNoiseFreeFreeVibration) {
  const FreeVibration a = RunFreeVibration(1e-3), b = RunFreeVibration(0.5e-3);
  std::printf("free vibration: |e0| = %.3e; |e(4 s)|/|z(4 s)| = %.3e (dt 1 ms), %.3e (0.5 ms)\n",
              a.e0, a.e_end / a.z_end, b.e_end / b.z_end);
  // Converged: the estimate is within 1 % of the true state after 4 s (the initial error was
  // the whole state).
  EXPECT_LT(a.e_end, 1e-2 * a.z_end);
  // What is left is the first-order hold error: halving dt halves it.
  const double order = std::log2((a.e_end / a.z_end) / (b.e_end / b.z_end));
  std::printf("observed order of the residual estimation error in dt: %.3f\n", order);
  EXPECT_NEAR(order, 1.0, 0.1);
}

TEST(LqgEstimator, TracksElCentroResponseWithUnknownGroundMotion) {
  // The filter treats x''_g as process noise; it still has to follow the uncontrolled response
  // closely (the accelerometers see the building's motion directly). Measured: RMS error 0.6–0.8 %
  // of RMS on displacements, 3–5 % on velocities.
  const auto d = std::make_shared<const LqgDesign>(DesignLqg(LqgSpec{}));
  const test::Plant p = test::MakePlant(kDt);
  const std::vector<double> ag = test::LoadElCentro(kDt, 20.0);
  ASSERT_FALSE(ag.empty());
  LqgEstimator est(d);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(6);
  Eigen::VectorXd err2 = Eigen::VectorXd::Zero(6), sig2 = Eigen::VectorXd::Zero(6);
  double peak_x1 = 0.0;
  for (std::size_t k = 0; k < ag.size(); ++k) {
    const auto y = Measure(p, z, ag[k], 0.0, d->force_scale);
    est.Advance(y);
    z = p.phi * z + p.gamma * Eigen::Vector2d(ag[k], 0.0);
    err2 += (z - est.state()).cwiseAbs2();
    sig2 += z.cwiseAbs2();
    peak_x1 = std::max(peak_x1, std::abs(z(0)));
  }
  const Eigen::VectorXd rel = (err2.array() / sig2.array()).sqrt();
  std::printf("El Centro uncontrolled: peak x1 %.1f mm; RMS estimation error / RMS state: %s\n",
              1e3 * peak_x1,
              [&] {
                std::string s;
                for (int i = 0; i < 6; ++i) s += std::to_string(rel(i)) + " ";
                return s;
              }()
                  .c_str());
  EXPECT_NEAR(peak_x1, 0.1385, 0.003);  // seed 002 Table 1, uncontrolled: 138.5 mm
  for (int i = 0; i < 6; ++i) EXPECT_LT(rel(i), i < 3 ? 0.02 : 0.08) << "state " << i;
}

TEST(LqgDesign, RejectsBadInputsNamingTheKey) {
  auto expect_key = [](LqgSpec s, const char* key) {
    try {
      DesignLqg(s);
      ADD_FAILURE() << "expected ConfigError for " << key;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  LqgSpec s;
  s.dt = 0.0;
  expect_key(s, "dt");
  s = LqgSpec{};
  s.force_weight = -1.0;
  expect_key(s, "force_weight");
  s = LqgSpec{};
  s.noise_ratio = 0.0;
  expect_key(s, "noise_ratio");
  s = LqgSpec{};
  s.regulated_floor = 3;
  expect_key(s, "regulated_floor");
  s = LqgSpec{};
  s.building.force_scale = 0.0;
  expect_key(s, "force_scale");
  s = LqgSpec{};
  s.building.g = Eigen::VectorXd::Zero(2);
  expect_key(s, "building");
}

}  // namespace lqg_test
}  // namespace rths::control
