#include "rths/runtime/journal.h"

#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <thread>

namespace rths::runtime {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  auto dir = fs::temp_directory_path() / ("rths_journal_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

Recording Layout() {
  Recording r;
  r.Add("k", "1", "sample index");
  r.Add("x", "m", "displacement");
  r.Add("f", "N", "force");
  return r;
}

// The deterministic signal of these tests: row k.
std::array<double, 3> Row(std::uint64_t k) {
  const double t = static_cast<double>(k) * 1e-3;
  return {static_cast<double>(k), 0.01 * std::sin(2 * std::numbers::pi * 3.7 * t), 1.0 / 3.0 * t};
}

std::vector<unsigned char> ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void WriteAll(const fs::path& p, const std::vector<unsigned char>& b, std::size_t n) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(n));
}

// An independent reading of the record framing as docs/realtime.md specifies it: 12-byte
// preamble, then records of u32 type, u32 payload_bytes, payload, u32 CRC.
struct RecordRef {
  std::uint32_t type;
  std::size_t begin, end;     // byte range of the whole record
  std::uint32_t samples = 0;  // chunk records: sample_count (payload bytes 8..11)
};
std::vector<RecordRef> Records(const std::vector<unsigned char>& b) {
  std::vector<RecordRef> out;
  std::size_t pos = 12;
  while (pos + 12 <= b.size()) {
    std::uint32_t type, len;
    std::memcpy(&type, &b[pos], 4);
    std::memcpy(&len, &b[pos + 4], 4);
    RecordRef r{type, pos, pos + 12 + len};
    if (type == 2) std::memcpy(&r.samples, &b[pos + 8 + 8], 4);
    out.push_back(r);
    pos = r.end;
  }
  EXPECT_EQ(pos, b.size());
  return out;
}

void ExpectRowsMatch(const Recording& rec, std::uint64_t n) {
  ASSERT_EQ(rec.size(), n);
  for (std::uint64_t k = 0; k < n; ++k) {
    const auto want = Row(k);
    for (int c = 0; c < 3; ++c)
      ASSERT_EQ(rec.data(c)[k], want[c]) << "sample " << k << " channel " << c;
  }
}

// Writes n rows with small chunks and closes the journal.
fs::path WriteJournal(const std::string& name, std::uint64_t n, std::size_t chunk_rows) {
  auto path = TempDir(name) / "signals.journal";
  JournalOptions o;
  o.chunk_rows = chunk_rows;
  JournalWriter w(path.string(), Layout(), {"journal_test", 1000.0, {{"setup", "sim"}}}, o);
  for (std::uint64_t k = 0; k < n; ++k) EXPECT_TRUE(w.Push(Row(k)));
  w.AppendEvent("stop_reason", "completed");
  w.Close();
  return path;
}

TEST(Journal, Crc32MatchesTheStandardCheckValue) {
  const std::string s = "123456789";
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  EXPECT_EQ(Crc32({p, s.size()}), 0xCBF43926u);
  EXPECT_EQ(Crc32({p + 4, 5}, Crc32({p, 4})), 0xCBF43926u);  // continued
  EXPECT_EQ(Crc32({}), 0u);
}

