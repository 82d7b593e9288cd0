#include "rths/inverse/mlp.h"

#include <gtest/gtest.h>

#include <cmath>

#include "rths/core/random.h"
#include "rths/core/testing/limit_malloc.h"

namespace rths::inverse {
namespace mlp_test {

// A smooth function the network does not contain: f(x1, x2) = sin(2 x1) + 0.5 x2² on [-1.5, 1.5]
// x [-1, 1], in physical units offset and scaled (so the min–max scaling is exercised).
double Target(double x1, double x2) { return 100.0 + 40.0 * (std::sin(2 * x1) + 0.5 * x2 * x2); }

void Sample(int n, std::uint64_t seed, double noise, Eigen::MatrixXd* X, Eigen::VectorXd* y) {
  Xoshiro256StarStar u(seed);
  NormalSource g(seed + 7);
  X->resize(n, 2);
  y->resize(n);
  for (int r = 0; r < n; ++r) {
    const double x1 = -1.5 + 3.0 * u.NextUniformOpenClosed(), x2 = -1.0 + 2.0 * u.NextUniformOpenClosed();
    (*X)(r, 0) = x1;
    (*X)(r, 1) = x2;
    (*y)[r] = Target(x1, x2) + noise * g.Next();
  }
}

// LM with Bayesian regularization fits the function from 400 noisy samples (noise σ = 2, i.e. 5 %
// of the range) to an RMSE against the noise-free function, on 1000 fresh points, well below the
// noise: the regularization keeps it from fitting the noise (the test RMSE would approach σ).
TEST(MlpLmBr, FitsASmoothFunctionBelowTheNoiseLevel) {
  Eigen::MatrixXd X, Xt;
  Eigen::VectorXd y, yt;
  Sample(400, 1, 2.0, &X, &y);
  Sample(1000, 99, 0.0, &Xt, &yt);
  LmBrOptions o;
  o.epochs = 150;
  LmBrReport rep;
  Mlp net = TrainMlpLmBr(X, y, 20, o, &rep);
  const double rmse = std::sqrt(MeanSquaredError(net, Xt, yt));
  std::printf("test RMSE %.3f (noise 2.0), train RMSE %.3f, gamma %.1f of %d, %d epochs, stop %s\n", rmse,
              std::sqrt(rep.train_mse), rep.gamma, net.parameter_count(), rep.epochs, rep.stop_reason.c_str());
  EXPECT_LT(rmse, 0.8);
  // The training residual is about the noise (not fitted into it).
  EXPECT_GT(std::sqrt(rep.train_mse), 1.6);
  EXPECT_LT(std::sqrt(rep.train_mse), 2.4);
  // Fewer effective parameters than weights.
  EXPECT_GT(rep.gamma, 5.0);
  EXPECT_LT(rep.gamma, net.parameter_count());
}

// Noise-free: the fit error falls far below 1 % of the range.
TEST(MlpLmBr, FitsNoiseFreeDataClosely) {
  Eigen::MatrixXd X, Xt;
  Eigen::VectorXd y, yt;
  Sample(300, 2, 0.0, &X, &y);
  Sample(1000, 98, 0.0, &Xt, &yt);
  LmBrOptions o;
  o.epochs = 200;
  Mlp net = TrainMlpLmBr(X, y, 15, o);
  const double rmse = std::sqrt(MeanSquaredError(net, Xt, yt));
  std::printf("noise-free test RMSE %.4f (range 60)\n", rmse);
  EXPECT_LT(rmse, 0.3);
  // Evaluate allocates nothing and matches the formula of mlp.h written out.
  const double x[2] = {0.3, -0.2};
  testing::AllocationCounter c;
  const double yv = net.Evaluate(x);
  EXPECT_EQ(c.count(), 0u);
  double acc = net.b2;
  for (int h = 0; h < net.hidden; ++h) {
    double a = net.b1[h];
    for (int i = 0; i < 2; ++i) a += net.w1(h, i) * (-1 + 2 * (x[i] - net.input_min[i]) / (net.input_max[i] - net.input_min[i]));
    acc += net.w2[h] / (1 + std::exp(-a));
  }
  EXPECT_NEAR(yv, net.output_min + (acc + 1) * 0.5 * (net.output_max - net.output_min), 1e-12);
}

}  // namespace mlp_test
}  // namespace rths::inverse
