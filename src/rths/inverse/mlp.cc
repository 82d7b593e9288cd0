#include "rths/inverse/mlp.h"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "rths/core/error.h"
#include "rths/core/random.h"

namespace rths::inverse {
namespace {

inline double Sigmoid(double a) noexcept { return 1.0 / (1.0 + std::exp(-a)); }

std::string K(std::string_view prefix, std::string_view key) { return std::string(prefix) + std::string(key); }

void CheckFinite(const Eigen::MatrixXd& m, std::string_view file, const std::string& key) {
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      if (!std::isfinite(m(r, c))) {
        std::string at = m.cols() == 1 ? fmt::format("{}[{}]", key, r) : fmt::format("{}[{}][{}]", key, r, c);
        throw ConfigError::At(file, at, fmt::format("{}", m(r, c)), "must be a finite number");
      }
    }
  }
}

// The network's parameters as one vector, in the order [W1 (row-major), b1, w2, b2].
Eigen::VectorXd Pack(const Mlp& m) {
  Eigen::VectorXd w(m.parameter_count());
  int p = 0;
  for (int h = 0; h < m.hidden; ++h)
    for (int i = 0; i < m.inputs; ++i) w[p++] = m.w1(h, i);
  for (int h = 0; h < m.hidden; ++h) w[p++] = m.b1[h];
  for (int h = 0; h < m.hidden; ++h) w[p++] = m.w2[h];
  w[p] = m.b2;
  return w;
}

void Unpack(const Eigen::VectorXd& w, Mlp* m) {
  int p = 0;
  for (int h = 0; h < m->hidden; ++h)
    for (int i = 0; i < m->inputs; ++i) m->w1(h, i) = w[p++];
  for (int h = 0; h < m->hidden; ++h) m->b1[h] = w[p++];
  for (int h = 0; h < m->hidden; ++h) m->w2[h] = w[p++];
  m->b2 = w[p];
}

}  // namespace

void Mlp::Validate(std::string_view file, std::string_view prefix, int expected_inputs, int expected_hidden) const {
  if (inputs < 1 || inputs > 64) {
    throw ConfigError::At(file, K(prefix, "inputs"), fmt::format("{}", inputs), "must be in [1, 64]");
  }
  if (hidden < 1 || hidden > 4096) {
    throw ConfigError::At(file, K(prefix, "hidden"), fmt::format("{}", hidden), "must be in [1, 4096]");
  }
  if (expected_inputs > 0 && inputs != expected_inputs) {
    throw ConfigError::At(file, K(prefix, "inputs"), fmt::format("{}", inputs), "wrong number of network inputs",
                          fmt::format("{}", expected_inputs));
  }
  if (expected_hidden > 0 && hidden != expected_hidden) {
    throw ConfigError::At(file, K(prefix, "hidden"), fmt::format("{}", hidden),
                          "wrong number of hidden neurons", fmt::format("{}", expected_hidden));
  }
  auto size = [&](std::string_view key, Eigen::Index got_r, Eigen::Index got_c, int r, int c) {
    if (got_r != r || got_c != c) {
      throw ConfigError::At(file, K(prefix, key), fmt::format("{}x{}", got_r, got_c),
                            fmt::format("must be {}x{} for {} inputs and {} hidden neurons", r, c, inputs, hidden));
    }
  };
  size("w1", w1.rows(), w1.cols(), hidden, inputs);
  size("b1", b1.size(), 1, hidden, 1);
  size("w2", w2.size(), 1, hidden, 1);
  size("input_min", input_min.size(), 1, inputs, 1);
  size("input_max", input_max.size(), 1, inputs, 1);
  CheckFinite(w1, file, K(prefix, "w1"));
  CheckFinite(b1, file, K(prefix, "b1"));
  CheckFinite(w2, file, K(prefix, "w2"));
  CheckFinite(input_min, file, K(prefix, "input_min"));
  CheckFinite(input_max, file, K(prefix, "input_max"));
  if (!std::isfinite(b2)) throw ConfigError::At(file, K(prefix, "b2"), fmt::format("{}", b2), "must be a finite number");
  for (int i = 0; i < inputs; ++i) {
    if (!(input_max[i] > input_min[i])) {
      throw ConfigError::At(file, fmt::format("{}input_max[{}]", prefix, i), fmt::format("{}", input_max[i]),
                            fmt::format("must exceed input_min[{}] = {}", i, input_min[i]));
    }
  }
  if (!std::isfinite(output_min) || !std::isfinite(output_max) || !(output_max > output_min)) {
    throw ConfigError::At(file, K(prefix, "output_max"), fmt::format("{}", output_max),
                          fmt::format("must be finite and exceed output_min = {}", output_min));
  }
}

