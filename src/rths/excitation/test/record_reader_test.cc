#include "rths/excitation/record_reader.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include "rths/core/units.h"
#include "rths/excitation/test/test_util.h"

namespace rths::excitation {
namespace record_reader_test {

using test::CommittedRecord;
using test::ExpectConfigError;
using test::TempDir;
using test::WriteFile;

constexpr double kG = units::kStandardGravity;

GroundMotion Read(const std::string& path, RecordFormat format = RecordFormat::kAuto,
                  double dt = 0.0, AccelUnits units = AccelUnits::kG, double scale = 1.0) {
  RecordSpec spec;
  spec.path = path;
  spec.format = format;
  spec.dt = dt;
  spec.units = units;
  spec.scale = scale;
  return ReadGroundMotion(spec);
}

std::string FixtureDir() { return RTHS_EXCITATION_TEST_DIR "/data"; }

// ---------------------------------------------------------------- good files

TEST(ReadGroundMotion, TwoColumnWithCommentsCommasUnitsAndScale) {
  const auto path = WriteFile("two.txt",
                              "# my record, t [s] a [m/s2]\n"
                              "% another comment\n"
                              "\n"
                              "0.00, 0.5\n"
                              "0.01\t-1.0\r\n"
                              "  0.02   2.5E-1  \n"
                              "# comment in the middle\n"
                              "0.03 , +1.0D+00\n");
  const GroundMotion m =
      Read(path, RecordFormat::kTwoColumn, 0.0, AccelUnits::kMetersPerSecond2, 2.0);
  ASSERT_EQ(m.size(), 4u);
  EXPECT_DOUBLE_EQ(m.accel[0], 1.0);
  EXPECT_DOUBLE_EQ(m.accel[1], -2.0);
  EXPECT_DOUBLE_EQ(m.accel[2], 0.5);
  EXPECT_DOUBLE_EQ(m.accel[3], 2.0);
  EXPECT_DOUBLE_EQ(m.times[3], 0.03);
  EXPECT_NEAR(m.dt, 0.01, 1e-15);
  EXPECT_TRUE(m.uniform());
  EXPECT_DOUBLE_EQ(m.pga, 2.0);  // |-2.0| at 0.01 s comes first
  EXPECT_DOUBLE_EQ(m.pga_time, 0.01);
  EXPECT_NE(m.source.find("my record"), std::string::npos) << m.source;
  EXPECT_NE(m.source.find("two_column"), std::string::npos) << m.source;
}

TEST(ReadGroundMotion, TwoColumnNonUniformAndShiftedStart) {
  const auto path = WriteFile("nonuniform.txt", "5.0 0.1\n5.01 0.2\n5.03 -0.3\n5.06 0.0\n");
  const GroundMotion m = Read(path);  // auto -> two_column, units g
  ASSERT_EQ(m.size(), 4u);
  EXPECT_FALSE(m.uniform());
  EXPECT_EQ(m.dt, 0.0);
  EXPECT_DOUBLE_EQ(m.start_time, 5.0);
  EXPECT_EQ(m.times[0], 0.0);
  EXPECT_NEAR(m.times[2], 0.03, 1e-12);
  EXPECT_NEAR(m.duration(), 0.06, 1e-12);
  EXPECT_DOUBLE_EQ(m.accel[2], -0.3 * kG);
  EXPECT_DOUBLE_EQ(m.pga, 0.3 * kG);
  EXPECT_NEAR(m.pga_time, 0.03, 1e-12);
}

TEST(ReadGroundMotion, OneColumnSeveralValuesPerRowShortLastRow) {
  const auto path = WriteFile("multi.txt", "# header\n1 2 3\n4 5 6\n7 -8\n");
  const GroundMotion m = Read(path, RecordFormat::kOneColumn, 0.01);
  ASSERT_EQ(m.size(), 8u);
  for (int k = 0; k < 8; ++k) {
    EXPECT_DOUBLE_EQ(std::abs(m.accel[k]), (k + 1) * kG);
    EXPECT_DOUBLE_EQ(m.times[k], k * 0.01);  // k * dt, not an accumulated sum
  }
  EXPECT_DOUBLE_EQ(m.pga, 8 * kG);
  EXPECT_DOUBLE_EQ(m.pga_time, 0.07);
}

TEST(ReadGroundMotion, AutoDetectsOneColumn) {
  const auto path = WriteFile("one.txt", "0.1\n-0.2\n0.05\n");
  const GroundMotion m = Read(path, RecordFormat::kAuto, 0.02);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_NEAR(m.duration(), 0.04, 1e-15);
  EXPECT_NE(m.source.find("one_column"), std::string::npos);
}

TEST(ReadGroundMotion, At2BothHeaderForms) {
  for (const char* name : {"fixture_new_form.AT2", "fixture_old_form.at2"}) {
    SCOPED_TRACE(name);
    for (RecordFormat f : {RecordFormat::kAuto, RecordFormat::kAt2}) {
      const GroundMotion m = Read(FixtureDir() + "/" + name, f);
      ASSERT_EQ(m.size(), 12u);
      EXPECT_DOUBLE_EQ(m.dt, 0.005);
      for (int k = 0; k < 11; ++k) {
        EXPECT_NEAR(m.accel[k], (k % 2 == 0 ? 1 : -1) * (k + 1) * 0.01 * kG, 1e-15);
      }
      EXPECT_DOUBLE_EQ(m.accel[11], -0.125 * kG);
      EXPECT_DOUBLE_EQ(m.pga, 0.125 * kG);
      EXPECT_DOUBLE_EQ(m.pga_time, 0.055);
      EXPECT_NE(m.source.find("at2"), std::string::npos);
    }
  }
}

TEST(ReadGroundMotion, At2KeywordsInAnyOrderAndGluedUnit) {
  const auto path = WriteFile("order.AT2",
                              "TITLE\nDATE\nACCELERATION TIME SERIES IN UNITS OF G\n"
                              "DT=.0200SEC NPTS=4\n .1 .2\n .3 -.4\n");
  const GroundMotion m = Read(path);
  ASSERT_EQ(m.size(), 4u);
  EXPECT_DOUBLE_EQ(m.dt, 0.02);
  EXPECT_DOUBLE_EQ(m.pga, 0.4 * kG);
}

TEST(ReadGroundMotion, At2DetectedByContentWithoutExtension) {
  const auto path = WriteFile("noext.dat",
                              "TITLE\nDATE\nACCELERATION TIME SERIES IN UNITS OF G\n"
                              "NPTS=    3, DT=   .0200 SEC\n .1 .2 .3\n");
  const GroundMotion m = Read(path);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_DOUBLE_EQ(m.dt, 0.02);
}

// The three committed El Centro files (data/ground_motions) state the PGA and its time in their
// header line.
struct SharedRecord {
  const char* name;
  double dt;  // one_column only
};

TEST(ReadGroundMotion, CommittedElCentroRecordsMatchTheirHeaders) {
  const std::regex header(R"(dt=([0-9.]+) s, ([0-9]+) pts.*PGA ([0-9.]+) g at ([0-9.]+) s)");
  for (const SharedRecord& r : {SharedRecord{"elcentro_ns_1940.txt", 0.0},
                                SharedRecord{"elcentro_ns_1940_nga_rsn6.txt", 0.01},
                                SharedRecord{"elcentro_ns_1940_peer1559.txt", 0.02}}) {
    SCOPED_TRACE(r.name);
    const std::string path = CommittedRecord(r.name);
    ASSERT_TRUE(std::filesystem::is_regular_file(path));
    const GroundMotion m = Read(path, RecordFormat::kAuto, r.dt);
    std::smatch match;
    ASSERT_TRUE(std::regex_search(m.source, match, header)) << m.source;
    const double dt = std::stod(match[1]);
    const std::size_t points = std::stoul(match[2]);
    const double pga_g = std::stod(match[3]);
    const double pga_time = std::stod(match[4]);
    EXPECT_EQ(m.size(), points);
    EXPECT_NEAR(m.dt, dt, 1e-9);
    EXPECT_NEAR(m.duration(), (points - 1) * dt, 1e-9);
    // The header rounds the PGA to 4 digits.
    EXPECT_NEAR(m.pga / kG, pga_g, 0.5e-4);
    EXPECT_NEAR(m.pga_time, pga_time, 1e-9);
  }
  // The one the benchmark uses, exactly: 0.34873739 g at 2.12 s.
  const GroundMotion m = Read(CommittedRecord("elcentro_ns_1940.txt"));
  EXPECT_DOUBLE_EQ(m.pga, 0.34873739 * kG);
  EXPECT_DOUBLE_EQ(m.times[106], 2.12);
  EXPECT_EQ(m.pga_time, m.times[106]);
}

// ---------------------------------------------------------------- FindDataFile

class DataPathTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* old = std::getenv("RTHS_DATA_PATH");
    had_ = old != nullptr;
    if (had_) old_ = old;
  }
  void TearDown() override {
    if (had_) {
      setenv("RTHS_DATA_PATH", old_.c_str(), 1);
    } else {
      unsetenv("RTHS_DATA_PATH");
    }
  }
  bool had_ = false;
  std::string old_;
};

