// End-to-end tests of the rths command line: bad input of every kind gives exit status 2 and one
// line on stderr naming the file, the key and the value; a failsafe trip gives 3; a completed
// run gives 0 with summary.json and signals.h5 written.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct Result {
  int status = -1;
  std::string err;
};

const std::string kRths = std::string(RTHS_BINARY_DIR) + "/apps/rths";
const std::string kScenario = std::string(RTHS_SOURCE_DIR) + "/scenarios/building_mr_benchmark.toml";
// The benchmark scenario on the short synthetic motion (fast; the El Centro record is committed).
const std::string kSyn = " --set excitation.source=synthetic --set duration_s=0.5";

fs::path TempDir() {
  fs::path d = fs::temp_directory_path() / "rths_cli_test";
  fs::create_directories(d);
  return d;
}

Result RunRths(const std::string& args, const std::string& env = "") {
  // One stderr file per test: ctest runs the tests of this file in parallel processes.
  fs::path errf = TempDir() / (std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".stderr");
  std::string cmd = env + " " + kRths + " " + args + " > /dev/null 2> " + errf.string();
  int rc = std::system(cmd.c_str());
  Result r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  std::ifstream in(errf);
  r.err.assign(std::istreambuf_iterator<char>(in), {});
  return r;
}

std::string Write(const std::string& name, const std::string& text) {
  fs::path p = TempDir() / name;
  std::ofstream(p) << text;
  return p.string();
}

// A scenario in the temp dir that uses the committed damper and the synthetic motion, plus `extra`.
std::string Scenario(const std::string& name, const std::string& extra, bool synthetic = true) {
  std::string base = "name = \"t\"\ncontrol = \"passive_on\"\nsetup = \"sim\"\nrate_hz = 1024\nduration_s = 0.5\n";
  std::string text = base + extra;
  if (text.find("[excitation]") == std::string::npos)
    text += synthetic ? "[excitation]\nsource = \"synthetic\"\n" : "";
  if (text.find("[damper]") == std::string::npos)
    text += "[damper]\nmodel = \"mr_tanh\"\nparameters = \"" + std::string(RTHS_SOURCE_DIR) +
            "/data/dampers/mr200kn_tanh.toml\"\n";
  return Write(name, text);
}

void ExpectBadInput(const Result& r, std::initializer_list<std::string> must_contain) {
  EXPECT_EQ(r.status, 2) << r.err;
  // One line: the message and its newline.
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  for (const auto& s : must_contain) EXPECT_NE(r.err.find(s), std::string::npos) << "missing '" << s << "' in: " << r.err;
}

