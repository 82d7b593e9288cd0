#include "rths/inverse/model_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include <unistd.h>

#include "rths/core/error.h"
#include "rths/inverse/test/test_util.h"

namespace rths::inverse {
namespace model_file_test {

using nlohmann::json;

// Per-process names: other worktrees may run the same tests at the same time.
std::string Tmp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_" + name)).string();
}

json ReadBack(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(ModelFile, TfBpnnRoundTripsExactly) {
  const auto m = test::RandomTfBpnn(11);
  const auto path = Tmp("rths_model_rt.json");
  SaveTfBpnnModel(path, m);
  const auto b = LoadTfBpnnModel(path);
  EXPECT_EQ(b.description, m.description);
  EXPECT_EQ(b.time_constant_s, m.time_constant_s);
  EXPECT_EQ(b.delay_s, m.delay_s);
  EXPECT_EQ(b.primary.w1, m.primary.w1);
  EXPECT_EQ(b.primary.b1, m.primary.b1);
  EXPECT_EQ(b.primary.w2, m.primary.w2);
  EXPECT_EQ(b.primary.b2, m.primary.b2);
  EXPECT_EQ(b.f_max.w1, m.f_max.w1);
  EXPECT_EQ(b.f_min.input_max, m.f_min.input_max);
  EXPECT_EQ(b.f_min.output_max, m.f_min.output_max);
  EXPECT_EQ(b.metrics.primary_test_mse_A2, m.metrics.primary_test_mse_A2);
  EXPECT_EQ(ReadBack(path)["version"], kModelFileVersion);
  auto inv = LoadInverseModel(path, 1e-3);
  EXPECT_EQ(inv->name(), "tf_bpnn");
}

TEST(ModelFile, LookupTableRoundTripsExactly) {
  ForceTable t;
  t.velocity = {-0.1, -0.01, 0.01, 0.1};
  t.current = {0, 0.5, 1};
  t.force.resize(4, 3);
  t.force << -300.123456789, -700.1, -1500.0 / 7 - 1000, -60, -450, -900, 60, 450, 900, 300, 700.1, 1500.0 / 7 + 1000;
  const auto path = Tmp("rths_lookup_rt.json");
  SaveLookupTable(path, t, "test table");
  std::string desc;
  const auto b = LoadLookupTable(path, &desc);
  EXPECT_EQ(desc, "test table");
  EXPECT_EQ(b.velocity, t.velocity);
  EXPECT_EQ(b.current, t.current);
  EXPECT_EQ(b.force, t.force);
  EXPECT_EQ(LoadInverseModel(path, 1e-3)->name(), "lookup");
}

// Each corruption of a valid file gives a ConfigError naming the file and the key.
TEST(ModelFile, CorruptOrMismatchedFilesNameTheFileAndKey) {
  const auto good = Tmp("rths_model_good.json");
  SaveTfBpnnModel(good, test::RandomTfBpnn(5));
  struct Case {
    const char* what;
    std::function<void(json&)> edit;
    const char* key;  // expected "key '<key>'" in the message
  };
  const Case cases[] = {
      {"wrong version", [](json& j) { j["version"] = 2; }, "version"},
      {"version as string", [](json& j) { j["version"] = "1"; }, "version"},
      {"wrong format", [](json& j) { j["format"] = "rths.inverse.lookup_table"; }, "format"},
      {"missing key", [](json& j) { j["primary"].erase("b1"); }, "primary.b1"},
      {"missing network", [](json& j) { j.erase("f_min"); }, "f_min"},
      {"missing transfer function", [](json& j) { j["transfer_function"].erase("delay_s"); }, "transfer_function.delay_s"},
      {"NaN weight (written as null)", [](json& j) { j["primary"]["w1"][2][1] = nullptr; }, "primary.w1[2][1]"},
      {"NaN in b1", [](json& j) { j["f_max"]["b1"][0] = nullptr; }, "f_max.b1[0]"},
      {"layer size: w1 row missing", [](json& j) { j["primary"]["w1"].erase(0); }, "primary.w1"},
      {"layer size: w1 column missing", [](json& j) { j["f_max"]["w1"][0].erase(0); }, "f_max.w1[0]"},
      {"layer size: b1", [](json& j) { j["f_min"]["b1"].push_back(0.5); }, "f_min.b1"},
      {"hidden disagrees", [](json& j) { j["primary"]["hidden"] = 7; }, "primary.w1"},
      {"wrong input count", [](json& j) { j["f_max"]["inputs"] = 4; }, "f_max.inputs"},
      {"f_min inputs differ from f_max", [](json& j) { j["f_min"]["inputs"] = 3; }, "f_min.inputs"},
      {"string weight", [](json& j) { j["primary"]["b2"] = "x"; }, "primary.b2"},
      {"unknown key", [](json& j) { j["primary"]["extra"] = 1; }, "primary.extra"},
      {"negative time constant", [](json& j) { j["transfer_function"]["time_constant_s"] = -1; },
       "transfer_function.time_constant_s"},
      {"current range", [](json& j) { j["current_range_A"] = {1, 0}; }, "current_range_A[1]"},
      {"input range", [](json& j) { j["f_min"]["input_max"][0] = -5; }, "f_min.input_max[0]"},
  };
  for (const auto& c : cases) {
    json j = ReadBack(good);
    c.edit(j);
    const auto path = Tmp("rths_model_bad.json");
    WriteText(path, j.dump());
    try {
      LoadTfBpnnModel(path);
      ADD_FAILURE() << c.what << ": no error";
    } catch (const ConfigError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path + ": key '" + c.key + "'"), std::string::npos) << c.what << ": " << msg;
    }
  }
  // Overflowing literal (1e400 parses as infinity), truncated file, missing file.
  std::string text = ReadBack(good).dump();
  const auto path = Tmp("rths_model_bad.json");
  {
    json j = ReadBack(good);
    j["primary"]["b2"] = 12345.678;
    std::string s = j.dump();
    s.replace(s.find("12345.678"), 9, "1e400");
    WriteText(path, s);
    try {
      LoadTfBpnnModel(path);
      ADD_FAILURE() << "1e400 accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(path + ": not valid JSON"), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a ConfigError: " << e.what();
    }
  }
  WriteText(path, text.substr(0, text.size() / 2));
  try {
    LoadTfBpnnModel(path);
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": not valid JSON"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadTfBpnnModel(Tmp("rths_no_such_model.json")), ConfigError);
}

