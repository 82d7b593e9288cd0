// Seed 002 validation: the benchmark building under El Centro 1940 NS against the published
// numbers, on the committed record data/ground_motions/elcentro_ns_1940.txt (the scenario's
// default: found by name in the repository's data/ground_motions).
#include <gtest/gtest.h>

#include <array>
#include <filesystem>

#include "rths/scenario/run.h"
#include "rths/scenario/scenario.h"

namespace rths::scenario {
namespace benchmark_validation_test {

namespace fs = std::filesystem;

const fs::path kRecord =
    fs::path(RTHS_SOURCE_DIR) / "data" / "ground_motions" / "elcentro_ns_1940.txt";

// The scenario as shipped (its excitation.record is the bare name "elcentro_ns_1940.txt"): every
// run must have resolved it to the committed record.
nlohmann::json Summary(const std::vector<std::string>& sets) {
  auto s =
      LoadScenario(std::string(RTHS_SOURCE_DIR) + "/scenarios/building_mr_benchmark.toml", sets);
  RunOptions o;
  o.reference = false;
  nlohmann::json j = RunScenario(s, o).summary;
  const std::string file = j["excitation"]["file"].get<std::string>();
  std::error_code ec;
  EXPECT_TRUE(fs::equivalent(file, kRecord, ec))
      << "excitation.file = " << file << ", expected " << kRecord;
  return j;
}

void ExpectWithin(const nlohmann::json& peaks, const std::array<double, 7>& table, double tol, const std::string& what) {
  for (int i = 0; i < 3; ++i) {
    double d = peaks["drift_mm"][i].get<double>(), a = peaks["abs_accel_g"][i].get<double>();
    EXPECT_NEAR(d / table[i] - 1, 0.0, tol) << what << " drift " << i + 1 << ": " << d << " vs " << table[i];
    EXPECT_NEAR(a / table[3 + i] - 1, 0.0, tol) << what << " accel " << i + 1 << ": " << a << " vs " << table[3 + i];
  }
  if (table[6] > 0) {
    double f = peaks["damper_force_kN"].get<double>();
    EXPECT_NEAR(f / table[6] - 1, 0.0, tol) << what << " force: " << f << " vs " << table[6];
  }
}

// Seed 002 Table 1, uncontrolled: 138.5, 79.4, 50.5 mm and 0.914, 1.110, 1.439 g. The model is
// linear and fully published, so this checks the structure, the excitation reader and the cubic
// resampling independently of any damper: within 0.5 %.
TEST(Seed002, UncontrolledPeaksMatchTable1Within0p5Percent) {
  auto j = Summary({"control=uncontrolled", "setup=sim"});
  ASSERT_EQ(j["stop"]["reason"], "completed");
  ExpectWithin(j["peaks"], {138.5, 79.4, 50.5, 0.914, 1.110, 1.439, 0.0}, 0.005, "uncontrolled");
  EXPECT_EQ(j["peaks"]["damper_force_kN"].get<double>(), 0.0);
  EXPECT_EQ(j["steps"].get<long>(), 55030);
}

// Every integrator gives the same uncontrolled peaks at 1024 Hz (they differ by their truncation
// error only, ≪ 0.5 %).
TEST(Seed002, UncontrolledPeaksAreTheSameWithEveryIntegrator) {
  for (const char* integ : {"rk4", "exact_foh", "newmark", "cr", "kr_alpha"}) {
    auto j = Summary({"control=uncontrolled", std::string("structure.integrator=") + integ});
    ExpectWithin(j["peaks"], {138.5, 79.4, 50.5, 0.914, 1.110, 1.439, 0.0}, 0.005, integ);
  }
}

// The identified damper reproduces the two passive "sim" entries it was identified on within
// 10 % (the requirement; the identification reaches about 2 %).
TEST(Seed002, PassiveOffAndPassiveOnMatchTable1SimWithin10Percent) {
  ExpectWithin(Summary({"control=passive_off"})["peaks"], {104.4, 69.9, 43.9, 0.638, 0.816, 1.251, 30.5}, 0.10, "passive_off");
  ExpectWithin(Summary({"control=passive_on"})["peaks"], {41.8, 36.4, 25.5, 0.445, 0.565, 0.727, 177.4}, 0.10, "passive_on");
}

// The emulated labs reproduce the direct-coupled result closely for the passive cases (Table 1:
// Illinois and Lehigh within a few % of sim), and track the target with small errors.
TEST(Seed002, EmulatedLabsCompleteAndTrackThePassiveOnCase) {
  for (const char* setup : {"illinois", "lehigh"}) {
    auto j = Summary({"control=passive_on", std::string("setup=") + setup});
    ASSERT_EQ(j["stop"]["reason"], "completed") << setup;
    ExpectWithin(j["peaks"], {41.8, 36.4, 25.5, 0.445, 0.565, 0.727, 177.4}, 0.10, setup);
    EXPECT_LT(j["tracking"]["J2_pct"].get<double>(), 10.0) << setup;
    EXPECT_LT(j["tracking"]["J1_ms"].get<double>(), 5.0) << setup;
  }
}

// The held-out semi-active controllers run to completion in every setup (their numbers are
// reported beside Table 1 in docs/validation.md, not asserted).
TEST(Seed002, SemiActiveCasesComplete) {
  for (const char* c : {"clipped_optimal_bang_bang", "clipped_optimal_force_tracking", "odbd_bang_bang", "odbd_force_tracking"}) {
    auto j = Summary({std::string("control=") + c});
    EXPECT_EQ(j["stop"]["reason"], "completed") << c;
    EXPECT_GT(j["peaks"]["damper_force_kN"].get<double>(), 50.0) << c;
  }
}

}  // namespace benchmark_validation_test
}  // namespace rths::scenario

namespace rths::scenario {
namespace benchmark_validation_test {

// A third-order polynomial extrapolation with the full 29/1024 s lead on the Lehigh emulation
// drives the MR damper into a bounded high-frequency limit cycle (±250–380 kN chatter that does
// not grow, so the growth detector alone cannot see it). The oscillation watch stops it first
// (measured: at 1.0 s, the force above the 22.75 Hz band edge 99.99 % of its rms); without it,
// the specimen force limit does.
TEST(Seed002, CompensatorLimitCycleTripsTheOscillationWatchOrTheForceLimit) {
  auto j = Summary({"control=passive_on", "setup=lehigh", "lab.lehigh.compensation=polynomial"});
  EXPECT_EQ(j["stop"]["reason"], "failsafe:oscillation");
  EXPECT_LT(j["stop"]["time_s"].get<double>(), 5.0);
  auto f = Summary({"control=passive_on", "setup=lehigh", "lab.lehigh.compensation=polynomial", "failsafe.oscillation=false"});
  EXPECT_EQ(f["stop"]["reason"], "failsafe:force");
  EXPECT_LT(f["stop"]["time_s"].get<double>(), 10.0);
  // The inverse compensator on the same emulation completes.
  EXPECT_EQ(Summary({"control=passive_on", "setup=lehigh"})["stop"]["reason"], "completed");
}

}  // namespace benchmark_validation_test
}  // namespace rths::scenario