TEST(CliBadInput, UnknownTopLevelKey) {
  auto f = Scenario("k1.toml", "contrl = \"passive_on\"\n");
  ExpectBadInput(RunRths("run " + f), {f, "'contrl'", "unknown key", "allowed:"});
}
TEST(CliBadInput, UnknownControlName) {
  ExpectBadInput(RunRths("run " + kScenario + kSyn + " --set control=foo"), {"building_mr_benchmark.toml", "'control'", "\"foo\"", "passive_on"});
}
TEST(CliBadInput, UnknownSetup) {
  ExpectBadInput(RunRths("run " + kScenario + kSyn + " --set setup=berkeley"), {"'setup'", "\"berkeley\"", "lehigh"});
}
TEST(CliBadInput, WrongTypeOfRate) {
  ExpectBadInput(RunRths("run " + kScenario + kSyn + " --set rate_hz='\"fast\"'"), {"'rate_hz'", "\"fast\"", "must be a number"});
}
TEST(CliBadInput, NegativeRate) {
  ExpectBadInput(RunRths("run " + kScenario + kSyn + " --set rate_hz=-1024"), {"'rate_hz'", "-1024", "out of range"});
}
TEST(CliBadInput, MissingScenarioFile) {
  ExpectBadInput(RunRths("run /no/such/scenario.toml"), {"/no/such/scenario.toml", "not found"});
}
TEST(CliBadInput, TomlSyntaxError) {
  auto f = Write("syntax.toml", "control = passive_on\n");
  ExpectBadInput(RunRths("run " + f), {f + ":1:", "TOML syntax error"});
}
TEST(CliBadInput, MissingRecordFile) {
  auto f = Scenario("rec.toml", "[excitation]\nrecord = \"no_such_record.txt\"\n");
  // The error names the file and every place searched: the scenario's folder, the committed
  // data/ground_motions, RTHS_DATA_PATH, the cwd.
  ExpectBadInput(RunRths("run " + f, "RTHS_DATA_PATH=/nonexistent"),
                 {f, "'excitation.record'", "no_such_record.txt", "not found",
                  (TempDir() / "no_such_record.txt").string(),
                  std::string(RTHS_SOURCE_DIR) + "/data/ground_motions/no_such_record.txt",
                  "/nonexistent/no_such_record.txt"});
}
TEST(CliBadInput, NanInRecord) {
  auto rec = Write("nan_record.txt", "0 0.0\n0.02 0.1\n0.04 nan\n0.06 0.0\n");
  auto f = Scenario("nan.toml", "[excitation]\nrecord = \"" + rec + "\"\nformat = \"two_column\"\n");
  ExpectBadInput(RunRths("run " + f), {"nan_record.txt:3", "nan"});
}
TEST(CliBadInput, NonIncreasingTime) {
  auto rec = Write("time_record.txt", "0 0.0\n0.02 0.1\n0.02 0.2\n0.06 0.0\n");
  auto f = Scenario("time.toml", "[excitation]\nrecord = \"" + rec + "\"\nformat = \"two_column\"\n");
  ExpectBadInput(RunRths("run " + f), {"time_record.txt:3", "non-increasing time"});
}
TEST(CliBadInput, NegativeDt) {
  auto rec = Write("one_col.txt", "0.0\n0.1\n0.2\n0.0\n");
  auto f = Scenario("dt.toml", "[excitation]\nrecord = \"" + rec + "\"\nformat = \"one_column\"\ndt = -0.01\n");
  ExpectBadInput(RunRths("run " + f), {f, "'excitation.dt'", "-0.01", "out of range"});
}
TEST(CliBadInput, OneColumnWithoutDt) {
  auto rec = Write("one_col2.txt", "0.0\n0.1\n0.2\n0.0\n");
  auto f = Scenario("nodt.toml", "[excitation]\nrecord = \"" + rec + "\"\nformat = \"one_column\"\n");
  ExpectBadInput(RunRths("run " + f), {"dt"});
}
TEST(CliBadInput, EmptyRecord) {
  auto rec = Write("empty_record.txt", "# only a comment\n");
  auto f = Scenario("empty.toml", "[excitation]\nrecord = \"" + rec + "\"\n");
  ExpectBadInput(RunRths("run " + f), {"empty_record.txt", "empty"});
}
TEST(CliBadInput, TruncatedAt2) {
  auto rec = Write("trunc.AT2",
                   "PEER NGA STRONG MOTION DATABASE RECORD\nX\nACCELERATION TIME SERIES IN UNITS OF G\n"
                   "NPTS=   10, DT=   .0100 SEC\n0.1 0.2 0.3\n0.4 0.5\n");
  auto f = Scenario("trunc.toml", "[excitation]\nrecord = \"" + rec + "\"\n");
  ExpectBadInput(RunRths("run " + f), {"trunc.AT2", "10"});
}
TEST(CliBadInput, UnknownKeyInDamperTable) {
  auto f = Scenario("dk.toml", "[damper]\nmodel = \"mr_tanh\"\nparameters = \"" + std::string(RTHS_SOURCE_DIR) +
                                   "/data/dampers/mr200kn_tanh.toml\"\nsubstep = 4\n");
  ExpectBadInput(RunRths("run " + f), {"'damper.substep'", "unknown key", "substeps"});
}
TEST(CliBadInput, SubstepsOutOfRange) {
  ExpectBadInput(RunRths("run " + kScenario + kSyn + " --set damper.substeps=0"), {"'damper.substeps'", "0", "[1, 1024]"});
}
TEST(CliBadInput, MissingDamperParameterFile) {
  ExpectBadInput(RunRths("run " + kScenario + kSyn + " --set damper.parameters=nothing.toml"), {"'damper.parameters'", "nothing.toml", "not found"});
}
TEST(CliBadInput, NonMonotoneDamperParameters) {
  auto p = Write("bad_params.toml",
                 "model = \"mr_tanh\"\n[polynomials]\n"
                 "k1 = { a = [4e7, 0, 0, 0, 0] }\nc1 = { a = [5e5, 0, 0, 0, 0] }\nk2 = { a = [5e4, 0, 0, 0, 0] }\n"
                 "c2 = { a = [1e5, 0, 0, 0, 0] }\nm = { a = [100, 0, 0, 0, 0] }\n"
                 "f0 = { a = [1.4e4, 1e5, -3e4, 0, 0], monotonicity = \"non_decreasing\" }\nv0 = { a = [5e-3, 0, 0, 0, 0] }\n");
  ExpectBadInput(RunRths("run " + kScenario + kSyn + " --set damper.parameters='\"" + p + "\"'"), {"bad_params.toml", "f0", "non-decreasing"});
}
TEST(CliBadInput, UnknownIntegrator) {
  ExpectBadInput(RunRths("run " + kScenario + kSyn + " --set structure.integrator=euler"), {"'structure.integrator'", "\"euler\"", "kr_alpha"});
}
TEST(CliBadInput, UnknownUnits) {
  ExpectBadInput(RunRths("run " + kScenario + kSyn + " --set excitation.units=furlongs"), {"'excitation.units'", "\"furlongs\"", "m/s2"});
}
TEST(CliBadInput, OverrideWithoutEquals) {
  ExpectBadInput(RunRths("run " + kScenario + kSyn + " --set control"), {"control", "key=value"});
}
TEST(CliBadInput, VaryWithoutValues) {
  ExpectBadInput(RunRths("table " + kScenario + " --vary control="), {"--vary", "key=a,b,c"});
}
TEST(CliBadInput, VaryWithAnUnknownValueFailsBeforeAnyRun) {
  auto out = (TempDir() / "vary_out").string();
  fs::remove_all(out);
  ExpectBadInput(RunRths("table " + kScenario + kSyn + " --vary control=passive_on,bogus --out " + out), {"'control'", "\"bogus\""});
  EXPECT_FALSE(fs::exists(fs::path(out) / "table.csv"));
}
TEST(CliBadInput, PlotWithoutSignals) {
  auto d = TempDir() / "empty_run";
  fs::create_directories(d);
  auto r = RunRths("plot " + d.string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("signals.h5"), std::string::npos) << r.err;
}
// `rths plot RUN --compare OTHER` on two short rotor RTDS runs (first-order stand-in rig, the
// seed's Eq. 17 inverse): one with 100 ms of added command delay, which the failsafe stops (exit
// 3, summary `instability`), one that completes; the plot command writes seed 000 Fig. 14's
// comparison, rtds_instability_spectrum.png, and lists it.
TEST(CliPlot, CompareWritesTheInstabilitySpectrumOfATrippedRotorRun) {
  const std::string rotor = std::string(RTHS_SOURCE_DIR) + "/scenarios/rotor_lag_damper_rtds.toml";
  const std::string base = " --quiet --set 'actuator.model=\"first_order_delay\"' --set identification.skip=true"
                           " --set compensation.gain_1_s=166.5 --set compensation.pole_1_s=169.3";
  const fs::path d = TempDir() / "plot_compare";
  fs::remove_all(d);
  ASSERT_EQ(RunRths("run " + rotor + base + " --set duration_s=2 --set compensation.extra_delay_ms=100 --out " +
                    (d / "trip").string()).status, 3);
  ASSERT_EQ(RunRths("run " + rotor + base + " --set duration_s=1.5 --out " + (d / "stable").string()).status, 0);
  std::ifstream js(d / "trip" / "summary.json");
  const auto summary = nlohmann::json::parse(js);
  ASSERT_TRUE(summary["instability"].is_object());
  const fs::path png = d / "plots" / "rtds_instability_spectrum.png";
  const std::string listing = (d / "plots.txt").string();
  int rc = std::system((kRths + " plot " + (d / "trip").string() + " --compare " + (d / "stable").string() + " --out " +
                        (d / "plots").string() + " > " + listing + " 2>&1").c_str());
  ASSERT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0);
  ASSERT_TRUE(fs::exists(png));
  EXPECT_GT(fs::file_size(png), 20000u);
  std::ifstream lf(listing);
  const std::string out((std::istreambuf_iterator<char>(lf)), {});
  EXPECT_NE(out.find(png.string()), std::string::npos) << out;
}

