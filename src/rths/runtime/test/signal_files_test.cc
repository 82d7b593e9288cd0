#include "rths/runtime/signal_files.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace rths::runtime {
namespace {

Recording MakeRecording() {
  Recording r;
  auto t = r.Add("t", "s", "time");
  auto x = r.Add("x1", "m", "floor 1");
  r.Reserve(5);
  for (int k = 0; k < 5; ++k) {
    r.Set(t, k * 0.1);
    r.Set(x, 1.0 / 3.0 * k);
    r.Commit();
  }
  return r;
}

TEST(SignalFiles, Hdf5RoundTripsEveryChannelExactly) {
  auto dir = std::filesystem::temp_directory_path() / "rths_sigfile_test";
  std::filesystem::create_directories(dir);
  auto path = (dir / "signals.h5").string();
  Recording r = MakeRecording();
  WriteSignalsHdf5(path, r, {"unit_test", 10.0, {{"stop_reason", "completed"}}});
  auto back = ReadSignalsHdf5(path);
  ASSERT_EQ(back.size(), 2u);
  ASSERT_EQ(back["x1"].size(), 5u);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(back["x1"][k], 1.0 / 3.0 * k);
  // h5py reads it too (the plotting tools use h5py).
  std::string cmd = "/usr/bin/python3 -c \"import h5py,sys; f=h5py.File('" + path +
                    "'); d=f['signals/x1']; sys.exit(0 if d.attrs['unit']==('m' if "
                    "isinstance(d.attrs['unit'],str) else b'm') and f.attrs['rate_hz']==10.0 and "
                    "len(d)==5 else 1)\"";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

TEST(SignalFiles, CsvHasHeaderWithUnitsAndFullPrecision) {
  auto path = (std::filesystem::temp_directory_path() / "rths_sigfile_test.csv").string();
  WriteSignalsCsv(path, MakeRecording());
  std::ifstream in(path);
  std::string header, row;
  std::getline(in, header);
  EXPECT_EQ(header, "t [s],x1 [m]");
  for (int i = 0; i < 2; ++i) std::getline(in, row);
  EXPECT_EQ(std::stod(row.substr(row.find(',') + 1)), 1.0 / 3.0);
}

TEST(SignalFiles, UnwritablePathIsAClearError) {
  Recording r = MakeRecording();
  try {
    WriteSignalsHdf5("/nonexistent_dir/x/signals.h5", r, {"t", 1.0, {}});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir/x/signals.h5"), std::string::npos);
  }
}

// A rewritten run file is a new file, not the old one truncated in place (RemoveOldRunFile): a
// hard link to the previous result keeps the previous bytes, a symbolic link is written through
// and stays a link, and a path that is a directory is left alone (the write then fails).
TEST(SignalFiles, RewritingReplacesTheOldFileWithoutTruncatingIt) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "rths_sigfile_replace_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string h5 = (dir / "signals.h5").string(), csv = (dir / "signals.csv").string();
  Recording r = MakeRecording();
  WriteSignalsHdf5(h5, r, {"first", 10.0, {}});
  WriteSignalsCsv(csv, r);
  fs::create_hard_link(h5, dir / "kept.h5");
  fs::create_hard_link(csv, dir / "kept.csv");
  const auto h5_size = fs::file_size(h5), csv_size = fs::file_size(csv);

  Recording longer;
  auto t = longer.Add("t", "s", "time");
  longer.Reserve(50);
  for (int k = 0; k < 50; ++k) {
    longer.Set(t, k * 0.5);
    longer.Commit();
  }
  WriteSignalsHdf5(h5, longer, {"second", 2.0, {}});
  WriteSignalsCsv(csv, longer);
  EXPECT_EQ(ReadSignalsHdf5(h5).at("t").size(), 50u);
  EXPECT_EQ(ReadSignalsHdf5((dir / "kept.h5").string()).at("x1").size(), 5u);
  EXPECT_EQ(fs::file_size(dir / "kept.h5"), h5_size);
  EXPECT_EQ(fs::file_size(dir / "kept.csv"), csv_size);
  EXPECT_EQ(fs::hard_link_count(h5), 1u);

  // Through a symbolic link: the link stays, its target is written.
  fs::create_symlink(dir / "kept.csv", dir / "link.csv");
  WriteSignalsCsv((dir / "link.csv").string(), longer);
  EXPECT_TRUE(fs::is_symlink(dir / "link.csv"));
  EXPECT_GT(fs::file_size(dir / "kept.csv"), csv_size);

  // A directory in the file's place is not removed.
  fs::create_directories(dir / "taken.h5");
  RemoveOldRunFile((dir / "taken.h5").string());
  EXPECT_TRUE(fs::is_directory(dir / "taken.h5"));
  EXPECT_THROW(WriteSignalsHdf5((dir / "taken.h5").string(), longer, {"third", 2.0, {}}), std::runtime_error);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rths::runtime
