// The failsafe's tracking and oscillation watches (hybrid/failsafe.h) at the scenario level:
//   - their defaults never trip a healthy shipped scenario, in any setup (the margins are
//     printed: docs/validation.md quotes them);
//   - they stop the two bounded divergences the growth watch cannot see: the rotor RTDS test
//     with a seed-like third lag mode and an added command delay (a 43 Hz limit cycle held by
//     the rig's valve-flow limit), and the building benchmark's polynomial-extrapolation limit
//     cycle with the force limit lifted — with exit status 3 and the recording kept.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <span>
#include <unistd.h>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "rths/scenario/kinds.h"
#include "rths/scenario/run.h"
#include "rths/scenario/scenario.h"
#include "rths/runtime/signal_files.h"

namespace rths::scenario {
namespace failsafe_scenarios_test {

namespace fs = std::filesystem;
const fs::path kSource = RTHS_SOURCE_DIR;

std::string Text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Outcome {
  nlohmann::json summary;
  int exit_code = 0;
  std::map<std::string, std::vector<double>> signals;  // as recorded (what signals.h5 would hold)
  std::span<const double> operator[](const std::string& name) const { return signals.at(name); }
};

Outcome RunFile(const fs::path& file, const std::vector<std::string>& sets, const std::vector<std::string>& keep = {}) {
  auto s = LoadScenario(file.string(), sets);
  RunOptions o;
  o.reference = false;
  Outcome out;
  o.recording = [&](const Recording& rec, const runtime::SignalFileInfo&) {
    for (const auto& name : keep) {
      const auto d = rec.data(rec.Find(name));
      out.signals[name].assign(d.begin(), d.end());
    }
  };
  RunResult r = RunScenario(s, o);
  out.summary = std::move(r.summary);
  out.exit_code = r.exit_code;
  return out;
}

void PrintMargins(const std::string& what, const nlohmann::json& j) {
  if (!j.contains("failsafe")) {
    std::printf("%-70s %s\n", what.c_str(), j["stop"]["reason"].get<std::string>().c_str());
    return;
  }
  const auto& t = j["failsafe"]["tracking"];
  const auto& o = j["failsafe"]["oscillation"];
  std::printf("%-70s %-10s peak e %7.3f mm (limit %s), rms ratio %.3f (limit %s); band %s Hz: hp e %.3f mm "
              "(floor %s), hp F %.3f kN (floor %s), fractions %.3f / %.3f\n",
              what.c_str(), j["stop"]["reason"].get<std::string>().c_str(), t["peak_error_mm"].get<double>(),
              t["error_limit_mm"].dump().c_str(), t["max_rms_ratio"].get<double>(),
              t["rms_ratio_limit"].dump().c_str(), o["band_hz"].dump().c_str(), o["max_error_rms_mm"].get<double>(),
              o["error_floor_mm"].dump().c_str(), o["max_force_rms_kN"].get<double>(),
              o["force_floor_kN"].dump().c_str(), o["max_error_fraction"].get<double>(),
              o["max_force_fraction"].get<double>());
}

using Variants = std::vector<std::vector<std::string>>;

// The setups each kind (scenario/kinds.h) is run in, by kind name.
const std::map<std::string, Variants>& SetupsOfKind() {
  static const std::map<std::string, Variants> setups = [] {
    std::map<std::string, Variants> m;
    // The rig of seed 000, its first-order stand-in and direct coupling; the sweep shortened to
    // 20 s and the test to 12 s (γ = 1 from 11 s).
    for (const char* act : {"rig", "first_order_delay", "none"})
      m["rotor_rtds"].push_back({std::string("actuator.model=\"") + act + "\"", "identification.duration_s=20", "duration_s=12"});
    for (const char* inv : {"lookup", "tf_bpnn"})
      for (const char* servo : {"first_order_delay", "none"})
        m["rail_hil"].push_back({std::string("inverse=\"") + inv + "\"", std::string("servo.model=\"") + servo + "\"",
                                 "duration_s=12"});
    m["characterization"] = {{}};
    m["rotor_steady_state"] = {{}};
    // The building: every Table 1 control case in every setup of its file, whole record
    // (HybridVariants below; the benchmark's are sim, illinois and lehigh).
    m["hybrid"] = {};
    return m;
  }();
  return setups;
}

// A building scenario's setups are its own: "sim" and each [lab.NAME] table of the file, each with
// every Table 1 control case.
Variants HybridVariants(const Scenario& s) {
  std::vector<std::string> setups = {"sim"};
  if (const auto* labs = s.root["lab"].as_table())
    for (const auto& [name, table] : *labs)
      if (name.str() != "sim") setups.emplace_back(name.str());
  Variants v;
  for (const auto& setup : setups)
    for (const char* control : {"uncontrolled", "passive_off", "passive_on", "clipped_optimal_bang_bang",
                                "clipped_optimal_force_tracking", "odbd_bang_bang", "odbd_force_tracking"})
      v.push_back({"setup=\"" + setup + "\"", std::string("control=\"") + control + "\""});
  return v;
}

// A kind added to the registry is added here too, with its setups.
TEST(FailsafeScenarios, EveryKindHasItsSetups) {
  for (const Kind& k : Kinds()) EXPECT_TRUE(SetupsOfKind().count(k.name)) << k.name;
  EXPECT_EQ(SetupsOfKind().size(), Kinds().size());
}

// The scenario files of scenarios/, sorted; sweep definitions (which name a `scenario`) are run
// through the scenario they name and are left out.
std::vector<fs::path> ShippedScenarioFiles() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kSource / "scenarios")) {
    const fs::path file = entry.path();
    if (file.extension() != ".toml") continue;
    if (std::regex_search(Text(file), std::regex(R"(^scenario\s*=)", std::regex::multiline))) continue;
    files.push_back(file);
  }
  std::sort(files.begin(), files.end());
  return files;
}

