// rths runtime: crash-safe recording — an append-only journal written while the test runs, and
// its recovery into signals.h5.
//
// The step thread hands each committed row to a JournalWriter (a RecordingSink attached to the
// run's Recording, or Push directly): the row goes into a lock-free SPSC ring (spsc_ring.h); the
// writer's own thread drains the ring into chunks and appends them to `signals.journal` with
// write(2). A row reaches the kernel at most flush_interval_s after it was pushed, so a kill -9
// (or any crash of the process) loses at most the last flush_interval_s of samples; with
// `fdatasync` the data also survive a power cut (at the cost of a disk flush per write on the
// writer thread, never on the step thread).
//
// File format (docs/realtime.md has it byte by byte). All integers little-endian, doubles
// IEEE 754 binary64 little-endian, strings u32 length + UTF-8 bytes (no terminator):
//   preamble  "RTHSJRNL" (8 bytes), u32 version = 1
//   records   u32 type, u32 payload_bytes, payload, u32 CRC-32 of (type, payload_bytes, payload)
//     type 1 HEADER  (first record, once): str scenario, f64 rate_hz, u32 channel_count,
//                    channel_count × (str name, str unit, str description),
//                    u32 attribute_count, attribute_count × (str key, str value)
//     type 2 CHUNK   u64 first_sample, u32 sample_count, u32 channel_count,
//                    u64 ring_overflows (cumulative, when the chunk was written),
//                    sample_count × channel_count f64 (row-major: sample by sample)
//     type 3 EVENT   str key, str value                           (AppendEvent, e.g. stop_reason)
//     type 4 END     u64 samples_written, u64 ring_overflows      (clean close; absent after a crash)
// CRC-32 is the IEEE 802.3 / zlib one (reflected polynomial 0xEDB88320, init and final xor
// 0xFFFFFFFF; CRC of "123456789" = 0xCBF43926).
//
// Recovery reads records in order and stops at the first one that is incomplete (a torn tail:
// the process died inside a write) or whose CRC does not match (corruption); everything before
// it is kept. Samples are indexed by their sample number: rows lost to a ring overflow leave a
// gap, which recovery fills with NaN and counts (so that time = index / rate stays true).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "rths/core/recording.h"
#include "rths/runtime/signal_files.h"
#include "rths/runtime/spsc_ring.h"
#include "rths/runtime/telemetry.h"

namespace rths::runtime {

// CRC-32 (IEEE 802.3 / zlib); `crc` continues a previous value (0 to start).
std::uint32_t Crc32(std::span<const unsigned char> bytes, std::uint32_t crc = 0) noexcept;

struct JournalOptions {
  double flush_interval_s = 0.25;  // (0, 1]: a pushed row is written at most this much later
  std::size_t ring_rows = 1 << 14; // power of two; at 10 kHz, 1.6 s of slack for the writer
  std::size_t chunk_rows = 4096;   // most rows per chunk record
  bool fdatasync = false;          // fdatasync(2) after each write (power-cut safety)
  // Also hands every drained row to this consumer, on the writer thread (telemetry.h: the
  // dashboard's feed); not owned, must outlive the writer. Null: none.
  RowConsumer* forward = nullptr;
};

class JournalWriter final : public RecordingSink {
 public:
  // Creates (truncates) `path`, writes the preamble and the header with the channels of
  // `layout` (names, units, descriptions, in channel order) and `info`, and starts the writer
  // thread. Throws std::runtime_error naming the path (cannot create, cannot write) and
  // std::invalid_argument for bad options (naming the option and value).
  JournalWriter(std::string path, const Recording& layout, const SignalFileInfo& info,
                JournalOptions options = {});
  ~JournalWriter() override;  // Close(), errors swallowed
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;

  // Step thread (the single producer): pushes one row of channel_count values. Never blocks or
  // allocates; returns false when the ring is full (the row is dropped and counted).
  bool Push(std::span<const double> row) noexcept { return ring_.TryPush(row); }
  void OnCommit(std::span<const double> row) noexcept override { ring_.TryPush(row); }