double Mlp::Evaluate(const double* x) const noexcept {
  // Scale the inputs into [-1, 1] on the fly; at most 64 inputs.
  double xs[64];
  for (int i = 0; i < inputs; ++i) xs[i] = -1.0 + 2.0 * (x[i] - input_min[i]) / (input_max[i] - input_min[i]);
  double y = b2;
  for (int h = 0; h < hidden; ++h) {
    double a = b1[h];
    for (int i = 0; i < inputs; ++i) a += w1(h, i) * xs[i];
    y += w2[h] * Sigmoid(a);
  }
  return output_min + (y + 1.0) * 0.5 * (output_max - output_min);
}

double MeanSquaredError(const Mlp& net, const Eigen::MatrixXd& X, const Eigen::VectorXd& y) {
  double s = 0;
  Eigen::VectorXd row(X.cols());
  for (Eigen::Index r = 0; r < X.rows(); ++r) {
    row = X.row(r).transpose();
    const double e = net.Evaluate(row.data()) - y[r];
    s += e * e;
  }
  return X.rows() > 0 ? s / static_cast<double>(X.rows()) : 0.0;
}

Mlp TrainMlpLmBr(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, int hidden, const LmBrOptions& o,
                 LmBrReport* report, const std::function<void(int, double, double)>& progress) {
  const Eigen::Index N = X.rows();
  const int n = static_cast<int>(X.cols());
  if (N < 2 || y.size() != N || n < 1 || n > 64 || hidden < 1) {
    throw ConfigError(fmt::format("TrainMlpLmBr: need at least 2 rows, matching targets, 1..64 inputs and "
                                  "hidden >= 1 (got {} rows, {} targets, {} inputs, {} hidden)",
                                  N, y.size(), n, hidden));
  }
  if (!X.allFinite() || !y.allFinite()) throw ConfigError("TrainMlpLmBr: the training data are not finite");
  Mlp m;
  m.inputs = n;
  m.hidden = hidden;
  m.w1.resize(hidden, n);
  m.b1.resize(hidden);
  m.w2.resize(hidden);
  m.input_min = X.colwise().minCoeff().transpose();
  m.input_max = X.colwise().maxCoeff().transpose();
  for (int i = 0; i < n; ++i) {
    if (!(m.input_max[i] > m.input_min[i])) {
      m.input_min[i] -= 0.5;
      m.input_max[i] += 0.5;
    }
  }
  m.output_min = y.minCoeff();
  m.output_max = y.maxCoeff();
  if (!(m.output_max > m.output_min)) {
    m.output_min -= 0.5;
    m.output_max += 0.5;
  }
  // Scaled data.
  Eigen::MatrixXd Xs(N, n);
  for (int i = 0; i < n; ++i) {
    Xs.col(i) = ((X.col(i).array() - m.input_min[i]) * (2.0 / (m.input_max[i] - m.input_min[i])) - 1.0).matrix();
  }
  const Eigen::VectorXd ts = ((y.array() - m.output_min) * (2.0 / (m.output_max - m.output_min)) - 1.0).matrix();

  // Nguyen–Widrow initialization.
  Xoshiro256StarStar rng(o.seed);
  auto uniform = [&] { return 2.0 * rng.NextUniformOpenClosed() - 1.0; };  // (-1, 1]
  const double bnw = 0.7 * std::pow(static_cast<double>(hidden), 1.0 / n);
  for (int h = 0; h < hidden; ++h) {
    for (int i = 0; i < n; ++i) m.w1(h, i) = uniform();
    const double norm = m.w1.row(h).norm();
    m.w1.row(h) *= bnw / std::max(norm, 1e-12);
    m.b1[h] = bnw * uniform();
    m.w2[h] = 0.5 * uniform();
  }
  m.b2 = 0.0;

  const int P = m.parameter_count();
  Eigen::VectorXd w = Pack(m);
  Eigen::MatrixXd A(N, hidden), S(N, hidden), J(N, P), JtJ(P, P), Mat(P, P);
  Eigen::VectorXd e(N), g(P), dw(P);
  // Errors (scaled) of the network with parameters `w` into e; returns E_D. Fills S, A.
  auto errors = [&](const Eigen::VectorXd& wv, Eigen::VectorXd* ev) {
    Mlp t = m;
    Unpack(wv, &t);
    A = (Xs * t.w1.transpose()).rowwise() + t.b1.transpose();
    S = A.unaryExpr([](double a) { return Sigmoid(a); });
    *ev = ts - ((S * t.w2).array() + t.b2).matrix();
    return ev->squaredNorm();
  };
  double alpha = 0.0, beta = 1.0, mu = o.mu, gamma = P;
  double ed = errors(w, &e), ew = w.squaredNorm();
  LmBrReport rep;
  rep.stop_reason = "epochs";
  int epoch = 0;
  for (; epoch < o.epochs; ++epoch) {
    // Jacobian ∂ŷ/∂w at w (S holds σ(a) at w).
    Mlp t = m;
    Unpack(w, &t);
    for (int h = 0; h < hidden; ++h) {
      const Eigen::ArrayXd d = t.w2[h] * S.col(h).array() * (1.0 - S.col(h).array());
      for (int i = 0; i < n; ++i) J.col(h * n + i) = (d * Xs.col(i).array()).matrix();
      J.col(hidden * n + h) = d.matrix();
      J.col(hidden * (n + 1) + h) = S.col(h);
    }
    J.col(P - 1).setOnes();
    JtJ.setZero();
    JtJ.selfadjointView<Eigen::Lower>().rankUpdate(J.transpose());
    JtJ = JtJ.selfadjointView<Eigen::Lower>();
    g = beta * (J.transpose() * e) - alpha * w;
    if (g.lpNorm<Eigen::Infinity>() < o.min_gradient) {
      rep.stop_reason = "gradient";
      break;
    }
    const double f_old = beta * ed + alpha * ew;
    bool accepted = false;
    while (mu <= o.mu_max) {
      Mat = beta * JtJ;
      Mat.diagonal().array() += alpha + mu;
      dw = Mat.llt().solve(g);
      Eigen::VectorXd w_new = w + dw;
      Eigen::VectorXd e_new(N);
      const double ed_new = errors(w_new, &e_new), ew_new = w_new.squaredNorm();
      if (std::isfinite(ed_new) && beta * ed_new + alpha * ew_new < f_old) {
        w = w_new;
        e = e_new;
        ed = ed_new;
        ew = ew_new;
        mu *= o.mu_dec;
        accepted = true;
        break;
      }
      mu *= o.mu_inc;
    }
    if (!accepted) {
      errors(w, &e);  // restore S for the report
      rep.stop_reason = "mu_max";
      break;
    }
    // Bayesian re-estimation of α, β (Foresee & Hagan 1997), Gauss–Newton Hessian at the step's
    // start. Guards: E_W, E_D > 0 and N - γ >= 1 (fewer samples than effective parameters).
    if (alpha > 0) {
      Mat = beta * JtJ;
      Mat.diagonal().array() += alpha;
      gamma = P - alpha * Mat.llt().solve(Eigen::MatrixXd::Identity(P, P)).trace();
    } else {
      gamma = P;
    }
    gamma = std::clamp(gamma, 0.0, static_cast<double>(P));
    alpha = gamma / (2.0 * std::max(ew, 1e-300));
    beta = std::max(static_cast<double>(N) - gamma, 1.0) / (2.0 * std::max(ed, 1e-300));
    if (progress) {
      const double scale = 0.5 * (m.output_max - m.output_min);
      progress(epoch + 1, ed / N * scale * scale, gamma);
    }
  }
  Unpack(w, &m);
  rep.epochs = epoch;
  rep.sse = ed;
  rep.sum_sq_weights = ew;
  rep.alpha = alpha;
  rep.beta = beta;
  rep.gamma = gamma;
  rep.train_mse = MeanSquaredError(m, X, y);
  if (report) *report = rep;
  return m;
}

}  // namespace rths::inverse