TEST(Journal, RoundTripKeepsEverySampleTheLayoutAndTheEvents) {
  auto path = WriteJournal("roundtrip", 1000, 64);
  auto j = RecoverJournal(path.string());
  ExpectRowsMatch(j.recording, 1000);
  EXPECT_TRUE(j.info.closed_cleanly);
  EXPECT_FALSE(j.info.torn_tail);
  EXPECT_FALSE(j.info.corrupt);
  EXPECT_EQ(j.info.gap_samples, 0u);
  EXPECT_EQ(j.info.ring_overflows, 0u);
  EXPECT_EQ(j.info.valid_bytes, j.info.file_bytes);
  EXPECT_EQ(j.info.file_info.scenario, "journal_test");
  EXPECT_EQ(j.info.file_info.rate_hz, 1000.0);
  EXPECT_EQ(j.info.file_info.attributes.at("setup"), "sim");
  EXPECT_EQ(j.recording.name(2), "f");
  EXPECT_EQ(j.recording.unit(1), "m");
  EXPECT_EQ(j.recording.description(0), "sample index");
  ASSERT_EQ(j.events.size(), 1u);
  EXPECT_EQ(j.events[0].first, "stop_reason");
  EXPECT_EQ(j.events[0].second, "completed");
  // The framing follows the documented layout: header, chunks of ≤ 64 rows, the event, END.
  const auto bytes = ReadAll(path);
  EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + 8), "RTHSJRNL");
  const auto recs = Records(bytes);
  ASSERT_GE(recs.size(), 3u);
  EXPECT_EQ(recs.front().type, 1u);
  EXPECT_EQ(recs.back().type, 4u);
  std::uint64_t total = 0;
  for (const auto& r : recs) {
    if (r.type == 2) {
      EXPECT_LE(r.samples, 64u);
      total += r.samples;
    }
  }
  EXPECT_EQ(total, 1000u);
}

// Truncation at every byte offset of the header, and of the last chunk and everything after it:
// recovery returns exactly the complete chunks before the cut, or (inside the header) a clear
// error naming the file.
TEST(Journal, TruncationAtEveryOffsetKeepsExactlyTheCompleteChunks) {
  auto path = WriteJournal("truncate", 95, 10);
  const auto bytes = ReadAll(path);
  const auto recs = Records(bytes);
  ASSERT_EQ(recs.front().type, 1u);
  std::size_t last_chunk = 0;
  for (std::size_t i = 0; i < recs.size(); ++i)
    if (recs[i].type == 2) last_chunk = i;
  auto cut = path.parent_path() / "cut.journal";

  for (std::size_t n = 0; n < recs.front().end; ++n) {
    WriteAll(cut, bytes, n);
    try {
      RecoverJournal(cut.string());
      ADD_FAILURE() << "no error for a journal cut at byte " << n << " (inside the header)";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(cut.string()), std::string::npos) << e.what();
    }
  }
  for (std::size_t n = recs[last_chunk].begin; n <= bytes.size(); ++n) {
    WriteAll(cut, bytes, n);
    std::uint64_t complete = 0;
    bool boundary = n == 12;
    for (const auto& r : recs) {
      if (r.end <= n) complete += r.samples;
      boundary = boundary || r.end == n;
    }
    auto j = RecoverJournal(cut.string());
    ASSERT_EQ(j.info.samples, complete) << "cut at " << n;
    ExpectRowsMatch(j.recording, complete);
    EXPECT_EQ(j.info.torn_tail, !boundary) << "cut at " << n;
    EXPECT_FALSE(j.info.corrupt);
    EXPECT_EQ(j.info.closed_cleanly, n == bytes.size());
    if (!boundary) {
      EXPECT_NE(j.info.tail_message.find("ends inside"), std::string::npos) << j.info.tail_message;
    }
  }
}