TEST_F(DataPathTest, SearchOrderScenarioThenCommittedThenEnvThenCwd) {
  namespace fs = std::filesystem;
  const fs::path a = TempDir() / "path_a";
  const fs::path b = TempDir() / "path_b";
  const fs::path scen = TempDir() / "scenario";
  for (const auto& d : {a, b, scen}) fs::create_directories(d);
  std::ofstream(b / "rec.txt") << "0 1\n1 2\n";
  std::ofstream(b / "only_in_env.txt") << "0 1\n1 2\n";
  std::ofstream(scen / "rec.txt") << "0 1\n1 2\n";
  // A decoy of the committed record in a RTHS_DATA_PATH directory: the committed one wins.
  std::ofstream(b / "elcentro_ns_1940.txt") << "0 1\n1 2\n";

  const std::string env = a.string() + "::" + b.string();  // empty entries are ignored
  setenv("RTHS_DATA_PATH", env.c_str(), 1);
  // 1. The scenario's folder first.
  EXPECT_EQ(FindDataFile("rec.txt", scen.string()), scen / "rec.txt");
  // 2. Then the committed records of the source tree.
  const fs::path committed = fs::path(RTHS_SOURCE_DIR) / "data" / "ground_motions";
  EXPECT_TRUE(fs::equivalent(BundledRecordDir(), committed)) << BundledRecordDir();
  EXPECT_TRUE(fs::equivalent(FindDataFile("elcentro_ns_1940.txt", scen.string()),
                             committed / "elcentro_ns_1940.txt"));
  // 3. Then RTHS_DATA_PATH, in its order.
  EXPECT_EQ(FindDataFile("rec.txt", ""), b / "rec.txt");
  EXPECT_EQ(FindDataFile("only_in_env.txt", scen.string()), b / "only_in_env.txt");
  // Absolute path is taken as is.
  EXPECT_EQ(FindDataFile((b / "rec.txt").string(), scen.string()), b / "rec.txt");
  // 4. The current directory comes last.
  unsetenv("RTHS_DATA_PATH");
  const fs::path cwd = fs::current_path();
  fs::current_path(scen);
  const fs::path found = FindDataFile("rec.txt", "");
  fs::current_path(cwd);
  EXPECT_TRUE(fs::equivalent(found, scen / "rec.txt"));
}

