// compare_mr_models --measured end to end: records of a pure BMM with known parameters (no
// unmodelled effects, no noise) written to a .mat file by matio, identified by the program, and
// the written --bmm-out file re-simulated independently through the records; bad input exits 2
// with one line naming the file and the variable.
#include <gtest/gtest.h>
#include <matio.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>

#include "rths/dampers/bmm_damper.h"
#include "rths/identification/force_fit.h"
#include "rths/matlab/records.h"
#include "rths/scenario/damper_params.h"

namespace rths::identification {
namespace {

namespace fs = std::filesystem;

const std::string kProgram = std::string(RTHS_BINARY_DIR) + "/src/rths/identification/compare_mr_models";

fs::path TempDir() {
  const fs::path d = fs::temp_directory_path() / "rths_measured_mr_comparison_test" /
                     ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

struct ProgramRun {
  int status = -1;
  std::string out, err;
};

ProgramRun RunProgram(const fs::path& dir, const std::string& args) {
  const fs::path o = dir / "stdout", e = dir / "stderr";
  const int rc = std::system((kProgram + " " + args + " > " + o.string() + " 2> " + e.string()).c_str());
  ProgramRun r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  std::ifstream so(o), se(e);
  r.out.assign(std::istreambuf_iterator<char>(so), {});
  r.err.assign(std::istreambuf_iterator<char>(se), {});
  return r;
}

// A rows×cols double variable, column-major.
void WriteVar(mat_t* m, const char* name, std::size_t rows, std::size_t cols, std::vector<double> data) {
  std::size_t dims[2] = {rows, cols};
  matvar_t* v = Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, data.data(), 0);
  ASSERT_NE(v, nullptr) << name;
  ASSERT_EQ(Mat_VarWrite(m, v, MAT_COMPRESSION_NONE), 0) << name;
  Mat_VarFree(v);
}

// The "unknown" damper: the documented BMM with every fitted field moved off its documented value
// (inside the fit's bounds), the τ1 cubic scaled by 1.3.
dampers::BmmParams KnownBmm() {
  dampers::BmmParams p = dampers::Seed003BmmParams();
  p.friction_force = 80.0;
  p.correction_force = 8.0;
  p.viscosity = 18e-3;
  p.maxwell_stiffness = 1.3e6;
  p.delta = 0.12;
  p.alpha = 0.03;
  for (double& c : p.yield_stress_cubic) c *= 1.3;
  return p;
}

// Sines at (f, a, I): x, v analytic, F simulated by the known BMM; written as N×K x, v, F, 1×K I
// and a scalar dt. Returns the records as simulated.
std::vector<ForceRecord> WriteKnownBmmRecords(const fs::path& file) {
  const double dt = 1e-3;
  const std::size_t n = 751;
  const struct { double f, a, i; } tests[] = {{2.0, 0.01, 0.3}, {3.0, 0.008, 0.8}};
  dampers::BmmDamper d(KnownBmm());
  std::vector<ForceRecord> recs;
  std::vector<double> x, v, F, I;
  for (const auto& t : tests) {
    ForceRecord r;
    r.dt = dt;
    const double w = 2 * std::numbers::pi * t.f;
    for (std::size_t k = 0; k < n; ++k) {
      r.x.push_back(t.a * std::sin(w * k * dt));
      r.v.push_back(t.a * w * std::cos(w * k * dt));
      r.command.push_back(t.i);
    }
    r.force = SimulateForce(d, r);
    x.insert(x.end(), r.x.begin(), r.x.end());
    v.insert(v.end(), r.v.begin(), r.v.end());
    F.insert(F.end(), r.force.begin(), r.force.end());
    I.push_back(t.i);
    recs.push_back(std::move(r));
  }
  mat_t* m = Mat_CreateVer(file.c_str(), nullptr, MAT_FT_MAT5);
  EXPECT_NE(m, nullptr) << file;
  if (!m) return recs;
  WriteVar(m, "xd", n, recs.size(), x);
  WriteVar(m, "vd", n, recs.size(), v);
  WriteVar(m, "Fm", n, recs.size(), F);
  WriteVar(m, "I", 1, recs.size(), I);
  WriteVar(m, "dt", 1, 1, {dt});
  Mat_Close(m);
  return recs;
}

const std::string kVars = " --mat-displacement xd --mat-velocity vd --mat-force Fm --mat-current I --mat-dt-variable dt";

// RMSE of the BMM in `file` over the records from sample `first` on, simulated here.
double Resimulate(const std::string& file, const std::vector<ForceRecord>& recs, std::size_t first) {
  dampers::BmmDamper d(scenario::ReadBmmParams(file));
  double sum = 0;
  std::size_t n = 0;
  for (const ForceRecord& r : recs) {
    const std::vector<double> f = SimulateForce(d, r);
    for (std::size_t i = first; i < f.size(); ++i) sum += (r.force[i] - f[i]) * (r.force[i] - f[i]);
    n += f.size() - first;
  }
  return std::sqrt(sum / static_cast<double>(n));
}

TEST(MeasuredMrComparison, PureBmmRecordsAreIdentifiedAndTheBmmFileReproducesTheFit) {
  const fs::path dir = TempDir(), mat = dir / "known_bmm.mat", toml = dir / "fitted_bmm.toml";
  const std::vector<ForceRecord> truth = WriteKnownBmmRecords(mat);
  double sq = 0;
  std::size_t n = 0;
  for (const ForceRecord& r : truth)
    for (double f : r.force) sq += f * f, ++n;
  const double force_rms = std::sqrt(sq / static_cast<double>(n));
  ASSERT_GT(force_rms, 50.0);  // the records exercise the damper

  const ProgramRun run = RunProgram(dir, "--measured " + mat.string() + kVars + " --global 60 --local 200 --out " +
                                      (dir / "out").string() + " --bmm-out " + toml.string());
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("IN-SAMPLE"), std::string::npos) << run.out;
  nlohmann::json j;
  std::ifstream(dir / "out" / "comparison.json") >> j;
  EXPECT_EQ(j["validation"], "in-sample");
  EXPECT_TRUE(j["bmm"]["band_17_18Hz_amplitude_error"].is_null());
  EXPECT_TRUE(j["bouc_wen"]["band_17_18Hz_amplitude_error"].is_null());
  EXPECT_EQ(j["spec"]["measured"], mat.string());
  EXPECT_EQ(j["spec"]["identification_records"].size(), 2u);
  const double fit_rmse = j["bmm"]["fit_rmse_N"].get<double>();
  EXPECT_LT(fit_rmse, 0.02 * force_rms) << "force RMS " << force_rms << " N; fitted " << j["bmm"]["parameters"].dump();

