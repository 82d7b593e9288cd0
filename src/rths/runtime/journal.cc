#include "rths/runtime/journal.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>

namespace rths::runtime {

static_assert(std::endian::native == std::endian::little,
              "the journal is written little-endian by copying memory: a big-endian port must "
              "byte-swap in Put*/Get*");

namespace {

constexpr char kMagic[8] = {'R', 'T', 'H', 'S', 'J', 'R', 'N', 'L'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kPreambleBytes = 12;
constexpr std::uint32_t kHeader = 1, kChunk = 2, kEvent = 3, kEnd = 4;
constexpr std::size_t kRecordOverhead = 12;       // type, payload_bytes, crc
constexpr std::size_t kChunkFixedBytes = 24;      // first, count, channels, overflows
constexpr std::size_t kWriteThreshold = 1 << 20;  // write(2) earlier when this much is pending

constexpr std::array<std::uint32_t, 256> MakeCrcTable() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}
constexpr auto kCrcTable = MakeCrcTable();

// Serialization into a byte vector (little-endian host, checked above).
template <typename T>
void Put(std::vector<unsigned char>& out, T v) {
  const std::size_t n = out.size();
  out.resize(n + sizeof(T));
  std::memcpy(out.data() + n, &v, sizeof(T));
}
void PutStr(std::vector<unsigned char>& out, const std::string& s) {
  Put<std::uint32_t>(out, static_cast<std::uint32_t>(s.size()));
  out.insert(out.end(), s.begin(), s.end());
}

// Bounds-checked reading of one record's payload.
class Reader {
 public:
  Reader(const unsigned char* p, std::size_t n) : p_(p), n_(n) {}
  template <typename T>
  bool Get(T& v) {
    if (n_ - pos_ < sizeof(T)) return false;
    std::memcpy(&v, p_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  bool GetStr(std::string& s) {
    std::uint32_t len = 0;
    if (!Get(len) || n_ - pos_ < len) return false;
    s.assign(reinterpret_cast<const char*>(p_ + pos_), len);
    pos_ += len;
    return true;
  }
  const unsigned char* here() const { return p_ + pos_; }
  std::size_t left() const { return n_ - pos_; }

 private:
  const unsigned char* p_;
  std::size_t n_, pos_ = 0;
};

}  // namespace

std::uint32_t Crc32(std::span<const unsigned char> bytes, std::uint32_t crc) noexcept {
  crc = ~crc;
  for (unsigned char b : bytes) crc = kCrcTable[(crc ^ b) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

// ---------------------------------------------------------------------------------------------
// JournalWriter

JournalWriter::JournalWriter(std::string path, const Recording& layout, const SignalFileInfo& info,
                             JournalOptions options)
    : path_(std::move(path)),
      options_(options),
      ring_((options.ring_rows < 2 || (options.ring_rows & (options.ring_rows - 1)))
                ? throw std::invalid_argument(fmt::format(
                      "journal: ring_rows = {}: must be a power of two >= 2", options.ring_rows))
                : options.ring_rows,
            layout.channel_count() == 0
                ? throw std::invalid_argument(
                      fmt::format("journal {}: the recording has no channels", path_))
                : layout.channel_count()) {
  if (!(options_.flush_interval_s > 0 && options_.flush_interval_s <= 1))
    throw std::invalid_argument(fmt::format(
        "journal: flush_interval_s = {}: out of range; allowed: (0, 1] s", options_.flush_interval_s));
  if (options_.chunk_rows < 1 || options_.chunk_rows > (1u << 24))
    throw std::invalid_argument(fmt::format(
        "journal: chunk_rows = {}: out of range; allowed: 1..16777216", options_.chunk_rows));
  const std::size_t ch = layout.channel_count();
  chunk_.assign(options_.chunk_rows * ch, 0.0);
  out_.reserve(kWriteThreshold + options_.chunk_rows * ch * sizeof(double) + 64);

  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw std::runtime_error(
        fmt::format("{}: cannot create the journal: {}", path_, std::strerror(errno)));

  // Preamble and header, written now so that a bad path fails at configure time.
  out_.insert(out_.end(), kMagic, kMagic + 8);
  Put<std::uint32_t>(out_, kVersion);
  scratch_.clear();
  PutStr(scratch_, info.scenario);
  Put<double>(scratch_, info.rate_hz);
  Put<std::uint32_t>(scratch_, static_cast<std::uint32_t>(ch));
  for (std::size_t c = 0; c < ch; ++c) {
    const auto h = static_cast<Recording::Channel>(c);
    PutStr(scratch_, layout.name(h));
    PutStr(scratch_, layout.unit(h));
    PutStr(scratch_, layout.description(h));
  }
  Put<std::uint32_t>(scratch_, static_cast<std::uint32_t>(info.attributes.size()));
  for (const auto& [k, v] : info.attributes) {
    PutStr(scratch_, k);
    PutStr(scratch_, v);
  }
  AppendRecord(kHeader, scratch_);
  WriteOut();
  if (!error_.empty()) {
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error(error_);
  }
  thread_ = std::thread([this] { WriterLoop(); });
}

JournalWriter::~JournalWriter() {
  try {
    Close();
  } catch (...) {
  }
}

void JournalWriter::AppendEvent(std::string key, std::string value) {
  std::lock_guard lock(mutex_);
  if (stop_)
    throw std::runtime_error(
        fmt::format("{}: journal closed; cannot append event {} = {}", path_, key, value));
  events_.emplace_back(std::move(key), std::move(value));
  wake_.notify_one();
}

void JournalWriter::Close() {
  if (closed_) return;
  closed_ = true;
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
  std::string error;
  {
    std::lock_guard lock(mutex_);
    error = error_;
  }
  if (fd_ >= 0) {
    if (::close(fd_) != 0 && error.empty())
      error = fmt::format("{}: error closing the journal: {}", path_, std::strerror(errno));
    fd_ = -1;
  }
  if (!error.empty()) throw std::runtime_error(error);
}

void JournalWriter::AppendRecord(std::uint32_t type, std::span<const unsigned char> payload) {
  const std::size_t start = out_.size();
  Put<std::uint32_t>(out_, type);
  Put<std::uint32_t>(out_, static_cast<std::uint32_t>(payload.size()));
  out_.insert(out_.end(), payload.begin(), payload.end());
  Put<std::uint32_t>(out_, Crc32({out_.data() + start, out_.size() - start}));
}

void JournalWriter::EmitChunk() {
  if (chunk_count_ == 0) return;
  const std::size_t ch = ring_.channel_count();
  const std::size_t row_bytes = chunk_count_ * ch * sizeof(double);
  const std::size_t start = out_.size();
  Put<std::uint32_t>(out_, kChunk);
  Put<std::uint32_t>(out_, static_cast<std::uint32_t>(kChunkFixedBytes + row_bytes));
  Put<std::uint64_t>(out_, chunk_first_);
  Put<std::uint32_t>(out_, static_cast<std::uint32_t>(chunk_count_));
  Put<std::uint32_t>(out_, static_cast<std::uint32_t>(ch));
  Put<std::uint64_t>(out_, ring_.overflows());
  const auto* rows = reinterpret_cast<const unsigned char*>(chunk_.data());
  out_.insert(out_.end(), rows, rows + row_bytes);
  Put<std::uint32_t>(out_, Crc32({out_.data() + start, out_.size() - start}));
  pending_samples_ += chunk_count_;
  chunk_count_ = 0;
}

void JournalWriter::WriteOut() {
  if (out_.empty()) return;
  bool failed;
  {
    std::lock_guard lock(mutex_);
    failed = !error_.empty();
  }
  if (!failed) {
    std::size_t done = 0;
    while (done < out_.size()) {
      const ssize_t n = ::write(fd_, out_.data() + done, out_.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        std::lock_guard lock(mutex_);
        error_ = fmt::format("{}: cannot write the journal: {}", path_,
                             n < 0 ? std::strerror(errno) : "write returned 0");
        failed = true;
        break;
      }
      done += static_cast<std::size_t>(n);
    }
    if (!failed && options_.fdatasync && ::fdatasync(fd_) != 0) {
      std::lock_guard lock(mutex_);
      error_ = fmt::format("{}: fdatasync failed: {}", path_, std::strerror(errno));
    }
    if (!failed)
      samples_written_.store(samples_written_.load(std::memory_order_relaxed) + pending_samples_,
                             std::memory_order_relaxed);
  }
  pending_samples_ = 0;
  out_.clear();
}

bool JournalWriter::Drain(std::size_t max_rows) {
  const std::size_t ch = ring_.channel_count();
  const std::size_t cap = options_.chunk_rows;
  bool any = false;
  std::size_t taken = 0;
  while (taken < max_rows) {
    if (chunk_count_ == cap) EmitChunk();
    double* dst = chunk_.data() + chunk_count_ * ch;
    const auto c = ring_.PopChunk({dst, (cap - chunk_count_) * ch}, cap - chunk_count_);
    if (c.rows == 0) break;
    any = true;
    taken += c.rows;
    if (options_.forward) options_.forward->OnRows(c.first_seq, {dst, c.rows * ch}, c.rows);
    if (chunk_count_ > 0 && c.first_seq != chunk_first_ + chunk_count_) {
      // A gap (ring overflow): the rows before it make one chunk, these start the next.
      EmitChunk();
      std::memmove(chunk_.data(), dst, c.rows * ch * sizeof(double));
    }
    if (chunk_count_ == 0) chunk_first_ = c.first_seq;
    chunk_count_ += c.rows;
    if (out_.size() >= kWriteThreshold) WriteOut();
  }
  return any;
}

void JournalWriter::WriterLoop() {
  using Clock = std::chrono::steady_clock;
  const auto interval = std::chrono::duration<double>(options_.flush_interval_s);
  const auto poll =
      std::min<std::chrono::duration<double>>(interval / 4, std::chrono::milliseconds(10));
  // Rows are written when the oldest unwritten one is `interval − poll` old, so none waits more
  // than `interval` (the writer checks every `poll`).
  const auto max_age = interval - poll;
  bool pending = false;
  Clock::time_point pending_since{};
  std::vector<std::pair<std::string, std::string>> events;
  for (;;) {
    bool stop;
    {
      std::unique_lock lock(mutex_);
      wake_.wait_for(lock, poll, [&] { return stop_ || !events_.empty(); });
      stop = stop_;
      events.swap(events_);
    }
    if (Drain(ring_.capacity()) && !pending) {
      pending = true;
      pending_since = Clock::now();
    }
    if (stop) break;
    if (!events.empty() || (pending && Clock::now() - pending_since >= max_age)) {
      EmitChunk();
      for (const auto& [k, v] : events) {
        scratch_.clear();
        PutStr(scratch_, k);
        PutStr(scratch_, v);
        AppendRecord(kEvent, scratch_);
      }
      events.clear();
      WriteOut();
      pending = false;
    }
  }
  // Stop: everything still in the ring, the events, the overflow count, END.
  Drain(std::numeric_limits<std::size_t>::max());
  EmitChunk();
  for (const auto& [k, v] : events) {
    scratch_.clear();
    PutStr(scratch_, k);
    PutStr(scratch_, v);
    AppendRecord(kEvent, scratch_);
  }
  const std::uint64_t overflows = ring_.overflows();
  if (overflows > 0) {
    scratch_.clear();
    PutStr(scratch_, "ring_overflows");
    PutStr(scratch_, std::to_string(overflows));
    AppendRecord(kEvent, scratch_);
  }
  const std::uint64_t total = samples_written_.load(std::memory_order_relaxed) + pending_samples_;
  scratch_.clear();
  Put<std::uint64_t>(scratch_, total);
  Put<std::uint64_t>(scratch_, overflows);
  AppendRecord(kEnd, scratch_);
  WriteOut();
}

// ---------------------------------------------------------------------------------------------
// Recovery

RecoveredJournal RecoverJournal(const std::string& journal_path) {
  const std::string& path = journal_path;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open the journal", path));
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
  const std::size_t size = bytes.size();
  auto u32_at = [&](std::size_t pos) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + pos, 4);
    return v;
  };

  if (size < kPreambleBytes)
    throw std::runtime_error(fmt::format(
        "{}: not a readable rths journal: the file ends inside the preamble ({} of {} bytes)",
        path, size, kPreambleBytes));
  if (std::memcmp(bytes.data(), kMagic, 8) != 0)
    throw std::runtime_error(fmt::format("{}: not an rths journal (no RTHSJRNL magic)", path));
  if (u32_at(8) != kVersion)
    throw std::runtime_error(fmt::format(
        "{}: journal version {} is not supported (this rths reads version {})", path, u32_at(8),
        kVersion));

  RecoveredJournal out;
  JournalRecoveryInfo& info = out.info;
  info.path = path;
  info.file_bytes = size;

  struct ChunkRef {
    std::uint64_t first;
    std::uint32_t count;
    const unsigned char* rows;
  };
  std::vector<ChunkRef> chunks;
  std::size_t channels = 0;
  bool have_header = false;
  std::uint64_t next_sample = 0;
  std::size_t pos = kPreambleBytes;

  while (pos < size) {
    const std::size_t left = size - pos;
    std::uint32_t type = 0, len = 0;
    std::string problem;
    bool torn = false;
    if (left < kRecordOverhead) {
      torn = true;
      problem = fmt::format("the file ends inside a record header ({} of {} bytes)", left,
                            kRecordOverhead);
    } else {
      type = u32_at(pos);
      len = u32_at(pos + 4);
      if (len > left - kRecordOverhead) {
        torn = true;
        problem = fmt::format("the file ends inside a record of type {} ({} of {} bytes)", type,
                              left, std::uint64_t(len) + kRecordOverhead);
      } else if (Crc32({bytes.data() + pos, 8 + std::size_t(len)}) != u32_at(pos + 8 + len)) {
        problem = fmt::format("record of type {} ({} bytes) fails its CRC-32", type,
                              std::uint64_t(len) + kRecordOverhead);
      }
    }
    // Parse a record whose CRC is valid; a malformed payload counts as corruption.
    Reader r(bytes.data() + pos + 8, len);
    if (problem.empty()) {
      if (!have_header) {
        if (type != kHeader) {
          problem = fmt::format("the first record has type {}, not the header", type);
        } else {
          std::uint32_t n = 0, na = 0;
          bool ok = r.GetStr(info.file_info.scenario) && r.Get(info.file_info.rate_hz) && r.Get(n);
          std::vector<std::array<std::string, 3>> chans;
          for (std::uint32_t c = 0; ok && c < n; ++c) {
            std::array<std::string, 3> d;
            ok = r.GetStr(d[0]) && r.GetStr(d[1]) && r.GetStr(d[2]);
            chans.push_back(std::move(d));
          }
          ok = ok && r.Get(na);
          for (std::uint32_t a = 0; ok && a < na; ++a) {
            std::string k, v;
            ok = r.GetStr(k) && r.GetStr(v);
            info.file_info.attributes[k] = v;
          }
          if (!ok || n == 0) {
            problem = "malformed header";
          } else {
            for (auto& d : chans) {
              if (out.recording.Find(d[0]) >= 0)
                throw std::runtime_error(
                    fmt::format("{}: header declares channel '{}' twice", path, d[0]));
              out.recording.Add(d[0], d[1], d[2]);
            }
            channels = n;
            have_header = true;
          }
        }
      } else if (type == kChunk) {
        std::uint64_t first = 0, overflows = 0;
        std::uint32_t count = 0, nch = 0;
        const bool ok = r.Get(first) && r.Get(count) && r.Get(nch) && r.Get(overflows);
        if (!ok || nch != channels || r.left() != std::uint64_t(count) * nch * sizeof(double))
          problem = fmt::format("malformed chunk (channel count {} where the header has {})", nch,
                                channels);
        else if (first < next_sample)
          problem = fmt::format("chunk starts at sample {}, before the end of the previous one ({})",
                                first, next_sample);
        else {
          chunks.push_back({first, count, r.here()});
          info.gap_samples += first - next_sample;
          next_sample = first + count;
          info.ring_overflows = overflows;
        }
      } else if (type == kEvent) {
        std::string k, v;
        if (!(r.GetStr(k) && r.GetStr(v)))
          problem = "malformed event";
        else
          out.events.emplace_back(std::move(k), std::move(v));
      } else if (type == kEnd) {
        std::uint64_t total = 0, overflows = 0;
        if (!(r.Get(total) && r.Get(overflows)))
          problem = "malformed end record";
        else {
          info.closed_cleanly = true;
          info.ring_overflows = overflows;
        }
      }
      // Other types: written by a later version; skipped (their CRC was valid).
    }
    if (!problem.empty()) {
      if (!have_header)
        throw std::runtime_error(fmt::format(
            "{}: the journal header is unreadable: {} at byte {}; nothing can be recovered", path,
            problem, pos));
      (torn ? info.torn_tail : info.corrupt) = true;
      info.tail_message = fmt::format("{} at byte {}: dropped it and the {} bytes after it",
                                      problem, pos, size - pos);
      info.closed_cleanly = false;
      break;
    }
    pos += kRecordOverhead + len;
    info.valid_bytes = pos;
  }
  if (!have_header)
    throw std::runtime_error(fmt::format(
        "{}: the journal has no header (the file ends after the preamble); nothing can be recovered",
        path));

  // The samples, indexed by sample number; gaps NaN-filled.
  Recording& rec = out.recording;
  rec.Reserve(next_sample);
  std::uint64_t k = 0;
  const double nan = std::nan("");
  for (const auto& c : chunks) {
    for (; k < c.first; ++k) {
      for (std::size_t ch = 0; ch < channels; ++ch) rec.Set(static_cast<int>(ch), nan);
      rec.Commit();
    }
    for (std::uint32_t i = 0; i < c.count; ++i, ++k) {
      for (std::size_t ch = 0; ch < channels; ++ch) {
        double v;
        std::memcpy(&v, c.rows + (std::size_t(i) * channels + ch) * sizeof(double), sizeof v);
        rec.Set(static_cast<int>(ch), v);
      }
      rec.Commit();
    }
  }
  info.samples = rec.size();
  info.chunks = chunks.size();
  return out;
}

JournalRecoveryInfo RecoverToHdf5(const std::string& journal_path, const std::string& h5_path) {
  RecoveredJournal j = RecoverJournal(journal_path);
  SignalFileInfo fi = j.info.file_info;
  auto reserved = [](const std::string& k) {
    return k == "scenario" || k == "rate_hz" || k == "rths_version";
  };
  for (auto it = fi.attributes.begin(); it != fi.attributes.end();)
    it = reserved(it->first) ? fi.attributes.erase(it) : std::next(it);
  for (const auto& [k, v] : j.events)
    if (!reserved(k)) fi.attributes[k] = v;
  const auto& i = j.info;
  fi.attributes["recovered_from"] = journal_path;
  fi.attributes["recovered_samples"] = std::to_string(i.samples);
  fi.attributes["recovered_gap_samples"] = std::to_string(i.gap_samples);
  fi.attributes["ring_overflows"] = std::to_string(i.ring_overflows);
  fi.attributes["journal_closed_cleanly"] = i.closed_cleanly ? "true" : "false";
  fi.attributes["journal_torn_tail"] = i.torn_tail ? "true" : "false";
  fi.attributes["journal_corrupt"] = i.corrupt ? "true" : "false";
  if (!i.tail_message.empty()) fi.attributes["journal_tail"] = i.tail_message;
  WriteSignalsHdf5(h5_path, j.recording, fi);
  return j.info;
}

}  // namespace rths::runtime