// `rths table` of the rotor RTDS test (kind rotor_rtds) with two variants, 0 and 2 ms of added
// command delay: every row holds its variant's summary.json values (table.json exactly, table.csv
// to its 6 significant digits), and the residual delay the crossing dwell measures grows by the
// added 2 ms (the dwell runs the compensator with the added delay, seed 000 Sec. 4).
TEST(CliTable, RotorRtdsRowsHoldTheSummariesValues) {
  const std::string rotor = std::string(RTHS_SOURCE_DIR) + "/scenarios/rotor_lag_damper_rtds.toml";
  const fs::path d = TempDir() / "rotor_table";
  fs::remove_all(d);
  ASSERT_EQ(RunRths("table " + rotor + " --vary compensation.extra_delay_ms=0,2 --set duration_s=1.5"
                    " --set identification.duration_s=5 --quiet --out " + d.string()).status, 0);
  std::ifstream tj(d / "table.json");
  const auto table = nlohmann::json::parse(tj);
  ASSERT_EQ(table["kind"], "rotor_rtds");
  ASSERT_EQ(table["rows"].size(), 2u);
  std::ifstream tc(d / "table.csv");
  std::string header, line;
  std::getline(tc, header);
  auto split = [](const std::string& text) {
    std::vector<std::string> out;
    std::stringstream ss(text);
    for (std::string cell; std::getline(ss, cell, ',');) out.push_back(cell);
    return out;
  };
  const auto names = split(header);
  ASSERT_EQ(names.size(), 1 + table["columns"].size());
  double residual[2] = {0, 0};
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& row = table["rows"][i];
    std::ifstream sf(d / row["label"].get<std::string>() / "summary.json");
    const auto summary = nlohmann::json::parse(sf);
    ASSERT_TRUE(std::getline(tc, line));
    const auto cells = split(line);
    ASSERT_EQ(cells.size(), names.size()) << line;
    for (std::size_t c = 0; c < table["columns"].size(); ++c) {
      const auto& col = table["columns"][c];
      const std::string key = col["key"].get<std::string>();
      ASSERT_EQ(names[c + 1], key);
      const auto& want = summary.at(nlohmann::json::json_pointer(col["summary"].get<std::string>()));
      const auto& got = row["values"][key];
      if (want.is_string()) {
        EXPECT_EQ(got, want) << key;
        EXPECT_EQ(cells[c + 1], want.get<std::string>()) << key;
        continue;
      }
      ASSERT_TRUE(want.is_number()) << key;
      const double v = want.get<double>() * col["scale"].get<double>();
      EXPECT_DOUBLE_EQ(got.get<double>(), v) << key;
      EXPECT_NEAR(std::stod(cells[c + 1]), v, 1e-5 * std::abs(v)) << key;
    }
    residual[i] = summary["compensator"]["measured_residual_delay_ms_at_crossing"].get<double>();
  }
  EXPECT_NEAR(residual[1] - residual[0], 2.0, 0.1);
}

