// rths inverse: a one-hidden-layer sigmoid network (the BPNN of seed 003 Table 4) and its
// Levenberg–Marquardt training with Bayesian regularization.
//
// Network (inputs x ∈ R^n, H hidden neurons, one linear output), with the min–max scaling to
// [-1, 1] of inputs and output that MATLAB's feedforwardnet applies (mapminmax):
//   x̂_i = -1 + 2 (x_i - xmin_i)/(xmax_i - xmin_i)
//   a_h = Σ_i W1_hi x̂_i + b1_h,   σ(a) = 1/(1 + e^-a)      (seed 003 Table 4: "Sigmoid")
//   ŷ   = Σ_h w2_h σ(a_h) + b2,    y = ymin + (ŷ + 1)(ymax - ymin)/2
// Evaluate() allocates nothing (plain loops over preallocated storage) and never throws.
//
// Training: Bayesian regularization (MacKay 1992, "Bayesian interpolation", Neural Comput. 4(3);
// Foresee & Hagan 1997, "Gauss–Newton approximation to Bayesian learning", ICNN; the algorithm of
// MATLAB's trainbr that seed 003 Table 4 names). With the errors e = t̂ - ŷ over the N training
// samples (scaled), E_D = Σ e², the weights w (all P parameters) and E_W = Σ w², minimize
//   F(w) = β E_D + α E_W
// by Levenberg–Marquardt steps with the Gauss–Newton Hessian, J = ∂ŷ/∂w (N × P):
//   (β JᵀJ + (α + μ) I) Δw = β Jᵀ e - α w,
// μ ← μ·μ_dec after a step that lowers F, μ ← μ·μ_inc and retry otherwise (stop at μ > μ_max).
// After every accepted step the hyperparameters are re-estimated (Foresee & Hagan Eq. 10–12):
//   γ = P - α tr[(β JᵀJ + α I)^-1]      (effective number of parameters, 0 ≤ γ ≤ P)
//   α = γ / (2 E_W),   β = (N - γ) / (2 E_D)
// starting from α = 0, β = 1. Initial weights: Nguyen–Widrow (uniform, row norms 0.7 H^(1/n)),
// from a seeded xoshiro256** (deterministic on every platform).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace rths::inverse {

struct Mlp {
  int inputs = 0;
  int hidden = 0;
  Eigen::MatrixXd w1;  // hidden × inputs
  Eigen::VectorXd b1;  // hidden
  Eigen::VectorXd w2;  // hidden
  double b2 = 0.0;
  Eigen::VectorXd input_min, input_max;  // inputs (physical units), max > min
  double output_min = -1.0, output_max = 1.0;  // max > min

  // Throws rths::ConfigError naming `file` and the key (prefix + "w1", ...) when sizes disagree
  // with inputs/hidden or a value is not finite. `expected_inputs`/`expected_hidden` > 0 also
  // pin the layer sizes (a model file for the wrong network is rejected).
  void Validate(std::string_view file, std::string_view prefix, int expected_inputs = 0,
                int expected_hidden = 0) const;

  // y(x) for x of length `inputs` (physical units). No allocation.
  double Evaluate(const double* x) const noexcept;

  int parameter_count() const { return hidden * (inputs + 2) + 1; }
};

struct LmBrOptions {
  int epochs = 200;          // seed 003 Table 4
  double mu = 0.005;         // initial μ (trainbr default)
  double mu_dec = 0.1;
  double mu_inc = 10.0;
  double mu_max = 1e10;
  double min_gradient = 1e-7;  // stop when ‖gradient of F/2‖∞ falls below (scaled units)
  std::uint64_t seed = 1;
};

struct LmBrReport {
  int epochs = 0;             // accepted LM steps
  double sse = 0;             // E_D on the scaled training outputs
  double sum_sq_weights = 0;  // E_W
  double alpha = 0, beta = 1, gamma = 0;  // final hyperparameters, effective parameters
  double train_mse = 0;       // mean squared error on the training set, physical output units²
  std::string stop_reason;    // "epochs", "mu_max", "gradient"
};

// Trains a network with `hidden` neurons on rows of X (N × n) → y (N). The scaling ranges are
// the training data's min and max (a constant column gets a unit range). `progress`, when set,
// is called after every epoch with (epoch, train MSE in physical units², γ).
Mlp TrainMlpLmBr(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, int hidden, const LmBrOptions& options,
                 LmBrReport* report = nullptr,
                 const std::function<void(int, double, double)>& progress = {});

// Mean squared error of the network on rows of X against y (physical units²).
double MeanSquaredError(const Mlp& net, const Eigen::MatrixXd& X, const Eigen::VectorXd& y);

}  // namespace rths::inverse