TEST(ModelFile, CorruptLookupTables) {
  ForceTable t;
  t.velocity = {-0.1, 0.1};
  t.current = {0, 1};
  t.force.resize(2, 2);
  t.force << -100, -900, 100, 900;
  const auto good = Tmp("rths_lookup_good.json");
  SaveLookupTable(good, t);
  struct Case {
    std::function<void(json&)> edit;
    const char* key;
  };
  const Case cases[] = {
      {[](json& j) { j["version"] = 0; }, "version"},
      {[](json& j) { j["force_N"][1][1] = nullptr; }, "force_N[1][1]"},
      {[](json& j) { j["force_N"][1][1] = 50; }, "force_N[1]"},  // decreasing in current at v > 0
      {[](json& j) { j["force_N"][0].push_back(3); }, "force_N[0]"},
      {[](json& j) { j["current_A"] = {0.0, 1.0, 2.0}; }, "force_N[0]"},
      {[](json& j) { j["velocity_m_s"] = {0.1, -0.1}; }, "velocity_m_s[1]"},
      {[](json& j) { j.erase("current_A"); }, "current_A"},
  };
  for (const auto& c : cases) {
    json j = ReadBack(good);
    c.edit(j);
    const auto path = Tmp("rths_lookup_bad.json");
    WriteText(path, j.dump());
    try {
      LoadLookupTable(path);
      ADD_FAILURE() << c.key << ": no error";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(path + ": key '" + c.key + "'"), std::string::npos) << e.what();
    }
  }
}

}  // namespace model_file_test
}  // namespace rths::inverse
