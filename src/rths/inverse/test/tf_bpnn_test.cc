#include "rths/inverse/tf_bpnn.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include <unistd.h>

#include "rths/core/error.h"
#include "rths/core/testing/limit_malloc.h"
#include "rths/inverse/lookup_table.h"
#include "rths/inverse/model_file.h"
#include "rths/inverse/test/test_util.h"
#include "rths/scenario/build.h"
#include "rths/scenario/scenario.h"

namespace rths::inverse {
namespace tf_bpnn_test {

constexpr double kPi = std::numbers::pi;

// The discrete H of Eq. (16) is exact for a held input: the unit-step response at the sample times
// equals the continuous 1 - e^(-(t - 0.005)/0.00956) for t >= 5 ms and 0 before, for an integer
// (1 ms) and a fractional (1/1024 s: 5.12 samples) delay.
TEST(LagDelayFilter, StepResponseIsTheExactContinuousOne) {
  for (double dt : {1e-3, 1.0 / 1024}) {
    LagDelayFilter h(0.00956, 0.005, dt);
    for (int k = 0; k < 100; ++k) {
      const double y = h.Step(1.0);  // u_k = 1 from t = 0 on
      const double t = k * dt;
      const double exact = t < 0.005 ? 0.0 : 1.0 - std::exp(-(t - 0.005) / 0.00956);
      ASSERT_NEAR(y, exact, 1e-13) << "dt " << dt << " k " << k;
    }
  }
  // Linearity and unit gain: a held 0.4 A settles at 0.4 A.
  LagDelayFilter h(0.00956, 0.005, 1e-3);
  double y = 0;
  for (int k = 0; k < 300; ++k) y = h.Step(0.4);
  EXPECT_NEAR(y, 0.4, 1e-12);
  h.Reset();
  EXPECT_EQ(h.Step(1.0), 0.0);
}

// Eq. (18) with networks of known constant output: F_max = 800 N, F_min = 100 N, i_nn = 0.37 A.
TEST(TfBpnnInverse, SelectionLogicOfEquation18) {
  TfBpnnModel m;
  m.primary = test::ConstantMlp(3, 0.37, 0, 1);
  m.f_max = test::ConstantMlp(2, 800, 0, 1000);
  m.f_min = test::ConstantMlp(2, 100, 0, 1000);
  TfBpnnInverse inv(m, 1e-3);
  using B = TfBpnnInverse::Branch;
  struct Case {
    double fd, fm, expect;
    B branch;
  };
  const Case cases[] = {
      {500, 200, 0.37, B::kNetwork},      {-500, -200, 0.37, B::kNetwork},   {500, -200, 0.0, B::kOppositeSign},
      {-500, 200, 0.0, B::kOppositeSign}, {900, 200, 1.0, B::kAboveRange},   {-900, -10, 1.0, B::kAboveRange},
      {50, 200, 0.0, B::kBelowRange},     {0.0, 200, 0.0, B::kOppositeSign}, {500, 0.0, 0.0, B::kOppositeSign},
  };
  for (const auto& c : cases) {
    testing::AllocationCounter counter;
    const double i = inv.Current(c.fd, 0.3, c.fm, 0.0);
    EXPECT_EQ(counter.count(), 0u);
    EXPECT_NEAR(i, c.expect, 1e-12) << c.fd << " " << c.fm;
    EXPECT_EQ(inv.branch(), c.branch) << c.fd << " " << c.fm;
  }
  EXPECT_NEAR(inv.predicted_f_max(), 800, 1e-9);
  EXPECT_EQ(inv.Current(std::nan(""), 0.3, 200, 0), 0.0);
  EXPECT_EQ(inv.branch(), B::kInvalidInput);
  // A network output outside [I_min, I_max] is clamped.
  m.primary = test::ConstantMlp(3, 1.7, 0, 2);
  TfBpnnInverse inv2(m, 1e-3);
  EXPECT_EQ(inv2.Current(500, 0.3, 200, 0), 1.0);
}

// Secondary networks with the stroke rate as third input (secondary_velocity): Current() feeds
// them (i_H, F_m, v) — a network that is F_max = 1000 N for v > 0 and 0 N for v < 0 (a steep
// sigmoid in v) switches the branch with the sign of v alone — rejects a non-finite v, and the
// model file keeps the three inputs.
TEST(TfBpnnInverse, SecondaryNetworksWithTheStrokeRate) {
  TfBpnnModel m;
  m.primary = test::ConstantMlp(3, 0.37, 0, 1);
  m.f_min = test::ConstantMlp(3, 10, 0, 1000);
  Mlp step;
  step.inputs = 3;
  step.hidden = 1;
  step.w1 = Eigen::MatrixXd::Zero(1, 3);
  step.w1(0, 2) = 1e4;  // on the scaled v in [-1, 1]
  step.b1 = Eigen::VectorXd::Zero(1);
  step.w2 = Eigen::VectorXd::Constant(1, 2.0);
  step.b2 = -1.0;  // scaled output -1 (v < 0) .. +1 (v > 0)
  step.input_min = Eigen::Vector3d(0, -2000, -0.1);
  step.input_max = Eigen::Vector3d(1, 2000, 0.1);
  step.output_min = 0;
  step.output_max = 1000;
  m.f_max = step;
  TfBpnnInverse inv(m, 1e-3);
  using B = TfBpnnInverse::Branch;
  EXPECT_NEAR(inv.Current(500, 0.3, 200, 0.05), 0.37, 1e-12);
  EXPECT_EQ(inv.branch(), B::kNetwork);
  EXPECT_NEAR(inv.predicted_f_max(), 1000, 1e-6);
  EXPECT_EQ(inv.Current(500, 0.3, 200, -0.05), 1.0);  // |F_d| above max(|F_max| = 0, |F_min| = 10)
  EXPECT_EQ(inv.branch(), B::kAboveRange);
  EXPECT_EQ(inv.Current(500, 0.3, 200, std::nan("")), 0.0);
  EXPECT_EQ(inv.branch(), B::kInvalidInput);
  const auto path =
      (std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_rths_tf_bpnn_v.json")).string();
  SaveTfBpnnModel(path, m);
  auto back = LoadTfBpnnModel(path);
  std::filesystem::remove(path);
  ASSERT_EQ(back.f_max.inputs, 3);
  ASSERT_EQ(back.f_min.inputs, 3);
  const double x[3] = {0.4, 300, 0.02};
  EXPECT_EQ(back.f_max.Evaluate(x), m.f_max.Evaluate(x));
  // The two secondary networks must agree on their inputs.
  m.f_min = test::ConstantMlp(2, 10, 0, 1000);
  EXPECT_THROW(TfBpnnInverse(m, 1e-3), ConfigError);
}

// --- the specimen and the committed models --------------------------------------------------------

std::string Src(const std::string& rel) { return std::string(RTHS_SOURCE_DIR) + "/" + rel; }

std::unique_ptr<dampers::Damper> Specimen(int* substeps) {
  auto s = scenario::LoadScenario(Src("data/inverse/specimen_seed003_tanh.toml"));
  std::string model;
  scenario::TableReader r(&s.root, s.path, "");
  return scenario::BuildDamper(s, r.Sub("damper"), &model, substeps);
}

struct Tracking {
  double rmse = 0, rms_desired = 0, rmse_passive_best = 1e300;
};

// Closed loop on a motion the models were not built from: x = X sin(2π f t) with X = 6 mm and
// f = 1.5 Hz (training: 1 Hz triangles), desired force of a linear damper F_d = c v, c = 12 kN s/m
// (peak 680 N). Per 1 ms step: F_m, i_m from the damper, I = inverse(F_d, i_m, F_m, v), advance.
// RMSE of F - F_d after the first second.
Tracking TrackSine(InverseModel& inv, dampers::Damper& d, int substeps) {
  const double dt = 1e-3, X = 0.006, w = 2 * kPi * 1.5, c = 12000;
  d.Reset();
  inv.Reset();
  Tracking out;
  double se = 0, sd = 0;
  long n = 0;
  Motion m0{0, X * w, 0};
  for (int k = 0; k < 4000; ++k) {
    const double t1 = (k + 1) * dt;
    const double fd = c * m0.v;
    const double i = inv.Current(fd, d.current(), d.force(), m0.v);
    Motion m1{X * std::sin(w * t1), X * w * std::cos(w * t1), 0};
    for (int q = 1; q <= substeps; ++q) d.Advance(dt / substeps, Lerp(m0, m1, (q - 1.0) / substeps), Lerp(m0, m1, double(q) / substeps), i);
    m0 = m1;
    if (k >= 1000) {
      const double e = d.force() - c * m1.v;  // the force reached vs the desired force at that time
      se += e * e;
      sd += c * m1.v * c * m1.v;
      ++n;
    }
  }
  out.rmse = std::sqrt(se / n);
  out.rms_desired = std::sqrt(sd / n);
  return out;
}

TEST(TfBpnnInverse, CommittedModelsTrackADesiredForceOnUnseenMotion) {
  int substeps = 1;
  auto d = Specimen(&substeps);
  auto tf = LoadInverseModel(Src("data/inverse/tf_bpnn.json"), 1e-3);
  auto lu = LoadInverseModel(Src("data/inverse/lookup_table.json"), 1e-3);
  ASSERT_EQ(tf->name(), "tf_bpnn");
  ASSERT_EQ(lu->name(), "lookup");
  const Tracking a = TrackSine(*tf, *d, substeps);
  const Tracking b = TrackSine(*lu, *d, substeps);
  // Baseline: the best constant current (what a passive setting could do), on a 0.05 A grid.
  double best = 1e300;
  for (int j = 0; j <= 20; ++j) {
    struct Constant final : InverseModel {
      double i;
      std::string_view name() const override { return "constant"; }
      void Reset() noexcept override {}
      double Current(double, double, double, double) noexcept override { return i; }
      double i_min() const noexcept override { return 0; }
      double i_max() const noexcept override { return 1; }
    } k;
    k.i = 0.05 * j;
    best = std::min(best, TrackSine(k, *d, substeps).rmse);
  }
  std::printf("RMSE: TF-BPNN %.1f N, look-up %.1f N, best constant current %.1f N (RMS desired %.1f N)\n", a.rmse,
              b.rmse, best, a.rms_desired);
  EXPECT_LT(a.rmse, 0.5 * best);
  EXPECT_LT(b.rmse, 0.5 * best);
  EXPECT_LT(a.rmse, 0.15 * a.rms_desired);
  EXPECT_LT(b.rmse, 0.15 * b.rms_desired);
}

// The dataset obeys the physics of an MR damper the generator does not encode: at one state the
// force with the noise current lies between the forces with the current held at 0 and at 1 A.
// And the trainer with the seed's network sizes runs on a small budget and improves on the mean.
TEST(TfBpnnTraining, SmallBudgetDatasetAndTraining) {
  int substeps = 1;
  auto d = Specimen(&substeps);
  TfBpnnDatasetSpec spec;
  spec.rows = 600;
  spec.amplitudes_mm = {2, 10, 30};
  spec.substeps = substeps;
  auto data = GenerateTfBpnnDataset(*d, spec);
  ASSERT_EQ(data.primary_x.rows(), 600);
  int outside = 0;
  for (int r = 0; r < 600; ++r) {
    const double f = std::abs(data.range_x(r, 1)), hi = std::abs(data.f_max_y[r]), lo = std::abs(data.f_min_y[r]);
    if (f > hi * 1.01 + 1 || f < lo * 0.99 - 1) {
      ++outside;
      std::printf("row %d: F %.1f, F(0 A) %.1f, F(1 A) %.1f, i_H %.3f\n", r, data.range_x(r, 1), data.f_min_y[r], data.f_max_y[r], data.range_x(r, 0));
    }
  }
  EXPECT_LE(outside, 3) << "rows with the force outside [F(0 A), F(1 A)]";
  TfBpnnTrainingOptions o;
  o.lm.epochs = 15;
  auto m = TrainTfBpnn(data, spec, o);
  EXPECT_EQ(m.primary.hidden, 60);
  EXPECT_EQ(m.f_max.hidden, 120);
  EXPECT_EQ(m.metrics.train_rows, 480);
  const Eigen::VectorXd ty = data.primary_y.tail(120);
  const double variance = (ty.array() - ty.mean()).square().mean();
  std::printf("primary test MSE %.4g A^2 vs target variance %.4g A^2; F_max test MSE %.4g N^2\n",
              m.metrics.primary_test_mse_A2, variance, m.metrics.f_max_test_mse_N2);
  EXPECT_LT(m.metrics.primary_test_mse_A2, 0.5 * variance);
  // Written and read back: the same network outputs.
  const auto path = (std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_rths_tf_bpnn_small.json")).string();
  SaveTfBpnnModel(path, m);
  auto back = LoadTfBpnnModel(path);
  const double x[3] = {300, 0.4, 250};
  EXPECT_EQ(back.primary.Evaluate(x), m.primary.Evaluate(x));
}

// A damper with no dynamics: F = (c0 + c1 |command|) v, current() = the command it was given.
class ProportionalDamper final : public dampers::Damper {
 public:
  static constexpr double kC0 = 2000, kC1 = 8000;  // N s/m, N s/(m A)
  std::string_view name() const override { return "proportional"; }
  void Reset() override { f_ = i_ = 0; }
  void Advance(double, const Motion&, const Motion& m1, double command) noexcept override {
    i_ = command;
    f_ = (kC0 + kC1 * std::abs(command)) * m1.v;
  }
  double force() const noexcept override { return f_; }
  double current() const noexcept override { return i_; }
  bool healthy() const noexcept override { return true; }

 private:
  double f_ = 0, i_ = 0;
};

// The dataset options against their definitions, on a damper whose force is a known function of
// the velocity and the current it is driven by:
// - force_follows_h: the damper is driven by H(s) of the measured current, so every row's force
//   is (c0 + c1 i_H) v with i_H the row's filtered current (to rounding); without it the force
//   follows the measured current itself and differs from (c0 + c1 i_H) v.
// - min_amplitude_mm: every row's speed is one of 4 A f of the requested amplitudes (1 Hz), and
//   its stroke since the reversal is at most 2 × max(A, min amplitude).
// - skip_after_reversal_mm: no row lies within that stroke of its reversal.
// - secondary_velocity: the secondary networks' third input is the row's velocity.
TEST(TfBpnnDataset, ForceFollowsHMinimumAmplitudeAndStrokeSkip) {
  ProportionalDamper d;
  TfBpnnDatasetSpec spec;
  spec.rows = 400;
  spec.amplitudes_mm = {1, 5, 20};
  spec.min_amplitude_mm = 10;
  spec.skip_after_reversal_mm = 2;
  spec.force_follows_h = true;
  spec.secondary_velocity = true;
  auto data = GenerateTfBpnnDataset(d, spec);
  ASSERT_EQ(data.diagnostics.rows(), 400);
  ASSERT_EQ(data.range_x.cols(), 3);
  for (Eigen::Index r = 0; r < 400; ++r) ASSERT_EQ(data.range_x(r, 2), data.diagnostics(r, 2)) << "row " << r;
  ASSERT_FALSE(data.command_as_measured_current);
  double worst_model = 0, worst_i = 0;
  int per_speed[3] = {0, 0, 0};
  for (Eigen::Index r = 0; r < 400; ++r) {
    const double ih = data.range_x(r, 0), f = data.range_x(r, 1), v = data.diagnostics(r, 2);
    worst_model = std::max(worst_model, std::abs(f - (ProportionalDamper::kC0 + ProportionalDamper::kC1 * ih) * v));
    worst_i = std::max(worst_i, std::abs(ih - data.diagnostics(r, 5)));
    int which = -1;
    for (int a = 0; a < 3; ++a) {
      if (std::abs(std::abs(v) - 4e-3 * spec.amplitudes_mm[a]) < 1e-9) which = a;
    }
    ASSERT_GE(which, 0) << "row " << r << ": speed " << v << " is not 4 A f of a requested amplitude";
    ++per_speed[which];
    const double stroke = std::abs(data.diagnostics(r, 4));
    EXPECT_GE(stroke, 2e-3 - 1e-9) << "row " << r;
    EXPECT_LE(stroke, 2e-3 * std::max(spec.amplitudes_mm[which], spec.min_amplitude_mm) + 1e-9) << "row " << r;
  }
  EXPECT_LT(worst_model, 1e-9);
  EXPECT_GT(worst_i, 0.05);  // i_H is not the measured current: H is at work
  // Each amplitude weighs the same (binomial, n = 400, p = 1/3: σ ≈ 9.4).
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(per_speed[a], 400.0 / 3, 40) << "amplitude " << spec.amplitudes_mm[a];
  // Without force_follows_h the force follows the measured current, not i_H.
  spec.force_follows_h = false;
  auto plain = GenerateTfBpnnDataset(d, spec);
  double worst_plain = 0;
  for (Eigen::Index r = 0; r < 400; ++r) {
    const double ih = plain.range_x(r, 0), f = plain.range_x(r, 1), v = plain.diagnostics(r, 2);
    worst_plain = std::max(worst_plain, std::abs(f - (ProportionalDamper::kC0 + ProportionalDamper::kC1 * ih) * v));
    EXPECT_NEAR(f, (ProportionalDamper::kC0 + ProportionalDamper::kC1 * plain.diagnostics(r, 5)) * v, 1e-9);
  }
  EXPECT_GT(worst_plain, 1.0);
}

// The cause of today's gap to Table 4 on the seed's own BMM (documented set, 45 °C): with the
// force following the measured current while the network sees i_H = H i_m, the target i_H(k')
// is not a function of the inputs. On the same small budget (600 rows, 3 amplitudes, 30 epochs),
// a dataset whose force follows H (force_follows_h) is learnt to a test MSE at most half that of
// the plain one, and within 2× of seed 003 Table 4's test MSE (0.0011 A²).
TEST(TfBpnnTraining, ForceFollowingHIsLearntBetterOnTheSeedBmm) {
  auto s = scenario::LoadScenario(Src("data/inverse/specimen_seed003_bmm_45C.toml"));
  std::string model;
  int substeps = 1;
  scenario::TableReader r(&s.root, s.path, "");
  auto d = scenario::BuildDamper(s, r.Sub("damper"), &model, &substeps);
  TfBpnnDatasetSpec spec;
  spec.rows = 600;
  spec.amplitudes_mm = {3, 10, 30};
  spec.substeps = substeps;
  TfBpnnTrainingOptions o;
  o.lm.epochs = 30;
  o.secondary_hidden = 10;  // the secondary networks are not judged here
  auto plain = TrainTfBpnn(GenerateTfBpnnDataset(*d, spec), spec, o);
  spec.force_follows_h = true;
  auto data = GenerateTfBpnnDataset(*d, spec);
  auto follows = TrainTfBpnn(data, spec, o);
  const Eigen::VectorXd ty = data.primary_y.tail(120);
  const double variance = (ty.array() - ty.mean()).square().mean();
  std::printf("primary test MSE: force follows the measured current %.4g A^2, follows H %.4g A^2 "
              "(target variance %.4g A^2)\n",
              plain.metrics.primary_test_mse_A2, follows.metrics.primary_test_mse_A2, variance);
  EXPECT_LT(follows.metrics.primary_test_mse_A2, 0.5 * plain.metrics.primary_test_mse_A2);
  EXPECT_LT(follows.metrics.primary_test_mse_A2, 2 * 0.0011);
}

}  // namespace tf_bpnn_test
}  // namespace rths::inverse
