// The kinds registry (scenario/kinds.h): every entry is complete and consistent with the run
// modes, every shipped scenario is claimed by the kind it names, and the front ends' refusals
// name the kinds the registry gives them.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "rths/core/error.h"
#include "rths/scenario/kinds.h"
#include "rths/scenario/run.h"
#include "rths/scenario/scenario.h"

namespace rths::scenario {
namespace kinds_test {

namespace fs = std::filesystem;
const fs::path kSource = RTHS_SOURCE_DIR;

TEST(Kinds, EveryEntryIsCompleteAndItsModesAreRunModes) {
  std::set<std::string> names;
  for (const Kind& k : Kinds()) {
    EXPECT_TRUE(names.insert(k.name).second) << k.name << " appears twice";
    EXPECT_TRUE(k.matches && k.run && k.format_summary) << k.name;
    ASSERT_FALSE(k.modes.empty()) << k.name;
    EXPECT_EQ(k.modes.front(), "virtual") << k.name;
    for (const std::string& m : k.modes)
      EXPECT_NE(std::find(RunModes().begin(), RunModes().end(), m), RunModes().end()) << k.name << ": " << m;
    // A kind that runs against `rths lab` has a lab side for `rths lab` to serve.
    EXPECT_EQ(RunsIn(k, "lab"), k.lab_rig != nullptr) << k.name;
    EXPECT_FALSE(k.table && !k.table_columns.empty()) << k.name << ": two table layouts";
    EXPECT_EQ(FindKind(k.name), &k);
  }
  EXPECT_EQ(FindKind("no_such_kind"), nullptr);
  // The last entry takes what no other claims: a scenario without a kind.
  Scenario bare;
  EXPECT_EQ(&KindOf(bare), &Kinds().back());
  EXPECT_EQ(Kinds().back().name, "hybrid");
}

TEST(Kinds, EveryShippedScenarioIsClaimedByTheKindItNames) {
  int n = 0;
  for (const auto& entry : fs::directory_iterator(kSource / "scenarios")) {
    if (entry.path().extension() != ".toml") continue;
    std::stringstream text;
    text << std::ifstream(entry.path()).rdbuf();
    if (std::regex_search(text.str(), std::regex(R"(^scenario\s*=)", std::regex::multiline))) continue;  // a sweep
    const Scenario s = LoadScenario(entry.path().string());
    EXPECT_EQ(KindOf(s).name, s.root["kind"].value_or(std::string("hybrid"))) << entry.path();
    ++n;
  }
  EXPECT_GE(n, 8);
}

TEST(Kinds, DescriptionsListTheKindsThatHaveIt) {
  EXPECT_EQ(DescribeKinds([](const Kind& k) { return k.live_view; }),
            "hybrid-test scenarios (the building benchmark and others without a kind) and kinds characterization, rotor_rtds and "
            "rail_hil");
  EXPECT_EQ(DescribeKinds([](const Kind& k) { return k.sweep_analysis; }), "kind rotor_steady_state");
  EXPECT_EQ(KindNames([](const Kind& k) { return k.stability != nullptr; }), "rotor_rtds, rotor_steady_state");
  EXPECT_EQ(DescribeKinds([](const Kind&) { return false; }), "");
}

// A mode the kind does not run in is refused before anything runs, naming the kind's modes and
// the kinds that do run in it.
TEST(Kinds, RunScenarioRefusesAModeTheKindDoesNotRunIn) {
  const Scenario s = LoadScenario((kSource / "scenarios/rotor_semi_active_sweep.toml").string());
  RunOptions o;
  o.mode = "realtime";
  try {
    RunScenario(s, o);
    FAIL() << "a rotor steady state ran in realtime mode";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'kind'"), std::string::npos) << m;
    EXPECT_NE(m.find("kinds characterization, rotor_rtds and rail_hil"), std::string::npos) << m;
    EXPECT_NE(m.find("this kind runs in virtual mode"), std::string::npos) << m;
  }
}

}  // namespace kinds_test
}  // namespace rths::scenario