// An unknown command is named, with the list of commands (CLI11 alone said "A subcommand is
// required"); one line, exit status 2.
const std::initializer_list<std::string> kCommands = {"run",  "lab",       "recover", "table",
                                                      "plot", "stability", "sweep",   "export"};
TEST(CliBadInput, UnknownCommandIsNamedWithTheListOfCommands) {
  const Result r = RunRths("frobnicate");
  ExpectBadInput(r, {"unknown command 'frobnicate'", "commands: "});
  for (const std::string& c : kCommands)
    EXPECT_NE(r.err.find(" " + c), std::string::npos) << c << " not listed: " << r.err;
  // Nothing is within two edits of "frobnicate".
  EXPECT_EQ(r.err.find("did you mean"), std::string::npos) << r.err;
  ExpectBadInput(RunRths("fly"), {"unknown command 'fly'", "commands: "});
  // With an option after it, still the command that is named.
  ExpectBadInput(RunRths("frobnicate --set x=1 scenarios/x.toml"),
                 {"unknown command 'frobnicate'"});
}
TEST(CliBadInput, NearMissCommandGetsASuggestion) {
  ExpectBadInput(RunRths("rnu x.toml"),
                 {"unknown command 'rnu'", "did you mean 'run'?", "commands: "});
  ExpectBadInput(RunRths("tabel x.toml"), {"unknown command 'tabel'", "did you mean 'table'?"});
}
TEST(CliBadInput, NoCommandListsTheCommands) {
  const Result r = RunRths("");
  ExpectBadInput(r, {"a command is required", "commands: "});
  for (const std::string& c : kCommands)
    EXPECT_NE(r.err.find(" " + c), std::string::npos) << c << " not listed: " << r.err;
}
TEST(Cli, KnownCommandsAndTopLevelOptionsStillParse) {
  EXPECT_EQ(RunRths("--version").status, 0);
  EXPECT_EQ(RunRths("--help").status, 0);
  EXPECT_EQ(RunRths("run --help").status, 0);
}

