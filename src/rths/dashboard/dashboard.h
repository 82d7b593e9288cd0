// rths dashboard: the live web page of a running test (`rths run … --dashboard HOST:PORT`).
//
// An HTTP/1.1 server (cpp-httplib, its own threads) serves one dependency-free page (HTML,
// vanilla JavaScript and a canvas, embedded in the binary: page.cc) and a small JSON API. The
// page polls the API 25 times a second and plots the chosen channels, the test state (running,
// safe ramp, stopped and why), the failsafe state and the real-time figures (steps, overruns,
// wake-up latency, compute time). It can stop the test and set the run's named parameters.
//
// Telemetry comes from the recorder side (runtime/telemetry.h): the Dashboard is a LiveView
// whose RowConsumer runs on the journal's writer thread (realtime, lab) or the TelemetryTap's
// thread (virtual), never on the step thread. It keeps every `decimation`-th row (about
// sample_hz rows per second, all channels) in a history of history_s seconds under its own
// mutex, shared only with the HTTP threads.
//
// Control is lock-free towards the step thread: a stop calls the run's stop hook
// (RequestStop("operator"): one atomic store), a parameter change stores into the run's
// ParameterRegistry (one atomic<double> the loop reads each step).
//
// Every control request must carry the token printed at start, in the header X-RTHS-Token or a
// form/query field `token`; a missing or wrong token gets 403 and changes nothing. Reading
// (the page, /api/info, /api/status, /api/telemetry, /api/parameters) needs no token. Only a
// loopback address is served unless allow_remote.
//
// Endpoints:
//   GET  /                      the page
//   GET  /api/info              {"run": {scenario, mode, rate_hz} | null, "channels": [{name, unit,
//                               description}], "default_channels": [...], "parameters": [...],
//                               "controls": ["stop", "parameter"], "run_id"}
//   GET  /api/status            {"run_id", "status": {phase, reason, failsafe, realtime, ...},
//                               "rows_received", "samples", "time_s"}
//   GET  /api/telemetry?since=N&channels=a,b
//                               {"next": M, "run_id", "sample": [...], "t": [...],
//                               "data": {"a": [...], ...}}: the kept rows N..M-1 (oldest kept
//                               when N is older); at most 4096 rows per answer
//   GET  /api/parameters        the run's parameters (runtime/parameters.h ToJson)
//   POST /api/stop              token; 200 {"ok": true}, 409 when no test is running
//   POST /api/parameter         token, name, value (a number, or "null" where allowed);
//                               200 {"ok": true, "name", "value"}, 400 naming the problem
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "rths/runtime/telemetry.h"

namespace rths::dashboard {

struct DashboardOptions {
  std::string endpoint = "127.0.0.1:0";  // HOST:PORT (port 0: the system picks one)
  bool allow_remote = false;             // serve a non-loopback address
  std::vector<std::string> channels;     // shown first on the page (empty: a default per layout)
  double sample_hz = 100;                // kept rows per second (decimation of the test rate)
  double history_s = 30;                 // seconds of rows kept
  std::string token;                     // empty: 16 random bytes, hex
};

// A loopback check and "HOST:PORT" parse for --dashboard; throws rths::ConfigError naming the
// option and the text.
struct Endpoint {
  std::string host;
  int port = 0;
};
Endpoint ParseDashboardEndpoint(const std::string& text, bool allow_remote);

class Dashboard final : public runtime::LiveView, private runtime::RowConsumer {
 public:
  // Binds and starts serving (ConfigError for a bad endpoint or a non-loopback host without
  // allow_remote; std::runtime_error naming the address when it cannot be bound).
  explicit Dashboard(DashboardOptions options);
  ~Dashboard() override;  // Stop()
  Dashboard(const Dashboard&) = delete;
  Dashboard& operator=(const Dashboard&) = delete;

  const std::string& url() const { return url_; }      // http://HOST:PORT/
  const std::string& token() const { return token_; }
  int port() const { return port_; }
  void Stop();

  void BeginRun(const runtime::LiveRun& run) override;
  runtime::RowConsumer* rows() override { return this; }
  void EndRun(const nlohmann::json& final_status) override;

  // Rows received from the recorder side, over all runs (any thread).
  std::uint64_t rows_received() const { return rows_received_.load(std::memory_order_relaxed); }
  // Control requests refused for their token (any thread).
  std::uint64_t refused() const { return refused_.load(std::memory_order_relaxed); }

 private:
  void OnRows(std::uint64_t first_sample, std::span<const double> rows, std::size_t n) override;
  struct Server;
  std::unique_ptr<Server> server_;
  friend struct Server;

  DashboardOptions options_;
  std::string token_, url_;
  int port_ = 0;
  std::thread thread_;
  std::atomic<std::uint64_t> rows_received_{0}, refused_{0};

  // Guarded by mutex_ (the recorder-side thread and the HTTP threads; never the step thread).
  mutable std::mutex mutex_;
  const runtime::LiveRun* run_ = nullptr;
  int run_id_ = 0;
  nlohmann::json run_info_, final_status_;
  std::vector<std::string> names_, units_, descriptions_, defaults_;
  std::size_t channels_ = 0, decimation_ = 1, capacity_ = 0;
  std::vector<double> history_;       // capacity_ rows × channels_
  std::vector<std::uint64_t> sample_;  // sample number of each kept row
  std::uint64_t kept_ = 0;            // rows kept so far (the next row's index)
  std::uint64_t last_sample_ = 0;
  int t_channel_ = -1;
};

}  // namespace rths::dashboard
