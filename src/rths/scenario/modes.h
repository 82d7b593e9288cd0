// rths scenario: the three ways one test definition runs — virtual (as fast as possible),
// realtime (paced by the clock on the real-time executive) and lab (paced, with the lab side in
// an `rths lab` process over the lab link) — and the rig side of the link (`rths lab`).
//
// In realtime and lab modes the step thread also pushes every recorded sample into a lock-free
// ring that a writer thread drains into `signals.journal` in the output directory (flushed at
// least every `journal_flush_s`), so a killed run leaves a recording that `rths recover` turns
// into signals.h5. A run that ends (completed, tripped, link lost, interrupted) writes
// signals.h5 as usual and removes the journal.
//
// With a live view (RunOptions::live, the dashboard) the same recorder side feeds it
// (runtime/telemetry.h): the journal's writer thread forwards the rows it drains, and without a
// journal (virtual mode, no output directory) a TelemetryTap — the same ring and thread without
// the file — does. The step thread still pushes each row into one ring and nothing else.
#pragma once

#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "rths/core/recording.h"
#include "rths/hybrid/hybrid_test.h"
#include "rths/hybrid/lab_side.h"
#include "rths/lablink/udp_link.h"
#include "rths/runtime/parameters.h"
#include "rths/runtime/signal_files.h"
#include "rths/runtime/telemetry.h"

namespace rths::runtime {
class RealtimeExecutive;
struct RealtimeOptions;
struct RealtimeReport;
}

namespace rths::scenario {

struct Scenario;
struct RunOptions;

// The link layout of the hybrid loop's lab side (hybrid::kLabCommandChannels / kLabFeedbackChannels).
lablink::Layout HybridLabLayout(double rate_hz);

// The lab side over the lab link: each Exchange sends the command and waits for the rig's
// feedback until the step deadline (lablink::LabClient); a missing reply is filled by the
// link's policy (LabStatus::kFilled) until the policy gives up (kLost).
class RemoteLab final : public hybrid::LabSide {
 public:
  RemoteLab(const std::string& endpoint, double rate_hz, const lablink::ClientOptions& options, bool allow_remote);
  void Reset() override {}
  hybrid::LabStatus Exchange(Tick k, const hybrid::LabCommand& cmd, hybrid::LabFeedback& fb) noexcept override;
  const lablink::LabClient& client() const { return client_; }
  void Close() noexcept { client_.Close(); }

 private:
  lablink::LabClient client_;
};

// In `--mode lab` (o.mode): puts the lab-link client to the rig at o.lab in place of the test's
// emulated lab and returns it (owned by the test); otherwise null. Throws ConfigError without
// --lab. Every kind's test is a hybrid::HybridTest, so every kind runs in lab mode this way.
RemoteLab* ConnectLab(hybrid::HybridTest& test, const RunOptions& o, double rate_hz);

// summary.json "lab" block of a lab-mode run.
nlohmann::json LabJson(const lablink::LinkStats& s, const std::string& endpoint);

// What a test offers a live view (RunOptions::live): the parameters it reads each step, the
// operator stop (RequestStop("operator")) and its phase (live_phase(), live_reason()).
struct LiveHooks {
  runtime::ParameterRegistry* parameters = nullptr;
  std::function<void()> stop;
  std::function<std::pair<int, const char*>()> phase;
};

// The hooks of a test that has RequestStop(const char*), live_phase() and live_reason()
// (HybridTest), with its parameters.
template <class Test>
LiveHooks LiveHooksFor(Test& test, runtime::ParameterRegistry* parameters) {
  LiveHooks h;
  h.parameters = parameters;
  h.stop = [&test] { test.RequestStop("operator"); };
  h.phase = [&test] { return std::pair<int, const char*>(test.live_phase(), test.live_reason()); };
  return h;
}

// Steps a test to its end in the mode of `o` ("virtual": as fast as possible; "realtime" and
// "lab": on the real-time executive at rate_hz, with the journal when o.out_dir is set).
//   step():  one loop step, false when the test has stopped;
//   trip(r): asks the test for a failsafe trip with reason r (the executive's overrun abort);
//   tick():  the test's current tick (for progress; read from the calling thread).
// Returns the summary's "realtime" block (null in virtual mode). The journal, if any, is left
// on disk until FinishJournal.
class StepLoop {
 public:
  // With o.live, `hooks` describe the test to it (BeginRun now, EndRun in FinishJournal).
  StepLoop(const RunOptions& o, const Scenario& s, double rate_hz, Recording& rec, LiveHooks hooks = {});
  ~StepLoop();
  nlohmann::json Run(const std::function<bool()>& step, const std::function<void(const char*)>& trip,
                     std::uint64_t max_steps, std::uint64_t progress_steps);
  // After Run, before FinishJournal: what the loop knows goes into the run's files —
  // summary.json `realtime` (realtime/lab), `live_parameters` (with a live view and
  // parameters), `recording.journal_ring_overflows` (with a journal); signals.h5's /realtime
  // group (the per-step figures).
  void Report(nlohmann::json& summary, runtime::SignalFileInfo& signals) const;
  // After the run: records the stop in the journal, closes it, and removes it once signals.h5
  // has been written (call with the written flag); then ends the live view's run.
  void FinishJournal(const std::string& stop_reason, bool h5_written);
  const std::string& journal_path() const { return journal_path_; }
  // Rows the journal's ring had to drop (0 without a journal); read before FinishJournal.
  std::uint64_t journal_overflows() const;
  // After a realtime/lab Run: the executive's per-step figures, one sample per step
  // (rt_wakeup_latency_us, rt_compute_us, rt_period_jitter_us), for signals.h5's /realtime
  // group; null in virtual mode.
  const Recording* timing() const { return timing_.channel_count() ? &timing_ : nullptr; }