// The shipped benchmark scenario runs El Centro from the committed data/ground_motions without
// RTHS_DATA_PATH or anything outside the checkout; the PGA is the record's (0.34873739 g at
// 2.12 s, recomputed from the file independently: data/ground_motions/README.md).
TEST(Cli, ShippedScenarioRunsTheCommittedElCentroRecord) {
  auto out = (TempDir() / "elcentro_run").string();
  fs::remove_all(out);
  auto r = RunRths("run " + kScenario + " --set duration_s=0.5 --quiet --out " + out,
                   "env -u RTHS_DATA_PATH");
  ASSERT_EQ(r.status, 0) << r.err;
  nlohmann::json j;
  std::ifstream(fs::path(out) / "summary.json") >> j;
  EXPECT_EQ(j["excitation"]["source"], "record");
  const std::string file = j["excitation"]["file"].get<std::string>();
  EXPECT_TRUE(fs::equivalent(
      file, fs::path(RTHS_SOURCE_DIR) / "data" / "ground_motions" / "elcentro_ns_1940.txt"))
      << file;
  EXPECT_NEAR(j["excitation"]["pga_g"].get<double>(), 0.34873739, 1e-8);
  EXPECT_NEAR(j["excitation"]["record_dt_s"].get<double>(), 0.02, 1e-12);
}

