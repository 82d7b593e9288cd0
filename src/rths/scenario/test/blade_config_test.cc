#include "rths/scenario/blade_config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "rths/core/error.h"
#include "rths/core/testing/files.h"

namespace rths::scenario {
namespace blade_config_test {

namespace fs = std::filesystem;
const std::string kBladeFile = std::string(RTHS_SOURCE_DIR) + "/data/rotor/blade_5b_3p5hz.toml";

std::string ReadAll(const std::string& path) { return testing::ReadTextFile(path); }

// Writes text to a fresh file in the test's temporary directory and returns its path.
std::string WriteTemp(const std::string& name, const std::string& text) {
  return testing::WriteTempFile("rths_blade_config_test", name, text);
}

std::string ErrorOf(const std::string& path) {
  try {
    ReadBladeFile(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(BladeConfig, CommittedFileIsTheBuiltInSet) {
  const structures::RotorBladeParams f = ReadBladeFile(kBladeFile);
  const structures::RotorBladeParams b = structures::RepresentativeBlade5b3p5Hz();
  EXPECT_EQ(f.name, b.name);
  EXPECT_EQ(f.blades, b.blades);
  EXPECT_DOUBLE_EQ(f.rotor_speed, b.rotor_speed);
  EXPECT_EQ(f.beta0, b.beta0);
  EXPECT_EQ(f.zeta0, b.zeta0);
  EXPECT_EQ(f.theta0, b.theta0);
  EXPECT_EQ(f.a1, b.a1);
  EXPECT_EQ(f.b1, b.b1);
  EXPECT_EQ(f.hinge, b.hinge);
  EXPECT_EQ(f.damper_arm, b.damper_arm);
  EXPECT_EQ(f.hub_attachment, b.hub_attachment);
  for (int i = 0; i < structures::kBladeModes; ++i) {
    EXPECT_EQ(f.modes[i].name, b.modes[i].name);
    EXPECT_EQ(f.modes[i].kind, b.modes[i].kind);
    EXPECT_EQ(f.modes[i].frequency_per_rev, b.modes[i].frequency_per_rev);
    EXPECT_EQ(f.modes[i].damping_ratio, b.modes[i].damping_ratio);
    EXPECT_EQ(f.modes[i].inertia, b.modes[i].inertia);
    EXPECT_EQ(f.modes[i].flap_rotation, b.modes[i].flap_rotation);
    EXPECT_EQ(f.modes[i].lag_rotation, b.modes[i].lag_rotation);
    EXPECT_EQ(f.modes[i].twist_rotation, b.modes[i].twist_rotation);
  }
  EXPECT_EQ(f.rf_cos, b.rf_cos);
  EXPECT_EQ(f.rf_sin, b.rf_sin);
  EXPECT_LT((f.root_load_steady - b.root_load_steady).norm(), 1e-9);
  EXPECT_EQ(f.root_load_displacement, b.root_load_displacement);
  EXPECT_EQ(f.root_load_acceleration, b.root_load_acceleration);
}

TEST(BladeConfig, ScenarioTableResolvesTheFileAndForcing) {
  Scenario s;
  s.path = "scenarios/x.toml";
  s.dir = std::string(RTHS_SOURCE_DIR) + "/scenarios";
  toml::table t{{"file", "../data/rotor/blade_5b_3p5hz.toml"}, {"forcing", "small_angle"}};
  BladeConfig c = ReadBladeConfig(s, TableReader(&t, s.path, "blade"));
  EXPECT_EQ(c.forcing, structures::DamperForcing::kSmallAngle);
  EXPECT_EQ(fs::path(c.source).filename(), "blade_5b_3p5hz.toml");
  EXPECT_EQ(c.params.blades, 5);
  BladeConfig d = ReadBladeConfig(s, TableReader(nullptr, s.path, "blade"));
  EXPECT_EQ(d.source, "built-in");
  EXPECT_EQ(d.forcing, structures::DamperForcing::kExact);
}

TEST(BladeConfig, BadInputNamesFileKeyAndValue) {
  Scenario s;
  s.path = "scenarios/x.toml";
  s.dir = "/nonexistent";
  toml::table missing{{"file", "nope.toml"}};
  try {
    ReadBladeConfig(s, TableReader(&missing, s.path, "blade"));
    FAIL() << "missing file accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("blade.file"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos) << e.what();
  }
  toml::table bad_forcing{{"forcing", "approximate"}};
  EXPECT_THROW(ReadBladeConfig(s, TableReader(&bad_forcing, s.path, "blade")), ConfigError);

  const std::string text = ReadAll(kBladeFile);
  // Unknown key in a mode table.
  std::string e = ErrorOf(WriteTemp("unknown.toml", std::regex_replace(text, std::regex("name = \"lag1\""),
                                                                       "name = \"lag1\"\nstifness = 3.0", std::regex_constants::format_first_only)));
  EXPECT_NE(e.find("modes[0].stifness"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
  // A negative inertia.
  e = ErrorOf(WriteTemp("inertia.toml", std::regex_replace(text, std::regex("inertia = 4200.0"), "inertia = -1.0",
                                                           std::regex_constants::format_first_only)));
  EXPECT_NE(e.find("modes[0].inertia"), std::string::npos) << e;
  EXPECT_NE(e.find("-1"), std::string::npos) << e;
  // Seven modes.
  std::string seven = text;
  const auto last = seven.rfind("[[modes]]");
  const auto forcing = seven.find("[rotor_forcing]");
  seven.erase(last, forcing - last);
  e = ErrorOf(WriteTemp("seven.toml", seven));
  EXPECT_NE(e.find("modes"), std::string::npos) << e;
  EXPECT_NE(e.find("7 tables"), std::string::npos) << e;
  // A missing rotor-speed key.
  e = ErrorOf(WriteTemp("speed.toml", std::regex_replace(text, std::regex("rotor_speed_hz = 3.5"), "")));
  EXPECT_NE(e.find("rotor_speed_hz"), std::string::npos) << e;
  EXPECT_NE(e.find("required"), std::string::npos) << e;
  // A syntax error is located.
  e = ErrorOf(WriteTemp("syntax.toml", "blades = [1,\n"));
  EXPECT_NE(e.find("syntax.toml:"), std::string::npos) << e;
}

}  // namespace blade_config_test
}  // namespace rths::scenario
