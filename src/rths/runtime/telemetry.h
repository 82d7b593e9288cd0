// rths runtime: live telemetry of a running test, fed from the recorder side.
//
// The step thread does what it always does: Recording::Commit hands the row to the recording's
// one sink, which pushes it into one lock-free SPSC ring (spsc_ring.h). A non-real-time thread
// drains that ring and passes the rows on to a RowConsumer (a live view such as the dashboard):
//   - in realtime and lab modes the sink is the journal (journal.h), whose writer thread writes
//     the rows to signals.journal and forwards the same rows (JournalOptions::forward);
//   - without a journal (virtual mode, or no output directory) a TelemetryTap is the sink: the
//     same ring and draining thread, without the file.
// So a live view never runs on the step thread and can never slow it: if the consumer is slow,
// the ring fills and rows are dropped and counted (never blocking the producer), exactly as for
// the journal.
//
// LiveView is what a run offers a live monitor (the dashboard, dashboard/dashboard.h): the
// channel layout, the named parameters it may change (parameters.h), an operator stop and a
// status snapshot (test phase, failsafe, real-time figures) that any thread may ask for.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "rths/core/recording.h"
#include "rths/runtime/parameters.h"
#include "rths/runtime/spsc_ring.h"

namespace rths::runtime {

// Receives drained rows on a non-real-time thread: `n` consecutive samples starting at sample
// number `first_sample`, row-major (n × channel_count values, in the recording's channel order).
class RowConsumer {
 public:
  virtual ~RowConsumer() = default;
  virtual void OnRows(std::uint64_t first_sample, std::span<const double> rows, std::size_t n) = 0;
};

// The recording's sink when there is no journal: one SPSC ring drained every poll_s by its own
// thread into the consumer. OnCommit never blocks, allocates or locks.
class TelemetryTap final : public RecordingSink {
 public:
  // ring_rows: a power of two ≥ 2 (std::invalid_argument otherwise); consumer not owned.
  TelemetryTap(std::size_t channel_count, RowConsumer* consumer, std::size_t ring_rows, double poll_s = 0.01);
  ~TelemetryTap() override;  // Close()
  TelemetryTap(const TelemetryTap&) = delete;
  TelemetryTap& operator=(const TelemetryTap&) = delete;

  bool Push(std::span<const double> row) noexcept { return ring_.TryPush(row); }
  void OnCommit(std::span<const double> row) noexcept override { ring_.TryPush(row); }
  // Drains what is left into the consumer and stops the thread. Idempotent.
  void Close();
  std::uint64_t overflows() const noexcept { return ring_.overflows(); }

 private:
  void Loop();
  bool Drain();
  SpscRing ring_;
  RowConsumer* consumer_;
  double poll_s_;
  std::vector<double> buffer_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// What a run offers a live monitor.
struct LiveRun {
  std::string scenario, mode;
  double rate_hz = 0;
  const Recording* layout = nullptr;        // channel names, units, descriptions (read only)
  ParameterRegistry* parameters = nullptr;  // the parameters the monitor may set (may be null)
  std::function<void()> stop;               // operator stop: RequestStop("operator")
  // Any thread: {"phase": "starting"|"running"|"safe_ramp"|"stopped", "reason", "failsafe",
  //  "steps", "realtime": {...} | null, "telemetry_dropped"}.
  std::function<nlohmann::json()> status;
};

class LiveView {
 public:
  virtual ~LiveView() = default;
  // Before the first step. `run` stays valid until EndRun.
  virtual void BeginRun(const LiveRun& run) = 0;
  // Where the recorder side sends the rows of the run (valid between BeginRun and EndRun).
  virtual RowConsumer* rows() = 0;
  // After the last row was delivered; the monitor keeps the final status and forgets `run`.
  virtual void EndRun(const nlohmann::json& final_status) = 0;
};

}  // namespace rths::runtime