// Overrun warnings of a realtime run carry "realtime: " once (it was printed twice:
// "realtime: realtime: 3 overrun(s) ..."). 1024 damper substeps per step at 100 kHz cannot keep
// the 10 us period, so the run overruns and the first overrun aborts it (--overrun-abort 1). Its
// 0.1 s safe ramp runs past the end of the 0.05 s test (that crashed: HybridTest.SafeRampPast...).
TEST(Cli, RealtimeOverrunWarningsHaveOnePrefix) {
  auto out = (TempDir() / "overrun_run").string();
  fs::remove_all(out);
  auto r = RunRths(
      "run " + kScenario + kSyn +
      " --set duration_s=0.05 --set rate_hz=100000 --set damper.substeps=1024" +
      " --set failsafe.safe_ramp_s=0.1 --mode realtime --rt-priority 0 --overrun-abort 1 --out " +
      out);
  EXPECT_EQ(r.status, 3) << r.err;  // the overrun abort trips the failsafe
  nlohmann::json j;
  std::ifstream(fs::path(out) / "summary.json") >> j;
  EXPECT_EQ(j["stop"]["reason"], "failsafe:overrun");
  EXPECT_EQ(r.err.find("realtime: realtime:"), std::string::npos) << r.err;
  int warnings = 0;
  std::istringstream lines(r.err);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("overrun") == std::string::npos) continue;
    EXPECT_EQ(line.rfind("realtime: ", 0), 0u) << line;
    EXPECT_NE(line.substr(10, 9), "realtime:") << line;
    ++warnings;
  }
  EXPECT_GE(warnings, 1) << r.err;
  EXPECT_NE(r.err.find("realtime: aborted after 1 consecutive overruns"), std::string::npos)
      << r.err;
}

TEST(Cli, CompletedRunWritesSummaryAndSignals) {
  auto out = (TempDir() / "ok_run").string();
  fs::remove_all(out);
  auto f = Scenario("ok.toml", "");
  auto r = RunRths("run " + f + " --out " + out + " --csv --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  nlohmann::json j;
  std::ifstream(fs::path(out) / "summary.json") >> j;
  EXPECT_EQ(j["stop"]["reason"], "completed");
  EXPECT_NEAR(j["stop"]["time_s"].get<double>(), 0.5, 1e-3);
  EXPECT_EQ(j["peaks"]["drift_mm"].size(), 3u);
  EXPECT_EQ(j["peaks"]["abs_accel_g"].size(), 3u);
  EXPECT_TRUE(j["peaks"].contains("damper_force_kN"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "signals.h5"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "signals.csv"));
}

TEST(Cli, FailsafeTripExitsThreeAndRecordsTheReason) {
  auto out = (TempDir() / "trip_run").string();
  fs::remove_all(out);
  // The benchmark scenario: its [lab.lehigh] table describes the Lehigh rig.
  auto r = RunRths("run " + kScenario + " --set excitation.source=synthetic --set failsafe.stroke_mm=0.05"
                   " --set setup=lehigh --set duration_s=3.0 --out " + out + " --quiet");
  EXPECT_EQ(r.status, 3) << r.err;
  nlohmann::json j;
  std::ifstream(fs::path(out) / "summary.json") >> j;
  EXPECT_EQ(j["stop"]["reason"], "failsafe:stroke");
  EXPECT_LT(j["stop"]["time_s"].get<double>(), 3.0);
  EXPECT_TRUE(fs::exists(fs::path(out) / "signals.h5"));
}

// SIGINT in the middle of a test: the loop stops at the next step, summary.json says
// stop.reason = "signal" with the time, signals.h5 holds everything up to there, exit status 3.
TEST(Cli, SigintStopsTheTestAndKeepsTheRecording) {
  auto out = (TempDir() / "sigint_run").string();
  fs::remove_all(out);
  // The benchmark scenario (its [lab.illinois] table) on the synthetic motion.
  const std::string f = kScenario + " --set excitation.source=synthetic";
  // Illinois passive-on steps at about 5 us per step: 600 s of test take several seconds.
  // The signal is sent once the loop is stepping: the first progress line ("t: 0%") says so.
  const std::string err = (TempDir() / "sigint.progress").string();
  fs::remove(err);  // a previous run's progress would signal before this run's handler is up
  std::string cmd = kRths + " run " + f + " --set setup=illinois --set duration_s=600 --out " + out +
                    " > /dev/null 2> " + err + " & pid=$!; for i in $(seq 1 600); do grep -q '%' " + err +
                    " && break; sleep 0.05; done; kill -INT $pid; wait $pid; exit $?";
  int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 3);
  nlohmann::json j;
  std::ifstream(fs::path(out) / "summary.json") >> j;
  EXPECT_EQ(j["stop"]["reason"], "signal");
  EXPECT_GT(j["stop"]["time_s"].get<double>(), 0.0);
  EXPECT_LT(j["stop"]["time_s"].get<double>(), 600.0);
  EXPECT_TRUE(fs::exists(fs::path(out) / "signals.h5"));
}

