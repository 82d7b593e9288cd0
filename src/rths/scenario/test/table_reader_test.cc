#include "rths/scenario/table_reader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "rths/core/error.h"
#include "rths/scenario/scenario.h"

namespace rths::scenario {
namespace table_reader_test {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(TableReader, ReadsTypedValuesAndRejectsUnknownKeys) {
  toml::table t = toml::parse("rate_hz = 1024\nname = \"b\"\n[damper]\nsubsteps = 4\ntypo = 1\n");
  TableReader r(&t, "s.toml", "");
  EXPECT_EQ(r.Number("rate_hz", 1000, 1, 1e5), 1024.0);
  EXPECT_EQ(r.String("name", ""), "b");
  auto d = r.Sub("damper");
  EXPECT_EQ(d.Integer("substeps", 1, 1, 100), 4);
  r.CheckUnknown();
  std::string m = ErrorOf([&] { d.CheckUnknown(); });
  EXPECT_NE(m.find("s.toml: key 'damper.typo' = 1: unknown key; allowed: substeps"), std::string::npos) << m;
}

TEST(TableReader, ErrorsNameFileKeyValueAndAllowed) {
  toml::table t = toml::parse(
      "control = \"foo\"\nrate_hz = -5\nsub = 2.5\nflag = 1\nx = nan\narr = [1, \"a\"]\n");
  TableReader r(&t, "s.toml", "");
  EXPECT_EQ(ErrorOf([&] { r.String("control", "", {"a", "b"}); }),
            "s.toml: key 'control' = \"foo\": unknown value; allowed: a, b");
  EXPECT_EQ(ErrorOf([&] { r.Number("rate_hz", 1, 1, 1e5); }),
            "s.toml: key 'rate_hz' = -5: out of range: must be in [1, 100000]");
  EXPECT_NE(ErrorOf([&] { r.Integer("sub", 1, 1, 10); }).find("must be an integer"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { r.Bool("flag", false); }).find("must be true or false"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { r.Number("x", 0, -1, 1); }).find("finite"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { r.NumberArray("arr"); }).find("array of numbers"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { r.String("rate_hz", ""); }).find("must be a string"), std::string::npos);
}

TEST(ApplyOverride, ParsesValuesAsTomlAndBareWordsAsStrings) {
  toml::table t = toml::parse("control = \"passive_off\"\n[damper]\nsubsteps = 1\n");
  ApplyOverride(t, "rate_hz=4096", "cli");
  ApplyOverride(t, "control=passive_on", "cli");
  ApplyOverride(t, "x=[1,2]", "cli");
  ApplyOverride(t, "damper.substeps=8", "cli");
  ApplyOverride(t, "new.table.key=\"s\"", "cli");
  EXPECT_EQ(t["rate_hz"].value<int64_t>(), 4096);
  EXPECT_EQ(t["control"].value<std::string>(), "passive_on");
  EXPECT_EQ(t["x"].as_array()->size(), 2u);
  EXPECT_EQ(t["damper"]["substeps"].value<int64_t>(), 8);
  EXPECT_EQ(t["new"]["table"]["key"].value<std::string>(), "s");
  EXPECT_THROW(ApplyOverride(t, "novalue", "cli"), ConfigError);
  EXPECT_THROW(ApplyOverride(t, "control.x=1", "cli"), ConfigError);
}

TEST(LoadScenario, SyntaxErrorsGiveLineAndColumn) {
  auto p = std::filesystem::temp_directory_path() / "rths_bad_syntax.toml";
  std::ofstream(p) << "a = 1\nb = = 2\n";
  std::string m = ErrorOf([&] { LoadScenario(p.string()); });
  EXPECT_NE(m.find(p.string() + ":2:"), std::string::npos) << m;
  EXPECT_NE(m.find("TOML syntax error"), std::string::npos) << m;
  EXPECT_NE(ErrorOf([&] { LoadScenario("/no/such/file.toml"); }).find("/no/such/file.toml: scenario file not found"), std::string::npos);
}

}  // namespace table_reader_test
}  // namespace rths::scenario