TEST_F(DataPathTest, MissingFileListsEveryPlaceLookedInOrder) {
  const std::string env = (TempDir() / "p1").string() + ":" + (TempDir() / "p2").string();
  setenv("RTHS_DATA_PATH", env.c_str(), 1);
  const std::string scen = (TempDir() / "scen").string();
  const std::vector<std::string> places = {
      scen + "/nothere.txt", std::string(RTHS_SOURCE_DIR) + "/data/ground_motions/nothere.txt",
      (TempDir() / "p1" / "nothere.txt").string(), (TempDir() / "p2" / "nothere.txt").string(),
      (std::filesystem::current_path() / "nothere.txt").string()};
  try {
    FindDataFile("nothere.txt", scen);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("\"nothere.txt\""), std::string::npos) << what;
    EXPECT_NE(what.find("not found"), std::string::npos) << what;
    std::size_t at = 0;
    for (const std::string& p : places) {
      const std::size_t pos = what.find(p, at);
      EXPECT_NE(pos, std::string::npos) << "\"" << p << "\" missing or out of order in: " << what;
      if (pos != std::string::npos) at = pos + p.size();
    }
  }
  ExpectConfigError([&] { Read("/definitely/not/here.txt"); },
                    {"/definitely/not/here.txt", "not found"});
}

// ---------------------------------------------------------------- errors

TEST(ReadGroundMotionErrors, EmptyFile) {
  const auto path = WriteFile("empty.txt", "");
  ExpectConfigError([&] { Read(path); }, {path, "empty file"});
}

TEST(ReadGroundMotionErrors, OnlyComments) {
  const auto path = WriteFile("comments.txt", "# nothing\n\n% here\n");
  ExpectConfigError([&] { Read(path, RecordFormat::kTwoColumn); }, {path, "empty file"});
  ExpectConfigError([&] { Read(path); }, {path, "empty file"});
}

TEST(ReadGroundMotionErrors, NanValue) {
  const auto path = WriteFile("nan.txt", "0 1\n0.01 nan\n0.02 3\n");
  ExpectConfigError([&] { Read(path); }, {path + ":2", "\"0.01 nan\"", "non-finite"});
}