// rths stability on pure delayed damping, m x'' + k x + cd x'(t−τ) = 0: the characteristic
// equation −mω² + k + iω cd e^{−iωτ} = 0 gives cos ωτ = 0, sin ωτ = 1, so the crossing is at
// ω = (cd + √(cd² + 4 m k)) / (2m) with τc = π / (2ω) (exact).
TEST(Cli, StabilityJsonGivesTheClosedFormCriticalDelay) {
  auto f = Write("dde1.toml", "[dde]\nM = [[1.0]]\nC = [[0.0]]\nK = [[400.0]]\nCd = [[2.0]]\nKd = [[0.0]]\n");
  fs::path outf = TempDir() / "dde1.json";
  int rc = std::system((kRths + " stability " + f + " --json > " + outf.string()).c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  ASSERT_EQ(WEXITSTATUS(rc), 0);
  nlohmann::json j;
  std::ifstream(outf) >> j;
  const double w = (2.0 + std::sqrt(4.0 + 4.0 * 400.0)) / 2.0;
  EXPECT_NEAR(j["critical_delay_s"].get<double>(), M_PI / (2 * w), 1e-9);
  EXPECT_NEAR(j["crossing_frequency_rad_s"].get<double>(), w, 1e-9);
  EXPECT_FALSE(j["stable_for_all_delays"].get<bool>());
  // Delay-independent stability: enough undelayed damping.
  auto g = Write("dde2.toml", "[dde]\nM = [[2.0]]\nC = [[3.0]]\nK = [[400.0]]\nCd = [[2.5]]\n");
  rc = std::system((kRths + " stability " + g + " --json > " + outf.string()).c_str());
  ASSERT_EQ(WEXITSTATUS(rc), 0);
  std::ifstream(outf) >> j;
  EXPECT_TRUE(j["critical_delay_s"].is_null());
  EXPECT_TRUE(j["stable_for_all_delays"].get<bool>());
}
TEST(CliBadInput, StabilityMatrixOfTheWrongSize) {
  auto f = Write("dde_bad.toml", "[dde]\nM = [[1.0]]\nK = [[1.0, 2.0]]\n");
  ExpectBadInput(RunRths("stability " + f), {"dde_bad.toml", "'dde.K'", "1x2"});
}

// rths stability on a rotor scenario: blade + damper linearized as the slopes c1, c2.
TEST(Cli, StabilityOfARotorScenarioNamesSlopeAndMode) {
  auto f = Write("rotor_stab.toml",
                 "kind = \"rotor_rtds\"\n[blade]\nfile = \"" + std::string(RTHS_SOURCE_DIR) +
                     "/data/rotor/blade_5b_3p5hz.toml\"\n[damper]\nmodel = \"piecewise_linear_relief\"\n"
                     "[stability]\nverify = false\n");
  fs::path outf = TempDir() / "rotor_stab.json";
  int rc = std::system((kRths + " stability " + f + " --json > " + outf.string()).c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  ASSERT_EQ(WEXITSTATUS(rc), 0);
  nlohmann::json j;
  std::ifstream(outf) >> j;
  EXPECT_GT(j["critical_delay_s"].get<double>(), 0.0);
  EXPECT_GT(j["crossing_frequency_rad_s"].get<double>(), 0.0);
  EXPECT_FALSE(j["stable_for_all_delays"].get<bool>());
  EXPECT_EQ(j["limiting_slope"], "c1");
  ASSERT_EQ(j["modes"].size(), 8u);
  EXPECT_EQ(j["modes"][0]["name"], "lag1");
  EXPECT_TRUE(j["c1"]["critical_delay_s"].is_number());
}
TEST(CliBadInput, StabilityOfAScenarioWithABadBladeFile) {
  auto f = Write("rotor_stab_bad.toml", "kind = \"rotor_rtds\"\n[blade]\nfile = \"missing_blade.toml\"\n"
                                        "[damper]\nmodel = \"piecewise_linear_relief\"\n");
  ExpectBadInput(RunRths("stability " + f), {"rotor_stab_bad.toml", "'blade.file'", "missing_blade.toml", "not found"});
  auto g = Write("rotor_stab_kind.toml", "kind = \"characterization\"\n");
  ExpectBadInput(RunRths("stability " + g), {"rotor_stab_kind.toml", "'kind'", "characterization"});
}

}  // namespace

// kind = "rotor_rtds" (scenarios/rotor_lag_damper_rtds.toml): bad inputs are rejected before
// any sweep or test runs.
const std::string kRtds = std::string(RTHS_SOURCE_DIR) + "/scenarios/rotor_lag_damper_rtds.toml";

TEST(CliBadInput, RotorRtdsUnknownKey) {
  ExpectBadInput(RunRths("run " + kRtds + " --set gamma.ramp_time=5"),
                 {"rotor_lag_damper_rtds.toml", "'gamma.ramp_time'", "unknown key", "ramp_s"});
}
TEST(CliBadInput, RotorRtdsOutOfRangeValue) {
  ExpectBadInput(RunRths("run " + kRtds + " --set identification.f1_hz=600"),
                 {"rotor_lag_damper_rtds.toml", "'identification.f1_hz'", "600", "Nyquist"});
  ExpectBadInput(RunRths("run " + kRtds + " --set envelope.limit=-0.5"),
                 {"'envelope.limit'", "-0.5", "out of range"});
  ExpectBadInput(RunRths("run " + kRtds + " --set actuator.model=moog"),
                 {"'actuator.model'", "\"moog\"", "rig"});
}
TEST(CliBadInput, RotorRtdsMissingBladeFile) {
  ExpectBadInput(RunRths("run " + kRtds + " --set blade.file='\"no_such_blade.toml\"'"),
                 {"rotor_lag_damper_rtds.toml", "'blade.file'", "no_such_blade.toml", "not found"});
}
TEST(CliBadInput, RotorRtdsGainWithoutPole) {
  ExpectBadInput(RunRths("run " + kRtds + " --set compensation.gain_1_s=166.5"),
                 {"'compensation.gain_1_s'", "166.5", "pole_1_s"});
}

// The dashboard lives in librths_dashboard.so beside the executable (dashboard/plugin.h): a bad
// endpoint is still the user's input error (exit 2, from inside the module), and an executable
// without its module says which file it could not load (exit 1) before the run starts.
TEST(CliDashboardModule, BadEndpointAndMissingModuleAreClearErrors) {
  const fs::path module = fs::path(kRths).parent_path() / "librths_dashboard.so";
  if (!fs::exists(module)) GTEST_SKIP() << "built without the dashboard";
  ExpectBadInput(RunRths("run " + kScenario + kSyn + " --dashboard 10.1.2.3:80 --quiet --out " +
                         (TempDir() / "dash_remote").string()),
                 {"--dashboard", "10.1.2.3", "loopback"});

  const fs::path lone = TempDir() / "lone";
  fs::remove_all(lone);
  fs::create_directories(lone);
  fs::copy_file(kRths, lone / "rths");
  fs::permissions(lone / "rths", fs::perms::owner_exec, fs::perm_options::add);
  const fs::path out = TempDir() / "dash_lone_out";
  fs::remove_all(out);
  fs::path errf = TempDir() / "dash_lone.stderr";
  const std::string cmd = (lone / "rths").string() + " run " + kScenario + kSyn + " --dashboard 127.0.0.1:0 --quiet --out " +
                          out.string() + " > /dev/null 2> " + errf.string();
  const int rc = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 1) << rc;
  std::ifstream in(errf);
  const std::string err((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(err.find("--dashboard: cannot load " + (lone / "librths_dashboard.so").string()), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  fs::remove_all(lone);
}