 private:
  const RunOptions& o_;
  double rate_hz_;
  Recording& rec_;
  std::string journal_path_;
  Recording timing_;
  nlohmann::json realtime_;  // Run's result
  struct Journal;
  std::unique_ptr<Journal> journal_;
  // The live view's side.
  LiveHooks hooks_;
  runtime::LiveRun live_run_;
  std::unique_ptr<runtime::TelemetryTap> tap_;
  bool live_ended_ = false;
  std::mutex live_mutex_;                              // guards live_ex_ (non-RT threads only)
  const runtime::RealtimeExecutive* live_ex_ = nullptr;  // the executive running now
  nlohmann::json LiveStatus(const char* final_reason = nullptr);
  void EndLive(const char* reason);
  void RunVirtual(const std::function<bool()>& step, std::uint64_t progress_steps);
  runtime::RealtimeReport RunPaced(const runtime::RealtimeOptions& ro, const std::function<bool()>& step,
                                   const std::function<void(const char*)>& trip, std::uint64_t max_steps);
  void Publish(const runtime::RealtimeExecutive* e);
  void KeepTiming(const runtime::RealtimeExecutive& e, std::uint64_t max_steps);
};

// `rths lab`: serves the lab side of a scenario over the lab link, one session after another
// (sessions <= 0: until *stop), built for each session by its kind's Kind::lab_rig
// (scenario/kinds.h; the hybrid test: its emulated rig, HybridLabRig). Prints one line per
// session through `log`. Returns 0; a kind without a lab side is a ConfigError before listening.
struct LabServeOptions {
  std::string listen = "127.0.0.1:0";
  bool allow_remote = false;
  lablink::FaultInjection faults;
  double idle_timeout_s = 5.0;
  // Poll for the next COMMAND in a window of this part of the period around its due time
  // (`--link-busy-poll`, [0, 1]; lablink::LabServer::Serve); 0: block.
  double busy_poll = 0;
  int sessions = 0;
  // The serving thread asks for SCHED_FIFO at this priority and locks memory, as a rig
  // controller would (0: neither); a refusal is logged and the rig serves without it.
  int rt_priority = 80;
  // `--simapp` only: the time step of a client that sends no time (`--dt`, s; 0: such a client
  // is rejected), and the damper command (`--command`, NaN: the scenario's control case).
  double simapp_dt_s = 0;
  double simapp_command = std::numeric_limits<double>::quiet_NaN();
  bool simapp_command_dof = false;  // `--command-dof`: the client sends the command as DOF 2
  std::function<void(const std::string&)> log;
  std::function<void(int port)> on_listening;  // called once bound (the port, useful with :0)
};
int ServeLab(const Scenario& s, const LabServeOptions& o, const std::atomic<bool>* stop);

// What `rths lab` serves in one session: the rig's handler, the link layout it speaks and the
// loop rate, fresh (at rest, sensors reseeded) from each call of a kind's builder.
struct LabRig {
  std::unique_ptr<lablink::RigHandler> handler;
  lablink::Layout layout;
  double rate_hz = 0;
};
// The emulated rig of a test's parts (their actuator, specimen and sensors, hybrid::EmulatedLab)
// with the layout HybridLabLayout at the parts' rate — every kind's test is a hybrid::HybridTest.
LabRig PartsLabRig(hybrid::TestParts parts);
// The building's (the hybrid kind's). Throws ConfigError for a scenario that does not build.
LabRig HybridLabRig(const Scenario& s);

// `rths lab --simapp`: serves the scenario's specimen through its kind's Kind::simapp, a
// ConfigError for a kind without one.
int ServeSimApp(const Scenario& s, const LabServeOptions& o, double timeout_s, const std::atomic<bool>* stop);
// The hybrid test's: serves the scenario's damper as a 1-DOF OpenFresco/OpenSees SimApp
// specimen over TCP (lablink/simapp.h, DamperSpecimen), one client after another. The command
// is DOF 2 of the client (o.simapp_command_dof), else o.simapp_command, else the scenario's
// control case when it is passive (passive_on: its current); a feedback control case without
// either is a ConfigError before listening. One line per session through o.log.
// Returns 0 when every session ended with action 99; otherwise 3, after a last line giving the
// reason (with o.sessions = 0, a wait for a client that times out is not a session).
int ServeHybridSimApp(const Scenario& s, const LabServeOptions& o, double timeout_s, const std::atomic<bool>* stop);

}  // namespace rths::scenario