TEST(ReadGroundMotionErrors, InfValueOneColumnAndOverflow) {
  const auto path = WriteFile("inf.txt", "1\n2\n-inf\n");
  ExpectConfigError([&] { Read(path, RecordFormat::kOneColumn, 0.01); },
                    {path + ":3", "\"-inf\"", "non-finite"});
  const auto big = WriteFile("big.txt", "1\n1e400\n");
  ExpectConfigError([&] { Read(big, RecordFormat::kOneColumn, 0.01); },
                    {big + ":2", "1e400", "non-finite"});
}

TEST(ReadGroundMotionErrors, NonNumericToken) {
  const auto path = WriteFile("word.txt", "0 1\n0.01 1.2x\n");
  ExpectConfigError([&] { Read(path); }, {path + ":2", "non-numeric token \"1.2x\"", "allowed"});
}

TEST(ReadGroundMotionErrors, TextHeaderWithoutCommentMark) {
  const auto path = WriteFile("header.txt", "time accel\n0 1\n0.01 2\n");
  ExpectConfigError([&] { Read(path, RecordFormat::kTwoColumn); },
                    {path + ":1", "\"time accel\"", "non-numeric token \"time\""});
  ExpectConfigError([&] { Read(path); }, {path + ":1", "non-numeric"});
}

TEST(ReadGroundMotionErrors, NonIncreasingTime) {
  const auto equal = WriteFile("equal.txt", "0 1\n0.01 2\n0.01 3\n");
  ExpectConfigError([&] { Read(equal); }, {equal + ":3", "\"0.01 3\"", "non-increasing time"});
  const auto back = WriteFile("back.txt", "0 1\n0.02 2\n0.01 3\n");
  ExpectConfigError([&] { Read(back); }, {back + ":3", "non-increasing time"});
}

TEST(ReadGroundMotionErrors, NegativeOrZeroDt) {
  const auto path = WriteFile("dt.txt", "1\n2\n3\n");
  ExpectConfigError([&] { Read(path, RecordFormat::kOneColumn, -0.01); },
                    {path, "'dt' = -0.01", "negative or zero dt"});
  ExpectConfigError([&] { Read(path, RecordFormat::kOneColumn, 0.0); },
                    {path, "'dt' = 0", "negative or zero dt"});
  ExpectConfigError([&] { Read(path, RecordFormat::kAuto, 0.0); }, {"negative or zero dt"});
  const auto at2 = WriteFile("dt0.AT2",
                             "T\nD\nACCELERATION TIME SERIES IN UNITS OF G\n"
                             "NPTS=    3, DT=   .0000 SEC\n .1 .2 .3\n");
  ExpectConfigError([&] { Read(at2); }, {at2 + ":4", "negative or zero DT"});
  const auto at2neg = WriteFile("dtneg.AT2",
                                "T\nD\nACCELERATION TIME SERIES IN UNITS OF G\n"
                                "    3   -.0100   NPTS, DT\n .1 .2 .3\n");
  ExpectConfigError([&] { Read(at2neg); }, {at2neg + ":4", "negative or zero DT"});
}

TEST(ReadGroundMotionErrors, DtGivenForAFormatWithItsOwnTime) {
  const auto path = WriteFile("owntime.txt", "0 1\n0.01 2\n");
  ExpectConfigError([&] { Read(path, RecordFormat::kTwoColumn, 0.01); },
                    {"'dt' = 0.01", "carries its own time step"});
}

TEST(ReadGroundMotionErrors, TruncatedAt2) {
  const auto path = WriteFile("short.AT2",
                              "T\nD\nACCELERATION TIME SERIES IN UNITS OF G\n"
                              "NPTS=    7, DT=   .0100 SEC\n .1 .2 .3 .4 .5\n .6\n");
  ExpectConfigError([&] { Read(path); },
                    {path + ":6", "\" .6\"", "truncated AT2 record: 6 value(s)", "NPTS= 7"});
  const auto header_only = WriteFile("hdr.AT2", "T\nD\nACCELERATION TIME SERIES IN UNITS OF G\n");
  ExpectConfigError([&] { Read(header_only); }, {header_only + ":3", "truncated AT2 header"});
}

TEST(ReadGroundMotionErrors, At2MoreValuesThanNpts) {
  const auto path = WriteFile("long.AT2",
                              "T\nD\nACCELERATION TIME SERIES IN UNITS OF G\n"
                              "NPTS=    3, DT=   .0100 SEC\n .1 .2\n .3 .4\n");
  ExpectConfigError([&] { Read(path); }, {path + ":6", "more values than", "NPTS= 3"});
}