Variants VariantsOf(const fs::path& file) {
  const auto s = LoadScenario(file.string(), {});
  return KindOf(s).name == "hybrid" ? HybridVariants(s) : SetupsOfKind().at(KindOf(s).name);
}

// One shipped scenario file in one of its setups.
struct ShippedRun {
  fs::path file;
  std::vector<std::string> overrides;
  std::string name;  // the test's name: file stem and the setup's values
};

std::vector<ShippedRun> ShippedRuns() {
  std::vector<ShippedRun> runs;
  for (const auto& file : ShippedScenarioFiles()) {
    const Variants variants = VariantsOf(file);
    for (std::size_t i = 0; i < variants.size(); ++i) {
      std::string name = file.stem().string();
      if (variants.size() > 1) name += "_" + std::to_string(i);
      runs.push_back({file, variants[i], name});
    }
  }
  return runs;
}

// Each run is its own test, so that ctest runs them side by side.
class ShippedScenario : public ::testing::TestWithParam<ShippedRun> {};

// Every shipped scenario, in every setup its kind has: none stops on anything but completion.
TEST_P(ShippedScenario, StopsOnlyOnCompletion) {
  const ShippedRun& run = GetParam();
  std::string what = run.file.filename().string();
  for (const auto& set : run.overrides) what += " " + set;
  const Outcome r = RunFile(run.file, run.overrides);
  PrintMargins(what, r.summary);
  const std::string reason = r.summary["stop"]["reason"].get<std::string>();
  EXPECT_TRUE(reason == "completed" || reason == "converged") << what << ": " << reason;
}

// gtest prints a parameter by its bytes unless told: the file and setup, readably.
void PrintTo(const ShippedRun& run, std::ostream* os) {
  *os << run.file.filename().string();
  for (const auto& set : run.overrides) *os << " " << set;
}