TEST(Journal, ACorruptByteIsCaughtByTheCrc) {
  auto path = WriteJournal("corrupt", 95, 10);
  auto bytes = ReadAll(path);
  const auto recs = Records(bytes);
  // Flip one bit in the rows of the fourth chunk: the three chunks before it are kept.
  std::vector<RecordRef> chunks;
  for (const auto& r : recs)
    if (r.type == 2) chunks.push_back(r);
  ASSERT_GE(chunks.size(), 5u);
  auto bad = bytes;
  bad[chunks[3].begin + 8 + 24 + 13] ^= 0x10;
  auto file = path.parent_path() / "bad.journal";
  WriteAll(file, bad, bad.size());
  auto j = RecoverJournal(file.string());
  const std::uint64_t kept = chunks[0].samples + chunks[1].samples + chunks[2].samples;
  EXPECT_EQ(j.info.samples, kept);
  ExpectRowsMatch(j.recording, kept);
  EXPECT_TRUE(j.info.corrupt);
  EXPECT_FALSE(j.info.torn_tail);
  EXPECT_FALSE(j.info.closed_cleanly);
  EXPECT_EQ(j.info.valid_bytes, chunks[3].begin);
  EXPECT_NE(j.info.tail_message.find("CRC"), std::string::npos) << j.info.tail_message;
  // In the header: nothing can be recovered, and the error says so, naming the file.
  bad = bytes;
  bad[20] ^= 0x01;
  WriteAll(file, bad, bad.size());
  try {
    RecoverJournal(file.string());
    FAIL();
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(file.string()), std::string::npos) << m;
    EXPECT_NE(m.find("CRC"), std::string::npos) << m;
  }
  // Not a journal at all.
  WriteAll(file, std::vector<unsigned char>(64, 'x'), 64);
  EXPECT_THROW(RecoverJournal(file.string()), std::runtime_error);
  EXPECT_THROW(RecoverJournal((path.parent_path() / "missing.journal").string()), std::runtime_error);
}

TEST(Journal, RingOverflowIsCountedAndLeavesNaNGapsAtTheRightSamples) {
  auto path = TempDir("overflow") / "signals.journal";
  JournalOptions o;
  o.ring_rows = 8;
  std::uint64_t stored = 0, overflows = 0;
  {
    JournalWriter w(path.string(), Layout(), {"overflow", 1000.0, {}}, o);
    for (std::uint64_t k = 0; k < 2000; ++k) stored += w.Push(Row(k));
    w.Close();
    overflows = w.ring_overflows();
  }
  ASSERT_GT(overflows, 0u);
  EXPECT_EQ(stored + overflows, 2000u);
  auto j = RecoverJournal(path.string());
  EXPECT_EQ(j.info.ring_overflows, overflows);
  std::uint64_t present = 0;
  for (std::uint64_t k = 0; k < j.recording.size(); ++k) {
    const double v = j.recording.data(0)[k];
    if (std::isnan(v)) continue;
    ++present;
    ASSERT_EQ(v, double(k)) << "sample " << k << " is stored at the wrong index";
    ASSERT_EQ(j.recording.data(1)[k], Row(k)[1]);
  }
  EXPECT_EQ(present, stored);
  EXPECT_EQ(j.info.gap_samples + present, j.info.samples);
  bool event = false;
  for (const auto& [k, v] : j.events) event = event || (k == "ring_overflows" && v == std::to_string(overflows));
  EXPECT_TRUE(event);
}

