// Helpers for the inverse-model tests.
#pragma once

#include "rths/core/random.h"
#include "rths/inverse/mlp.h"
#include "rths/inverse/tf_bpnn.h"

namespace rths::inverse::test {

// A network with `inputs`/`hidden` and seeded random weights (ranges [-1, 1] for every input).
inline Mlp RandomMlp(int inputs, int hidden, std::uint64_t seed, double out_min = 0, double out_max = 1) {
  Xoshiro256StarStar r(seed);
  auto u = [&] { return 2 * r.NextUniformOpenClosed() - 1; };
  Mlp m;
  m.inputs = inputs;
  m.hidden = hidden;
  m.w1.resize(hidden, inputs);
  m.b1.resize(hidden);
  m.w2.resize(hidden);
  for (int h = 0; h < hidden; ++h) {
    for (int i = 0; i < inputs; ++i) m.w1(h, i) = u();
    m.b1[h] = u();
    m.w2[h] = u() / hidden;
  }
  m.b2 = u() * 0.1;
  m.input_min = Eigen::VectorXd::Constant(inputs, -1.0);
  m.input_max = Eigen::VectorXd::Constant(inputs, 1.0);
  m.output_min = out_min;
  m.output_max = out_max;
  return m;
}

// A network whose output is the constant `value` (w2 = 0), output range [lo, hi].
inline Mlp ConstantMlp(int inputs, double value, double lo, double hi) {
  Mlp m = RandomMlp(inputs, 2, 1, lo, hi);
  m.w2.setZero();
  m.b2 = 2 * (value - lo) / (hi - lo) - 1;
  return m;
}

inline TfBpnnModel RandomTfBpnn(std::uint64_t seed) {
  TfBpnnModel m;
  m.primary = RandomMlp(3, 6, seed, 0, 1);
  m.f_max = RandomMlp(2, 5, seed + 1, 0, 1500);
  m.f_min = RandomMlp(2, 4, seed + 2, 0, 300);
  m.description = "random test model";
  m.metrics.train_rows = 16;
  m.metrics.test_rows = 4;
  m.metrics.primary_test_mse_A2 = 0.125;
  return m;
}

}  // namespace rths::inverse::test