INSTANTIATE_TEST_SUITE_P(FailsafeScenarios, ShippedScenario, ::testing::ValuesIn(ShippedRuns()),
                         [](const ::testing::TestParamInfo<ShippedRun>& info) {
                           std::string name = info.param.name;
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

// The shipped files and their setups are at least the 30 runs docs/validation.md quotes margins of.
TEST(FailsafeScenarios, ShippedScenariosAreAtLeastThirtyRuns) { EXPECT_GE(ShippedRuns().size(), 30u); }

// A copy of the shipped blade (data/rotor/blade_5b_3p5hz.toml) with a seed-like third lag mode
// and the seed's stroke. The shipped lag 3 carries 0.05 rad of hinge rotation per unit modal
// coordinate at a modal inertia of 1000 kg m²: its inertia per unit hinge rotation,
// 1000/0.05² = 4e5 kg m², is 95× the rigid lag mode's (4200/1²). For a uniform hinged-free beam it
// is 3 % of it (issue 13, the Rayleigh-Ritz modes of a hinged blade): 126 kg m², i.e. a hinge
// rotation of sqrt(1000/126) = 2.817 rad per unit coordinate at the same inertia (the forcing per
// unit inertia unchanged). The forcing harmonics are scaled by 0.35 so that the damper stroke is
// the ±15 mm of the case reported in issue 14 (±14.3 mm measured) instead of ±44 mm.
fs::path SeedLikeLagThreeBlade() {
  std::string t = Text(kSource / "data/rotor/blade_5b_3p5hz.toml");
  const std::string lag3 = "name = \"lag3\"";
  const auto at = t.find(lag3);
  EXPECT_NE(at, std::string::npos);
  const auto rot = t.find("lag_rotation = 0.05", at);
  EXPECT_NE(rot, std::string::npos);
  t.replace(rot, std::string("lag_rotation = 0.05").size(), "lag_rotation = 2.8172");
  const auto f0 = t.find("[rotor_forcing]"), f1 = t.find("[root_loads]");
  std::string forcing = t.substr(f0, f1 - f0);
  std::string scaled;
  std::regex number(R"(-?\d+\.\d+)");
  auto last = forcing.cbegin();
  for (std::sregex_iterator it(forcing.begin(), forcing.end(), number), end; it != end; ++it) {
    scaled.append(last, forcing.cbegin() + it->position());
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6f", 0.35 * std::stod(it->str()));
    scaled += buf;
    last = forcing.cbegin() + it->position() + it->length();
  }
  scaled.append(last, forcing.cend());
  t.replace(f0, f1 - f0, scaled);
  const fs::path dir = fs::temp_directory_path() / ("rths_failsafe_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path out = dir / "blade_seed_like_lag3.toml";
  std::ofstream(out) << t;
  return out;
}

// The rotor case: a linear viscous specimen (100 kN s/m, no fluid compliance: the damper the
// DDE prediction linearizes) on the emulated Instron rig, the identified inverse, and a 10 ms
// command delay beyond the predicted critical delay of the lag-3 mode. Once γ = 1 (11 s) a
// 43 Hz oscillation — the lag-3 mode at 12.6/rev = 44.1 Hz — grows and saturates (the rig's
// valve flow bounds it); with the growth watch alone the test "completes". With the default
// watches it stops on failsafe:oscillation (the 42 Hz band edge is 2 × the forcing's 6/rev).
TEST(FailsafeScenarios, RotorLimitCycleOnASeedLikeLagThreeStopsOnOscillation) {
  const fs::path blade = SeedLikeLagThreeBlade();
  const std::vector<std::string> base = {
      "blade.file=\"" + blade.string() + "\"", "damper.model=\"linear_viscous\"", "damper.c_N_s_per_m=100000",
      "numerical_damper.model=\"linear_viscous\"", "numerical_damper.c_N_s_per_m=100000",
      "compensation.extra_delay_ms=10", "identification.duration_s=20"};
  const fs::path file = kSource / "scenarios/rotor_lag_damper_rtds.toml";
  auto growth_only = base;
  for (const char* k : {"failsafe.oscillation=false", "failsafe.tracking_rms_ratio=1e9", "failsafe.tracking_error_mm=1e9"})
    growth_only.push_back(k);
  Outcome blind = RunFile(file, growth_only, {"z", "x"});
  PrintMargins("rotor, growth watch only", blind.summary);
  ASSERT_EQ(blind.summary["stop"]["reason"], "completed");
  EXPECT_LT(blind.summary["stability_prediction"]["critical_delay_s"].get<double>(), 10e-3);
  // The oscillation is there: the last second's interface error, by a DFT written here, peaks
  // near the lag-3 frequency and carries more than 1 mm rms.
  {
    auto z = blind["z"], x = blind["x"];
    const std::size_t n = 1000, i0 = z.size() - n;
    double best = 0, f_best = 0, ms = 0;
    for (std::size_t i = i0; i < z.size(); ++i) ms += (z[i] - x[i]) * (z[i] - x[i]);
    for (int f = 1; f < 100; ++f) {
      std::complex<double> c = 0;
      for (std::size_t i = 0; i < n; ++i)
        c += (z[i0 + i] - x[i0 + i]) * std::polar(1.0, -2 * M_PI * f * static_cast<double>(i) * 1e-3);
      if (std::abs(c) > best) best = std::abs(c), f_best = f;
    }
    std::printf("growth watch only: last second rms(z - x) %.2f mm, spectral peak %.0f Hz\n", std::sqrt(ms / n) * 1e3,
                f_best);
    EXPECT_GT(std::sqrt(ms / n), 1e-3);
    EXPECT_NEAR(f_best, 44.0, 3.0);
  }
  Outcome watched = RunFile(file, base, {"t"});
  PrintMargins("rotor, default watches", watched.summary);
  EXPECT_EQ(watched.summary["stop"]["reason"], "failsafe:oscillation");
  EXPECT_EQ(watched.exit_code, 3);
  const double t_trip = watched.summary["stop"]["time_s"].get<double>();
  EXPECT_GT(t_trip, 11.0);  // after γ = 1: the loop closes through the specimen only then
  EXPECT_LT(t_trip, 16.0);
  // The recording is kept, up to the trip.
  EXPECT_NEAR(watched["t"].back(), t_trip, 1e-9);
  // summary.json instability: the dominant frequency of z − x in the last second before the trip
  // is the lag-3 oscillation (12.6/rev = 44.1 Hz; the DFT above found it in the growth-only run).
  const auto& inst = watched.summary["instability"];
  ASSERT_TRUE(inst.is_object());
  std::printf("instability: %.2f Hz (resolution %.2f Hz), rms(z - x) %.2f mm over %.2f-%.2f s\n",
              inst["frequency_hz"].get<double>(), inst["resolution_hz"].get<double>(),
              inst["error_rms_mm"].get<double>(), inst["from_s"].get<double>(), inst["to_s"].get<double>());
  EXPECT_NEAR(inst["frequency_hz"].get<double>(), 44.1, 3.0);
  EXPECT_NEAR(inst["to_s"].get<double>(), t_trip, 1e-9);
  fs::remove_all(blade.parent_path());
}

// The building case: third-order polynomial extrapolation on the Lehigh emulation chatters the
// MR damper at ±200 kN above the ground motion's band (benchmark_validation_test.cc). With the
// force limit lifted out of reach the chatter runs to the end under the growth watch alone; the
// oscillation watch stops it (force above the 22.75 Hz edge, 2 × El Centro's 99 % bandwidth).
TEST(FailsafeScenarios, CompensatorLimitCycleStopsOnOscillationWithTheForceLimitLifted) {
  const fs::path file = kSource / "scenarios/building_mr_benchmark.toml";
  const std::vector<std::string> base = {"control=\"passive_on\"", "setup=\"lehigh\"",
                                         "lab.lehigh.compensation=\"polynomial\"", "failsafe.force_kN=10000"};
  auto off = base;
  off.push_back("failsafe.oscillation=false");
  Outcome blind = RunFile(file, off);
  PrintMargins("building polynomial, oscillation watch off", blind.summary);
  EXPECT_EQ(blind.summary["stop"]["reason"], "completed");
  Outcome watched = RunFile(file, base, {"t"});
  PrintMargins("building polynomial, default watches", watched.summary);
  EXPECT_EQ(watched.summary["stop"]["reason"], "failsafe:oscillation");
  EXPECT_EQ(watched.exit_code, 3);
  EXPECT_LT(watched.summary["stop"]["time_s"].get<double>(), 5.0);
  EXPECT_GT(watched.summary["failsafe"]["oscillation"]["max_force_fraction"].get<double>(), 0.9);
  // The building's chatter rings above the band edge (that is what tripped): the dominant
  // frequency of x_m − x_t before the trip lies above 22.75 Hz.
  ASSERT_TRUE(watched.summary["instability"].is_object());
  std::printf("building chatter: %.1f Hz\n", watched.summary["instability"]["frequency_hz"].get<double>());
  EXPECT_GT(watched.summary["instability"]["frequency_hz"].get<double>(),
            watched.summary["failsafe"]["oscillation"]["band_hz"].get<double>());
  // Recording kept: up to the trip and through the 0.5 s safe ramp.
  EXPECT_NEAR(watched["t"].back(), watched.summary["stop"]["time_s"].get<double>() + 0.5, 2e-3);
}

}  // namespace failsafe_scenarios_test
}  // namespace rths::scenario
