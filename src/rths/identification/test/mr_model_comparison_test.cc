#include "rths/identification/mr_model_comparison.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace rths::identification {
namespace {

TEST(MrModelComparison, HarmonicAmplitudeIsExactOnASinusoidWithOffset) {
  std::vector<double> x;
  const double dt = 1e-3, w = 2 * std::numbers::pi * 17.5;
  for (int i = 0; i < 600; ++i) x.push_back(12.0 + 3.0 * std::cos(w * i * dt) - 4.0 * std::sin(w * i * dt));
  EXPECT_NEAR(HarmonicAmplitude(x, dt, 17.5, 100), 5.0, 1e-12);
}

TEST(MrModelComparison, TruthDiffersFromTheBmmItIsBuiltOn) {
  // The unmodelled effects must matter, or the comparison would be decided by construction.
  MrComparisonSpec s;
  s.noise_N = 0.0;
  const auto with = TruthValidationRecords(s);
  s.effects = {};
  const auto without = TruthValidationRecords(s);
  ASSERT_EQ(with.size(), without.size());
  for (std::size_t k = 0; k < with.size(); ++k) {
    double d = 0, n = 0;
    for (std::size_t i = 0; i < with[k].force.size(); ++i)
      d += std::pow(with[k].force[i] - without[k].force[i], 2), n += std::pow(without[k].force[i], 2);
    EXPECT_GT(std::sqrt(d / n), 0.02) << with[k].name;  // more than 2 % RMS apart
  }
}

TEST(MrModelComparison, SmallBudgetRunScoresBothModels) {
  MrComparisonSpec s;
  s.currents = {0.2, 0.8};
  s.sweep_seconds = 1.0;
  s.global_evaluations = 10;
  s.local_evaluations = 10;
  const MrComparisonResult r = CompareMrModels(s);
  for (const ModelScore* m : {&r.bmm, &r.bouc_wen}) {
    EXPECT_TRUE(std::isfinite(m->validation_rmse_N));
    EXPECT_GT(m->validation_rmse_N, 0.0);
    EXPECT_TRUE(std::isfinite(m->band_amplitude_error));
    EXPECT_EQ(m->params.size(), m->names.size());
    EXPECT_LE(m->evaluations, 20);
  }
  const auto j = r.ToJson();
  EXPECT_TRUE(j["bmm"]["validation_rmse_N"].is_number());
  EXPECT_EQ(j["seed003"]["bmm_rmse_N"], 55.7);
}

}  // namespace
}  // namespace rths::identification
