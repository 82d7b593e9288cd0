#include "rths/identification/force_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "rths/core/error.h"
#include "rths/core/random.h"
#include "rths/dampers/linear_viscous.h"
#include "rths/dampers/spencer_bouc_wen.h"

namespace rths::identification {
namespace {

// A 2 Hz, 10 mm sine at a constant command, sampled at 1 kHz for `seconds`.
ForceRecord SineRecord(const std::string& name, double command, double seconds) {
  ForceRecord r;
  r.name = name;
  r.dt = 1e-3;
  const double w = 2 * std::numbers::pi * 2.0, a = 0.01;
  const int n = static_cast<int>(std::lround(seconds / r.dt)) + 1;
  for (int i = 0; i < n; ++i) {
    const double t = i * r.dt;
    r.x.push_back(a * std::sin(w * t));
    r.v.push_back(a * w * std::cos(w * t));
    r.command.push_back(command);
  }
  r.force.assign(n, 0.0);
  return r;
}

dampers::SpencerBoucWenParams WithTheta(const std::vector<double>& t) {
  dampers::SpencerBoucWenParams p = dampers::Spencer1997Params();
  p.c0a = t[0];
  p.c0b = t[1];
  p.alpha_a = t[2];
  p.alpha_b = t[3];
  return p;
}

// "Measured" records from the published Spencer model with 1 % (of the peak) Gaussian force
// noise; four of its parameters are then identified from the records alone, within bounds of
// ×/÷3 around the truth.
TEST(ForceFit, RecoversKnownParametersFromNoisyRecords) {
  const dampers::SpencerBoucWenParams truth = dampers::Spencer1997Params();
  std::vector<ForceRecord> recs = {SineRecord("0 V", 0.0, 1.0), SineRecord("1.5 V", 1.5, 1.0)};
  NormalSource noise(7);
  for (ForceRecord& r : recs) {
    dampers::SpencerBoucWenDamper d(truth);
    r.force = SimulateForce(d, r);
    double peak = 0;
    for (double f : r.force) peak = std::max(peak, std::abs(f));
    for (double& f : r.force) f += 0.01 * peak * noise.Next();
  }
  const std::vector<double> t0 = {truth.c0a, truth.c0b, truth.alpha_a, truth.alpha_b};
  std::vector<FitParameter> ps;
  for (auto [name, v] : {std::pair{"c0a", t0[0]}, {"c0b", t0[1]}, {"alpha_a", t0[2]}, {"alpha_b", t0[3]}})
    ps.push_back({name, v / 3, v * 3, true});
  ForceFitOptions o;
  o.global_evaluations = 400;
  o.local_evaluations = 300;
  o.seed = 3;
  const DamperFactory factory = [](const std::vector<double>& t) {
    return std::make_unique<dampers::SpencerBoucWenDamper>(WithTheta(t));
  };
  const ForceFitResult r = FitDamperToRecords(factory, recs, ps, o);
  // The noise floor: the RMSE of the truth itself against the noisy records.
  double floor_sum = 0;
  std::size_t n = 0;
  for (const ForceRecord& rec : recs) {
    dampers::SpencerBoucWenDamper d(truth);
    const auto f = SimulateForce(d, rec);
    for (std::size_t i = 0; i < f.size(); ++i) floor_sum += (rec.force[i] - f[i]) * (rec.force[i] - f[i]);
    n += f.size();
  }
  const double floor = std::sqrt(floor_sum / n);
  std::printf("fit RMSE %.3f N (global %.3f N, noise floor %.3f N) in %d evaluations;", r.rmse, r.global_rmse, floor,
              r.evaluations);
  for (std::size_t k = 0; k < ps.size(); ++k) std::printf(" %s %+.2f%%", ps[k].name.c_str(), 100 * (r.params[k] / t0[k] - 1));
  std::printf("\n");
  EXPECT_LE(r.rmse, floor * 1.001);
  for (std::size_t k = 0; k < ps.size(); ++k) EXPECT_NEAR(r.params[k] / t0[k], 1.0, 0.03) << ps[k].name;
}

TEST(ForceFit, LinearDamperExactlyAndBadInput) {
  ForceRecord r = SineRecord("lin", 0.0, 0.5);
  for (std::size_t i = 0; i < r.v.size(); ++i) r.force[i] = 1234.0 * r.v[i] + 5e4 * r.x[i];
  r.force[0] = 0.0;  // the model's force after Reset
  std::vector<FitParameter> ps = {{"c", 10.0, 1e5, true}, {"k", 0.0, 1e6, false}};
  ForceFitOptions o;
  o.global_evaluations = 200;
  o.local_evaluations = 200;
  const DamperFactory f = [](const std::vector<double>& t) {
    return std::make_unique<dampers::LinearViscous>(dampers::LinearViscousParams{t[0], t[1]});
  };
  const ForceFitResult res = FitDamperToRecords(f, {r}, ps, o);
  EXPECT_NEAR(res.params[0], 1234.0, 1e-3 * 1234.0);
  EXPECT_NEAR(res.params[1], 5e4, 1e-3 * 5e4);
  EXPECT_LT(res.rmse, 1e-2);

  ForceRecord bad = r;
  bad.force[3] = std::nan("");
  try {
    FitDamperToRecords(f, {bad}, ps, o);
    FAIL() << "NaN accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("force[3]"), std::string::npos) << e.what();
  }
  bad = r;
  bad.v.pop_back();
  EXPECT_THROW(FitDamperToRecords(f, {bad}, ps, o), ConfigError);
  EXPECT_THROW(FitDamperToRecords(f, {r}, {{"c", 5.0, 1.0, false}}, o), ConfigError);
  EXPECT_THROW(FitDamperToRecords(f, {r}, {{"c", 0.0, 1.0, true}}, o), ConfigError);
  o.global = "simulated_annealing";
  EXPECT_THROW(FitDamperToRecords(f, {r}, ps, o), ConfigError);
}

TEST(ForceFit, PolynomialThroughCurrentLevelsIsLeastSquares) {
  // Exact on a cubic (seed 003's tau_1(I) is an identified cubic).
  std::vector<double> i, v;
  for (int k = 0; k <= 10; ++k) {
    i.push_back(0.1 * k);
    v.push_back(300 + 2500 * i.back() - 900 * i.back() * i.back() + 120 * std::pow(i.back(), 3));
  }
  const Eigen::VectorXd c = FitPolynomial(i, v, 3);
  EXPECT_NEAR(c(0), 300, 1e-8);
  EXPECT_NEAR(c(1), 2500, 1e-7);
  EXPECT_NEAR(c(2), -900, 1e-7);
  EXPECT_NEAR(c(3), 120, 1e-7);
  EXPECT_NEAR(EvaluatePolynomial(c, 0.55), 300 + 2500 * 0.55 - 900 * 0.3025 + 120 * 0.166375, 1e-8);
  EXPECT_THROW(FitPolynomial({0.0, 1.0}, {1.0, 2.0}, 3), ConfigError);
}

}  // namespace
}  // namespace rths::identification