  // Any non-real-time thread: appends an EVENT record (written by the writer thread, in order
  // with the chunks, at the next flush — forced now).
  void AppendEvent(std::string key, std::string value);

  // Drains the ring, writes the remaining chunks, an EVENT ring_overflows (when any) and the END
  // record, and closes the file. Throws std::runtime_error naming the file when a write failed
  // (at any time during the run). Idempotent.
  void Close();

  const std::string& path() const { return path_; }
  std::uint64_t ring_overflows() const noexcept { return ring_.overflows(); }
  // Rows waiting in the ring (approximate outside the producer) and its capacity.
  std::size_t ring_backlog() const noexcept { return ring_.size_approx(); }
  std::size_t ring_capacity() const noexcept { return ring_.capacity(); }
  // Samples written to the file so far (writer thread's count; any thread).
  std::uint64_t samples_written() const noexcept {
    return samples_written_.load(std::memory_order_relaxed);
  }
  std::size_t channel_count() const noexcept { return ring_.channel_count(); }

 private:
  void WriterLoop();
  bool Drain(std::size_t max_rows);  // ring → chunk buffer; true when rows were taken
  void EmitChunk();
  void AppendRecord(std::uint32_t type, std::span<const unsigned char> payload);
  void WriteOut();  // write(2) the pending bytes

  std::string path_;
  JournalOptions options_;
  int fd_ = -1;
  SpscRing ring_;
  // Writer thread state.
  std::vector<double> chunk_;  // chunk_rows × channels
  std::uint64_t chunk_first_ = 0;
  std::size_t chunk_count_ = 0;
  std::uint64_t pending_samples_ = 0;  // samples in out_
  std::vector<unsigned char> out_;  // serialized records not yet written
  std::vector<unsigned char> scratch_;
  std::atomic<std::uint64_t> samples_written_{0};
  // Shared with other threads.
  std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<std::pair<std::string, std::string>> events_;  // guarded by mutex_
  bool stop_ = false;                                         // guarded by mutex_
  std::string error_;                                         // guarded by mutex_
  bool closed_ = false;
  std::thread thread_;
};

struct JournalRecoveryInfo {
  std::string path;
  SignalFileInfo file_info;       // scenario, rate_hz, header attributes
  std::uint64_t samples = 0;      // rows in the recovered Recording (gaps included)
  std::uint64_t chunks = 0;       // valid chunk records
  std::uint64_t gap_samples = 0;  // samples missing between chunks (ring overflow), NaN-filled
  std::uint64_t ring_overflows = 0;  // last count the journal holds
  bool closed_cleanly = false;       // the END record was found
  bool torn_tail = false;            // the file ends inside a record (it was dropped)
  bool corrupt = false;              // a complete record failed its CRC (it and the rest dropped)
  std::uint64_t valid_bytes = 0;     // bytes up to the end of the last valid record
  std::uint64_t file_bytes = 0;
  std::string tail_message;          // what was dropped and why (empty when nothing was)
};

struct RecoveredJournal {
  Recording recording;
  JournalRecoveryInfo info;
  std::vector<std::pair<std::string, std::string>> events;  // in file order
};

// Reads a journal. Throws std::runtime_error naming the file when it cannot be read or its
// preamble/header is missing, truncated or corrupt (nothing can be recovered then).
RecoveredJournal RecoverJournal(const std::string& journal_path);

// Recovers a journal into an rths signals.h5 (the WriteSignalsHdf5 layout). Root attributes:
// scenario, rate_hz, rths_version, the header attributes, then the events (a later event
// overrides an attribute of the same key), and recovered_from, recovered_samples,
// recovered_gap_samples, ring_overflows, journal_closed_cleanly, journal_torn_tail,
// journal_corrupt (strings). Returns what RecoverJournal found.
JournalRecoveryInfo RecoverToHdf5(const std::string& journal_path, const std::string& h5_path);

}  // namespace rths::runtime