TEST(Journal, RecordingSinkStreamsCommitsAndRecoveryWritesSignalsH5) {
  auto dir = TempDir("sink");
  Recording rec = Layout();
  rec.Reserve(500);
  {
    JournalWriter w((dir / "signals.journal").string(), rec, {"sink_test", 1000.0, {}});
    rec.AttachSink(&w);
    for (std::uint64_t k = 0; k < 500; ++k) {
      const auto row = Row(k);
      for (int c = 0; c < 3; ++c) rec.Set(c, row[c]);
      rec.Commit();
    }
    w.AppendEvent("stop_reason", "failsafe_trip");
    w.AppendEvent("stop_time_s", "0.5");
    w.Close();
    rec.AttachSink(nullptr);
  }
  const auto h5 = (dir / "signals.h5").string();
  auto info = RecoverToHdf5((dir / "signals.journal").string(), h5);
  EXPECT_EQ(info.samples, 500u);
  auto back = ReadSignalsHdf5(h5);
  ASSERT_EQ(back.size(), 3u);
  for (int c = 0; c < 3; ++c) {
    const auto& v = back[rec.name(c)];
    ASSERT_EQ(v.size(), 500u);
    for (std::size_t k = 0; k < 500; ++k) ASSERT_EQ(v[k], rec.data(c)[k]);
  }
  // Root attributes, read with h5py: the events and the recovery facts.
  std::string cmd = "/usr/bin/python3 -c \"import h5py,sys; a=h5py.File('" + h5 +
                    "').attrs; g=lambda k: a[k].decode() if isinstance(a[k],bytes) else a[k]; "
                    "sys.exit(0 if g('stop_reason')=='failsafe_trip' and g('stop_time_s')=='0.5' "
                    "and g('journal_closed_cleanly')=='true' and g('scenario')=='sink_test' "
                    "and a['rate_hz']==1000.0 else 1)\"";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

TEST(Journal, BadPathAndBadOptionsAreClearErrors) {
  try {
    JournalWriter w("/nonexistent_dir/x/signals.journal", Layout(), {"t", 1.0, {}});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir/x/signals.journal"), std::string::npos);
  }
  // A device that refuses every write: the header write fails at construction.
  if (fs::exists("/dev/full")) {
    try {
      JournalWriter w("/dev/full", Layout(), {"t", 1.0, {}});
      FAIL() << "no error writing to /dev/full";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("/dev/full: cannot write the journal"), std::string::npos)
          << e.what();
    }
  }
  auto path = (TempDir("options") / "signals.journal").string();
  JournalOptions o;
  o.flush_interval_s = 2;
  try {
    JournalWriter w(path, Layout(), {"t", 1.0, {}}, o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("flush_interval_s = 2"), std::string::npos) << e.what();
  }
  o = {};
  o.ring_rows = 1000;
  EXPECT_THROW(JournalWriter(path, Layout(), {"t", 1.0, {}}, o), std::invalid_argument);
}

// kill -9: a child records at 1 kHz through the ring and the writer thread; the parent kills it
// with SIGKILL about 2 s after its first sample. Everything up to the last flush (≤ 0.25 s old)
// must be readable: at least (elapsed − 1 s) · rate samples, each equal to the signal.
TEST(Journal, KillNineLeavesARecoverableJournal) {
  auto dir = TempDir("kill");
  const auto path = (dir / "signals.journal").string();
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    close(fds[0]);
    try {
      JournalWriter w(path, Layout(), {"kill_test", 1000.0, {}});
      timespec next;
      clock_gettime(CLOCK_MONOTONIC, &next);
      for (std::uint64_t k = 0; k < 6000; ++k) {  // 6 s at most; killed long before
        w.Push(Row(k));
        if (k == 0 && write(fds[1], "s", 1) != 1) _exit(4);
        next.tv_nsec += 1'000'000;
        if (next.tv_nsec >= 1'000'000'000) {
          next.tv_nsec -= 1'000'000'000;
          ++next.tv_sec;
        }
        clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
      }
    } catch (...) {
      _exit(3);
    }
    _exit(0);
  }
  close(fds[1]);
  pollfd pfd{fds[0], POLLIN, 0};
  char c = 0;
  const bool started = poll(&pfd, 1, 3000) == 1 && read(fds[0], &c, 1) == 1;
  const auto t_start = std::chrono::steady_clock::now();
  close(fds[0]);
  if (!started) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    FAIL() << "the recording child did not start";
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(2000));
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "child status " << status;

  auto j = RecoverJournal(path);
  std::printf("killed after %.3f s: %llu samples recovered (%llu chunks), torn tail: %s\n", elapsed,
              static_cast<unsigned long long>(j.info.samples),
              static_cast<unsigned long long>(j.info.chunks), j.info.torn_tail ? "yes" : "no");
  EXPECT_FALSE(j.info.closed_cleanly);
  EXPECT_EQ(j.info.gap_samples, 0u);
  EXPECT_GE(static_cast<double>(j.info.samples), (elapsed - 1.0) * 1000.0);
  ExpectRowsMatch(j.recording, j.info.samples);
  // And it becomes an ordinary signals.h5.
  const auto h5 = (dir / "signals.h5").string();
  RecoverToHdf5(path, h5);
  auto back = ReadSignalsHdf5(h5);
  EXPECT_EQ(back["x"].size(), j.info.samples);
}

}  // namespace
}  // namespace rths::runtime