TEST(ReadGroundMotionErrors, At2BadHeaderLines) {
  const auto units = WriteFile("units.AT2",
                               "T\nD\nACCELERATION TIME SERIES IN UNITS OF CM/S/S\n"
                               "NPTS=    3, DT=   .0100 SEC\n .1 .2 .3\n");
  ExpectConfigError([&] { Read(units); }, {units + ":3", "CM/S/S", "UNITS OF G"});
  const auto line4 = WriteFile("line4.AT2",
                               "T\nD\nACCELERATION TIME SERIES IN UNITS OF G\n"
                               "POINTS 3 STEP .01\n .1 .2 .3\n");
  ExpectConfigError([&] { Read(line4); }, {line4 + ":4", "\"POINTS 3 STEP .01\"", "NPTS and DT"});
  const auto npts = WriteFile("npts.AT2",
                              "T\nD\nACCELERATION TIME SERIES IN UNITS OF G\n"
                              "NPTS=  3.5, DT=   .0100 SEC\n .1 .2 .3\n");
  ExpectConfigError([&] { Read(npts); }, {npts + ":4", "not a positive integer"});
  const auto bad_value = WriteFile("badval.AT2",
                                   "T\nD\nACCELERATION TIME SERIES IN UNITS OF G\n"
                                   "NPTS=    3, DT=   .0100 SEC\n .1 xx .3\n");
  ExpectConfigError([&] { Read(bad_value); }, {bad_value + ":5", "non-numeric token \"xx\""});
  // An AT2 record is in g; asking for m/s2 is a contradiction.
  ExpectConfigError(
      [&] {
        Read(FixtureDir() + "/fixture_new_form.AT2", RecordFormat::kAt2, 0.0,
             AccelUnits::kMetersPerSecond2);
      },
      {"'units' = m/s2", "units of g"});
}

TEST(ReadGroundMotionErrors, InconsistentColumnCount) {
  const auto three = WriteFile("three.txt", "0 1\n0.01 2 9\n0.02 3\n");
  ExpectConfigError([&] { Read(three); },
                    {three + ":2", "\"0.01 2 9\"", "inconsistent column count: 3 value(s)"});
  const auto one = WriteFile("onecol.txt", "0 1\n0.01\n");
  ExpectConfigError([&] { Read(one, RecordFormat::kTwoColumn); },
                    {one + ":2", "inconsistent column count: 1 value(s)"});
  const auto ragged = WriteFile("ragged.txt", "1 2 3\n4 5\n6 7 8\n");
  ExpectConfigError([&] { Read(ragged, RecordFormat::kOneColumn, 0.01); },
                    {ragged + ":2", "\"4 5\"", "inconsistent column count", "only the last row"});
  const auto wider = WriteFile("wider.txt", "1 2\n4 5 6\n");
  ExpectConfigError([&] { Read(wider, RecordFormat::kOneColumn, 0.01); },
                    {wider + ":2", "inconsistent column count: 3"});
  const auto wide = WriteFile("wide.txt", "1 2 3\n4 5 6\n");
  ExpectConfigError([&] { Read(wide, RecordFormat::kAuto, 0.01); },
                    {wide + ":1", "cannot tell the format", "one_column"});
}

TEST(ReadGroundMotionErrors, SingleSampleAndBadScale) {
  const auto single = WriteFile("single.txt", "0 1\n");
  ExpectConfigError([&] { Read(single); }, {single, "only 1 sample"});
  const auto ok = WriteFile("ok.txt", "0 1\n0.01 2\n");
  ExpectConfigError([&] { Read(ok, RecordFormat::kAuto, 0.0, AccelUnits::kG, 0.0); },
                    {"'scale' = 0", "finite and non-zero"});
  ExpectConfigError([&] { Read(ok, RecordFormat::kAuto, 0.0, AccelUnits::kG, NAN); },
                    {"'scale' = nan"});
}

TEST(ReadGroundMotionErrors, UnknownFormatAndUnitsNames) {
  EXPECT_EQ(ParseRecordFormat("at2"), RecordFormat::kAt2);
  EXPECT_EQ(ParseRecordFormat("two_column"), RecordFormat::kTwoColumn);
  EXPECT_EQ(ParseAccelUnits("m/s2"), AccelUnits::kMetersPerSecond2);
  EXPECT_EQ(ParseAccelUnits("g"), AccelUnits::kG);
  ExpectConfigError([] { ParseRecordFormat("csv", "s.toml"); },
                    {"s.toml", "'format' = \"csv\"", "auto, two_column, one_column, at2"});
  ExpectConfigError([] { ParseAccelUnits("cm/s2", "s.toml"); },
                    {"s.toml", "'units' = \"cm/s2\"", "g, m/s2"});
}

}  // namespace record_reader_test
}  // namespace rths::excitation