  // The file, not the optimizer: read back the records from the .mat and re-simulate the BMM file
  // over them (the fit skips the first 0.1 s; the in-sample validation scores every sample).
  matlab::MeasuredDamperSpec spec;
  spec.path = mat.string();
  spec.displacement = "xd";
  spec.velocity = "vd";
  spec.force = "Fm";
  spec.current = "I";
  spec.dt_variable = "dt";
  const std::vector<ForceRecord> back = matlab::ReadMeasuredDamperMat(spec);
  ASSERT_EQ(back.size(), truth.size());
  EXPECT_NEAR(Resimulate(toml.string(), back, 100), fit_rmse, 1e-6 * force_rms);
  EXPECT_NEAR(Resimulate(toml.string(), back, 0), j["bmm"]["validation_rmse_N"].get<double>(), 1e-6 * force_rms);
  // The file names its source and budget.
  std::ifstream f(toml);
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  for (const std::string& part : {mat.string(), std::string("60 + 200 evaluations"), std::string("fit RMSE")})
    EXPECT_NE(text.find(part), std::string::npos) << part << " in " << text;
  // The CSV leaves the absent band error empty.
  std::ifstream csv(dir / "out" / "comparison.csv");
  std::string header, bmm;
  std::getline(csv, header);
  std::getline(csv, bmm);
  std::vector<std::string> cells;
  std::stringstream ss(bmm);
  for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
  ASSERT_EQ(cells.size(), 8u) << bmm;
  EXPECT_EQ(cells[0], "bmm");
  EXPECT_EQ(header.substr(0, header.find(",band_")), "model,validation_rmse_N,seed003_rmse_N");
  EXPECT_EQ(cells[3], "") << bmm;  // band_17_18Hz_amplitude_error_pct
}

void ExpectBadInput(const ProgramRun& r, std::initializer_list<std::string> must_contain) {
  EXPECT_EQ(r.status, 2) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;  // one line
  for (const auto& s : must_contain) EXPECT_NE(r.err.find(s), std::string::npos) << "missing '" << s << "' in: " << r.err;
}

TEST(MeasuredMrComparison, BadInputExits2NamingTheFileAndTheVariable) {
  const fs::path dir = TempDir(), mat = dir / "known_bmm.mat";
  WriteKnownBmmRecords(mat);
  const std::string vars = " --mat-displacement xd --mat-velocity vd --mat-current I --mat-dt-variable dt --global 2 --local 0";
  ExpectBadInput(RunProgram(dir, "--measured " + mat.string() + vars + " --mat-force force"),
                 {"--measured", mat.string(), "variable 'force'", "no such variable", "the file holds:",
                  "xd (double 751x2)", "Fm (double 751x2)", "dt (double 1x1)"});
  ExpectBadInput(RunProgram(dir, "--measured " + mat.string() + " --validation " + (dir / "none.mat").string() + vars +
                                     " --mat-force Fm"),
                 {"--validation", "none.mat", "not found"});
  ExpectBadInput(RunProgram(dir, "--measured " + mat.string() + vars + " --mat-force I"),
                 {mat.string(), "variable 'I'", "is 1x2", "expected the shape of 'xd'"});
  ExpectBadInput(RunProgram(dir, "--measured " + mat.string() + vars + " --mat-force Fm --truth x.toml"),
                 {"--measured", "--truth", "not both"});
  ExpectBadInput(RunProgram(dir, "--mat-force Fm"), {"--mat-force", "--measured"});
  ExpectBadInput(RunProgram(dir, "--measured " + mat.string() + vars + " --mat-force Fm --mat-dt -1"), {"--mat-dt", "-1"});
}

}  // namespace
}  // namespace rths::identification
