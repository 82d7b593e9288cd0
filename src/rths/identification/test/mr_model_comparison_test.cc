#include "rths/identification/mr_model_comparison.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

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
    ASSERT_TRUE(m->band_amplitude_error.has_value());  // the validation set holds the band sines
    EXPECT_TRUE(std::isfinite(*m->band_amplitude_error));
    EXPECT_EQ(m->params.size(), m->names.size());
    EXPECT_LE(m->evaluations, 20);
  }
  const auto j = r.ToJson();
  EXPECT_TRUE(j["bmm"]["validation_rmse_N"].is_number());
  EXPECT_EQ(j["seed003"]["bmm_rmse_N"], 55.7);
  EXPECT_EQ(j["validation"], "held-out");
}

}  // namespace
}  // namespace rths::identification

namespace rths::identification {
namespace {

// Split one CSV line at commas.
std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) out.push_back(c);
  return out;
}

// The comparator table as files: the CSV/JSON/text rows carry each model's scores next to the
// seed's 55.7 / 103.1 N and 7.5 / 27 %.
TEST(MrModelComparison, WritesTheComparatorTableFiles) {
  MrComparisonSpec s;
  s.currents = {0.2, 0.8};
  s.sweep_seconds = 1.0;
  s.global_evaluations = 6;
  s.local_evaluations = 4;
  const MrComparisonResult r = CompareMrModels(s);
  const auto dir = std::filesystem::temp_directory_path() / "rths_compare_mr_models_test";
  std::filesystem::remove_all(dir);
  WriteComparisonFiles(r, s, dir.string());
  std::ifstream csv(dir / "comparison.csv");
  std::string header, bmm, bw, extra;
  std::getline(csv, header);
  std::getline(csv, bmm);
  std::getline(csv, bw);
  EXPECT_FALSE(std::getline(csv, extra) && !extra.empty());
  const auto h = Cells(header), b = Cells(bmm), w = Cells(bw);
  ASSERT_EQ(h.size(), 8u);
  ASSERT_EQ(b.size(), h.size());
  ASSERT_EQ(w.size(), h.size());
  EXPECT_EQ(h[1], "validation_rmse_N");
  EXPECT_EQ(b[0], "bmm");
  EXPECT_EQ(w[0], "bouc_wen");
  EXPECT_NEAR(std::stod(b[1]), r.bmm.validation_rmse_N, 1e-5 * r.bmm.validation_rmse_N);
  EXPECT_NEAR(std::stod(w[1]), r.bouc_wen.validation_rmse_N, 1e-5 * r.bouc_wen.validation_rmse_N);
  EXPECT_EQ(std::stod(b[2]), 55.7);
  EXPECT_EQ(std::stod(w[2]), 103.1);
  ASSERT_TRUE(r.bmm.band_amplitude_error);
  EXPECT_NEAR(std::stod(b[3]), 100 * *r.bmm.band_amplitude_error, 1e-4 * (1 + 100 * *r.bmm.band_amplitude_error));
  EXPECT_EQ(std::stod(b[4]), 7.5);
  EXPECT_EQ(std::stod(w[4]), 27.0);
  nlohmann::json j;
  std::ifstream(dir / "comparison.json") >> j;
  EXPECT_DOUBLE_EQ(j["bmm"]["validation_rmse_N"].get<double>(), r.bmm.validation_rmse_N);
  EXPECT_EQ(j["spec"]["global_evaluations"], 6);
  EXPECT_EQ(j["seed003"]["bouc_wen_band_error"], 0.27);
  std::ifstream txt(dir / "comparison.txt");
  const std::string text((std::istreambuf_iterator<char>(txt)), std::istreambuf_iterator<char>());
  for (const char* part : {"BMM", "Bouc-Wen", "55.7", "103.1", "7.5", "27.0", "validation RMSE"})
    EXPECT_NE(text.find(part), std::string::npos) << part;
}

// Records without the 17-18 Hz band sines (here the identification sweeps, scored in-sample):
// the band error is absent everywhere, never 0, and the result says in-sample.
TEST(MrModelComparison, BandErrorIsAbsentWithoutTheBandSinesAndInSampleIsLabelled) {
  MrComparisonSpec s;
  s.currents = {0.3, 0.7};
  s.sweep_seconds = 0.5;
  s.global_evaluations = 6;
  s.local_evaluations = 4;
  const std::vector<ForceRecord> id = TruthIdentificationRecords(s);
  const MrComparisonResult r = CompareMrModelsOnRecords(id, id, s, true);
  EXPECT_TRUE(r.in_sample);
  for (const ModelScore* m : {&r.bmm, &r.bouc_wen}) {
    EXPECT_FALSE(m->band_amplitude_error.has_value());
    EXPECT_GT(m->validation_rmse_N, 0.0);
  }
  const auto j = r.ToJson();
  EXPECT_EQ(j["validation"], "in-sample");
  EXPECT_TRUE(j["bmm"]["band_17_18Hz_amplitude_error"].is_null());
  EXPECT_TRUE(j["bouc_wen"]["band_17_18Hz_amplitude_error"].is_null());
  std::stringstream csv(r.ToCsv());
  std::string header, row;
  std::getline(csv, header);
  for (const char* model : {"bmm", "bouc_wen"}) {
    std::getline(csv, row);
    const auto c = Cells(row);
    ASSERT_EQ(c.size(), 8u) << row;
    EXPECT_EQ(c[0], model);
    EXPECT_EQ(c[3], "") << row;
  }
  const std::string text = r.ToText();
  EXPECT_NE(text.find("IN-SAMPLE"), std::string::npos) << text;
  EXPECT_NE(text.find("--"), std::string::npos) << text;
  // The default base is the documented set: the fitted BMM keeps its geometry and τ1 cubic shape.
  const dampers::BmmParams doc = dampers::Seed003BmmParams();
  EXPECT_EQ(r.bmm_fitted.piston_area, doc.piston_area);
  EXPECT_DOUBLE_EQ(r.bmm_fitted.yield_stress_cubic[2] / r.bmm_fitted.yield_stress_cubic[0],
                   doc.yield_stress_cubic[2] / doc.yield_stress_cubic[0]);
  EXPECT_EQ(r.bmm_fitted.friction_force, r.bmm.params[0]);
  // A base with another shape of the cubic is kept as well.
  MrFitSpec f = s;
  dampers::BmmParams other = doc;
  other.yield_stress_cubic = {20.0, 100.0, 3000.0, -1000.0};
  f.bmm_base = other;
  f.global_evaluations = 2;
  f.local_evaluations = 0;
  const MrComparisonResult o = CompareMrModelsOnRecords(id, id, f, true);
  EXPECT_DOUBLE_EQ(o.bmm_fitted.yield_stress_cubic[1] / o.bmm_fitted.yield_stress_cubic[0], 5.0);
}

}  // namespace
}  // namespace rths::identification
