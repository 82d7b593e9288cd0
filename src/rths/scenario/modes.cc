#include "rths/scenario/modes.h"

#include <fmt/format.h>

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string_view>
#include <tuple>
#include <thread>

#include "rths/core/error.h"
#include "rths/control/semi_active.h"
#include "rths/lablink/simapp.h"
#include "rths/runtime/executive.h"
#include "rths/runtime/journal.h"
#include "rths/scenario/build.h"
#include "rths/scenario/kinds.h"
#include "rths/scenario/run.h"

namespace rths::scenario {

namespace fs = std::filesystem;

lablink::Layout HybridLabLayout(double rate_hz) {
  lablink::Layout l;
  l.rate_hz = rate_hz;
  for (auto c : hybrid::kLabCommandChannels) l.command.emplace_back(c);
  for (auto c : hybrid::kLabFeedbackChannels) l.feedback.emplace_back(c);
  return l;
}

RemoteLab::RemoteLab(const std::string& endpoint, double rate_hz, const lablink::ClientOptions& options,
                     bool allow_remote)
    : client_(lablink::ParseEndpoint(endpoint), HybridLabLayout(rate_hz), options, allow_remote) {}

hybrid::LabStatus RemoteLab::Exchange(Tick k, const hybrid::LabCommand& cmd, hybrid::LabFeedback& fb) noexcept {
  std::array<double, 4> c{};
  std::array<double, hybrid::kLabFeedbackChannels.size()> f{};
  hybrid::ToArray(cmd, c);
  const lablink::Reply r = client_.Exchange(static_cast<std::uint64_t>(k), c, f);
  fb = hybrid::FeedbackFromArray(f);
  switch (r) {
    case lablink::Reply::kOk: return hybrid::LabStatus::kOk;
    case lablink::Reply::kFilled: return hybrid::LabStatus::kFilled;
    case lablink::Reply::kTrip: return hybrid::LabStatus::kLost;
  }
  return hybrid::LabStatus::kLost;
}

RemoteLab* ConnectLab(hybrid::HybridTest& test, const RunOptions& o, double rate_hz) {
  if (o.mode != "lab") return nullptr;
  if (o.lab.empty()) throw ConfigError("--mode lab needs the rig's address: --lab HOST:PORT (the `rths lab --listen` of the same scenario)");
  auto lab = std::make_unique<RemoteLab>(o.lab, rate_hz, o.link, o.allow_remote);
  RemoteLab* remote = lab.get();
  test.SetLab(std::move(lab));
  return remote;
}

nlohmann::json LabJson(const lablink::LinkStats& s, const std::string& endpoint) {
  return {{"endpoint", endpoint},
          {"datagrams_sent", s.sent},
          {"datagrams_received", s.received},
          {"datagrams_lost", s.lost},
          {"datagrams_late", s.late},
          {"datagrams_duplicated", s.duplicated},
          {"datagrams_reordered", s.reordered},
          {"datagrams_corrupt", s.corrupt},
          {"datagrams_foreign", s.foreign},
          {"replies_missing", s.missing},
          {"replies_filled", s.filled},
          {"max_consecutive_missing", s.max_consecutive_missing},
          {"round_trip_us",
           {{"count", s.rtt.count()},
            {"mean", s.rtt.mean_us()},
            {"p50", s.rtt.Percentile_us(0.5)},
            {"p99", s.rtt.Percentile_us(0.99)},
            {"p999", s.rtt.Percentile_us(0.999)},
            {"max", s.rtt.max_us()}}}};
}

// ---------------------------------------------------------------------------------------------
// StepLoop

struct StepLoop::Journal {
  std::unique_ptr<runtime::JournalWriter> writer;
};

StepLoop::StepLoop(const RunOptions& o, const Scenario& s, double rate_hz, Recording& rec, LiveHooks hooks)
    : o_(o), rate_hz_(rate_hz), rec_(rec), hooks_(std::move(hooks)) {
  // At least 2 s of rows of slack for the draining thread (journal or telemetry tap).
  std::size_t rows = 1024;
  while (rows < static_cast<std::size_t>(2.0 * rate_hz) && rows < (1u << 22)) rows <<= 1;
  runtime::RowConsumer* live_rows = nullptr;
  if (o.live) {
    live_run_.scenario = s.name;
    live_run_.mode = o.mode;
    live_run_.rate_hz = rate_hz;
    live_run_.layout = &rec;
    live_run_.parameters = hooks_.parameters;
    live_run_.stop = hooks_.stop;
    live_run_.status = [this] { return LiveStatus(); };
    o.live->BeginRun(live_run_);
    live_rows = o.live->rows();
  }
  // The samples recorded before the loop starts (the initial state) go in first.
  auto push_initial = [&](auto& sink) {
    std::vector<double> row(rec.channel_count());
    for (std::size_t k = 0; k < rec.size(); ++k) {
      for (std::size_t c = 0; c < row.size(); ++c) row[c] = rec.data(static_cast<int>(c))[k];
      sink.Push(row);
    }
  };
  if (o.mode == "virtual" || o.out_dir.empty() || !o.write_signals) {
    if (live_rows) {
      tap_ = std::make_unique<runtime::TelemetryTap>(rec.channel_count(), live_rows, rows);
      push_initial(*tap_);
      rec.AttachSink(tap_.get());
    }
    return;
  }
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot create the output directory: {}", o.out_dir, ec.message()));
  journal_path_ = (fs::path(o.out_dir) / "signals.journal").string();
  runtime::SignalFileInfo info{s.name, rate_hz, {{"mode", o.mode}, {"scenario_file", s.path}}};
  runtime::JournalOptions jo;
  jo.flush_interval_s = o.journal_flush_s;
  jo.ring_rows = rows;
  jo.forward = live_rows;
  journal_ = std::make_unique<Journal>();
  journal_->writer = std::make_unique<runtime::JournalWriter>(journal_path_, rec, info, jo);
  push_initial(*journal_->writer);
  rec.AttachSink(journal_->writer.get());
}

StepLoop::~StepLoop() {
  rec_.AttachSink(nullptr);
  if (journal_) {
    try {
      journal_->writer->Close();
    } catch (...) {
    }
  }
  EndLive(nullptr);
}

nlohmann::json StepLoop::LiveStatus(const char* final_reason) {
  nlohmann::json j;
  int phase = 0;
  const char* reason = nullptr;
  if (hooks_.phase) std::tie(phase, reason) = hooks_.phase();
  if (final_reason) {
    phase = 2;
    reason = final_reason;
  }
  static constexpr const char* kPhases[] = {"running", "safe_ramp", "stopped"};
  j["phase"] = kPhases[std::clamp(phase, 0, 2)];
  j["reason"] = reason ? nlohmann::json(reason) : nlohmann::json();
  // The failsafe: armed while the test runs, tripped (with its reason) once a limit, the lab
  // link or the overrun abort stopped it.
  const bool tripped = reason && std::string_view(reason).starts_with("failsafe:");
  j["failsafe"] = {{"state", tripped ? "tripped" : phase == 2 ? "off" : "armed"},
                   {"reason", tripped ? nlohmann::json(reason) : nlohmann::json()}};
  {
    std::lock_guard lock(live_mutex_);
    if (live_ex_) {
      const auto f = live_ex_->live();
      j["realtime"] = {{"steps", f.steps},
                       {"overruns", f.overruns},
                       {"max_consecutive_overruns", f.max_consecutive_overruns},
                       {"wakeup_latency_us", f.wakeup_latency_us},
                       {"compute_us", f.compute_us},
                       {"max_wakeup_latency_us", f.max_wakeup_latency_us},
                       {"overrun_abort_after", o_.abort_after_overruns}};
    } else {
      j["realtime"] = nullptr;
    }
  }
  j["telemetry_dropped"] = journal_ ? journal_->writer->ring_overflows() : tap_ ? tap_->overflows() : 0;
  return j;
}

void StepLoop::EndLive(const char* reason) {
  if (!o_.live || live_ended_) return;
  live_ended_ = true;
  if (tap_) tap_->Close();
  o_.live->EndRun(LiveStatus(reason ? reason : "error"));
}

// Virtual mode: as fast as possible, progress every hundredth of the steps.
void StepLoop::RunVirtual(const std::function<bool()>& step, std::uint64_t progress_steps) {
  std::uint64_t k = 0;
  const std::uint64_t every = std::max<std::uint64_t>(1, progress_steps / 100);
  while (step()) {
    if (o_.progress && ++k % every == 0) o_.progress(std::min(1.0, static_cast<double>(k) / progress_steps));
  }
  if (o_.progress) o_.progress(1.0);
}

// The live view reads the executive's live figures while it runs (never the step thread).
void StepLoop::Publish(const runtime::RealtimeExecutive* e) {
  std::lock_guard lock(live_mutex_);
  live_ex_ = e;
}

// The per-step figures of one executive run appended to timing_.
void StepLoop::KeepTiming(const runtime::RealtimeExecutive& e, std::uint64_t max_steps) {
  if (!timing_.channel_count()) {
    timing_.Add("rt_wakeup_latency_us", "us", "wake-up latency of the step: actual wake - deadline");
    timing_.Add("rt_compute_us", "us", "compute time of the step (step end - wake)");
    timing_.Add("rt_period_jitter_us", "us", "|actual period - nominal period| before the step");
    timing_.Reserve(max_steps + 1);
  }
  auto w = e.wakeup_latency_us(), c = e.compute_us(), j = e.period_jitter_us();
  for (std::size_t k = 0; k < w.size(); ++k) {
    timing_.Set(0, w[k]);
    timing_.Set(1, c[k]);
    timing_.Set(2, j[k]);
    timing_.Commit();
  }
}

// The paced run; after an overrun abort, the failsafe's safe stop, paced like the rest of the
// test, without the overrun abort.
runtime::RealtimeReport StepLoop::RunPaced(const runtime::RealtimeOptions& ro, const std::function<bool()>& step,
                                           const std::function<void(const char*)>& trip, std::uint64_t max_steps) {
  runtime::RealtimeExecutive ex(ro);
  Publish(&ex);
  runtime::RealtimeReport rep = ex.Run(step, max_steps);
  Publish(nullptr);
  KeepTiming(ex, max_steps);
  if (rep.aborted_on_overruns) {
    trip("failsafe:overrun");
    runtime::RealtimeOptions ramp = ro;
    ramp.abort_after_overruns = 0;
    runtime::RealtimeExecutive ex2(ramp);
    Publish(&ex2);
    ex2.Run(step, max_steps);
    Publish(nullptr);
    KeepTiming(ex2, max_steps);
  }
  return rep;
}

nlohmann::json StepLoop::Run(const std::function<bool()>& step, const std::function<void(const char*)>& trip,
                             std::uint64_t max_steps, std::uint64_t progress_steps) {
  if (o_.mode == "virtual") {
    RunVirtual(step, progress_steps);
    return nullptr;
  }
  // A paced step must not page-fault: the recording's pages are written once before the first
  // step (a virtual run faults them in as it goes; core/recording.h).
  rec_.Prefault();
  runtime::RealtimeOptions ro;
  ro.rate_hz = rate_hz_;
  ro.priority = o_.rt_priority;
  ro.cpu = o_.rt_cpu;
  ro.abort_after_overruns = o_.abort_after_overruns;
  ro.on_warning = [&](std::string w) {
    if (o_.message) o_.message("realtime: " + w);
  };
  // Progress and a signal stop are watched from a monitor thread: the step thread does no I/O.
  std::atomic<std::uint64_t> done{0};
  std::atomic<bool> finished{false};
  auto counted = [&]() {
    const bool more = step();
    done.store(done.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    return more;
  };
  std::thread monitor([&] {
    while (!finished.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (o_.progress && progress_steps > 0)
        o_.progress(std::min(1.0, static_cast<double>(done.load(std::memory_order_relaxed)) / progress_steps));
    }
  });
  runtime::RealtimeReport rep;
  try {
    rep = RunPaced(ro, counted, trip, max_steps);
  } catch (...) {
    Publish(nullptr);
    finished = true;
    monitor.join();
    throw;
  }
  finished = true;
  monitor.join();
  if (o_.progress) o_.progress(1.0);
  nlohmann::json j = rep.ToJson();
  j["overrun_abort_after"] = o_.abort_after_overruns;
  realtime_ = j;
  return j;
}

void StepLoop::Report(nlohmann::json& summary, runtime::SignalFileInfo& signals) const {
  if (!realtime_.is_null()) summary["realtime"] = realtime_;
  if (o_.live && hooks_.parameters) summary["live_parameters"] = LiveParametersJson(*hooks_.parameters);
  if (journal_) summary["recording"]["journal_ring_overflows"] = journal_overflows();
  if (timing()) signals.groups["realtime"] = timing();
}

std::uint64_t StepLoop::journal_overflows() const {
  return journal_ ? journal_->writer->ring_overflows() : 0;
}

void StepLoop::FinishJournal(const std::string& stop_reason, bool h5_written) {
  rec_.AttachSink(nullptr);
  if (!journal_) {
    EndLive(stop_reason.c_str());
    return;
  }
  journal_->writer->AppendEvent("stop_reason", stop_reason);
  journal_->writer->Close();
  const auto overflows = journal_->writer->ring_overflows();
  EndLive(stop_reason.c_str());  // the journal's close forwarded the last rows
  journal_.reset();
  if (h5_written && overflows == 0) {
    std::error_code ec;
    fs::remove(journal_path_, ec);
  }
}

// ---------------------------------------------------------------------------------------------
// The rig side.

namespace {

// The lab side of a test's parts stepped in this process: the actuator, the specimen and the
// sensors (hybrid::EmulatedLab), with direct coupling starting from the target at t = 0.
class EmulatedRigHandler final : public lablink::RigHandler {
 public:
  explicit EmulatedRigHandler(hybrid::TestParts p)
      : p_(std::move(p)),
        lab_(p_.time.dt(), p_.damper_substeps, p_.actuator.get(), p_.damper.get(), p_.lvdt.get(), p_.load_cell.get(),
             p_.specimen_in_actuator) {
    lab_.SetInitialMotion(hybrid::InitialTarget(p_));
    lab_.Reset();
  }
  void Step(std::uint64_t tick, std::span<const double> cmd, std::span<double> fb) override {
    hybrid::LabFeedback f;
    lab_.Exchange(static_cast<Tick>(tick), hybrid::CommandFromArray(cmd.first<4>()), f);
    hybrid::ToArray(f, fb.first<hybrid::kLabFeedbackChannels.size()>());
  }

 private:
  hybrid::TestParts p_;
  hybrid::EmulatedLab lab_;
};

// The rig's serving thread gets what the model's step thread gets: SCHED_FIFO and locked memory.
void RigPrivileges(const LabServeOptions& o) {
  if (o.rt_priority <= 0) return;
  auto log = [&](const std::string& m) {
    if (o.log) o.log(m);
  };
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    log(fmt::format("rths lab: mlockall refused ({}): memory not locked; see docs/realtime.md", std::strerror(errno)));
  sched_param sp{};
  sp.sched_priority = o.rt_priority;
  if (int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp); rc != 0)
    log(fmt::format("rths lab: SCHED_FIFO {} refused ({}): serving at SCHED_OTHER; see docs/realtime.md", o.rt_priority,
                    std::strerror(rc)));
}

}  // namespace

LabRig PartsLabRig(hybrid::TestParts parts) {
  LabRig rig;
  rig.rate_hz = parts.time.rate_hz();
  rig.layout = HybridLabLayout(rig.rate_hz);
  rig.handler = std::make_unique<EmulatedRigHandler>(std::move(parts));
  return rig;
}

LabRig HybridLabRig(const Scenario& s) { return PartsLabRig(BuildTest(s).parts); }

namespace {

void LogSession(const LabServeOptions& o, int n, double rate, const lablink::LinkStats& st) {
  if (!o.log) return;
  o.log(fmt::format("rths lab: session {} ended ({}): {} steps at {} Hz, {} commands received, {} never commanded, "
                    "{} duplicated, {} reordered, {} corrupt; injected {} drops, {} duplicates, {} reorders, {} stalls",
                    n + 1, lablink::SessionEndName(st.end), st.steps, rate, st.received, st.lost, st.duplicated,
                    st.reordered, st.corrupt, st.injected_drops, st.injected_duplicates, st.injected_reorders,
                    st.injected_stalls));
}

}  // namespace

int ServeLab(const Scenario& s, const LabServeOptions& o, const std::atomic<bool>* stop) {
  const Kind& kind = KindOf(s);
  if (!kind.lab_rig)
    throw ConfigError::At(s.path, "kind", fmt::format("\"{}\"", s.root["kind"].value_or(std::string())),
                          fmt::format("`rths lab` serves the rig of {}; this kind has no lab side to serve",
                                      DescribeKinds([](const Kind& k) { return k.lab_rig != nullptr; })));
  // Validate the scenario (and report its errors) before listening.
  { LabRig probe = kind.lab_rig(s); }
  lablink::LabServer server(lablink::ParseEndpoint(o.listen), o.allow_remote);
  RigPrivileges(o);
  if (o.on_listening) o.on_listening(server.port());
  for (int n = 0; o.sessions <= 0 || n < o.sessions; ++n) {
    if (stop && stop->load()) break;
    double rate = 0;
    auto make = [&](const lablink::Layout& layout) -> std::unique_ptr<lablink::RigHandler> {
      LabRig rig = kind.lab_rig(s);  // a fresh rig (at rest, sensors reseeded) per session
      std::string diff = lablink::DescribeLayoutDifference(rig.layout, layout);
      if (!diff.empty()) throw std::runtime_error(fmt::format("{}: {}", s.path, diff));
      rate = rig.rate_hz;
      return std::move(rig.handler);
    };
    lablink::LinkStats st = server.Serve(make, o.faults, o.idle_timeout_s, stop, o.busy_poll);
    LogSession(o, n, rate, st);
    if (st.end == lablink::SessionEnd::kStopped) break;
    if (st.end == lablink::SessionEnd::kIdleTimeout && st.steps == 0 && o.sessions > 0) break;
  }
  return 0;
}

int ServeSimApp(const Scenario& s, const LabServeOptions& o, double timeout_s, const std::atomic<bool>* stop) {
  const Kind& kind = KindOf(s);
  if (!kind.simapp)
    throw ConfigError::At(s.path, "kind", fmt::format("\"{}\"", s.root["kind"].value_or(std::string())),
                          fmt::format("`rths lab --simapp` serves the damper of {}; this kind has no SimApp specimen",
                                      DescribeKinds([](const Kind& k) { return k.simapp != nullptr; })));
  return kind.simapp(s, o, timeout_s, stop);
}

namespace {

// The damper command of a SimApp session (so.command, so.command_dof): DOF 2 of the client, the
// --command, or the passive control case's current; returns where it comes from.
std::string ChooseSimAppCommand(const Scenario& s, const LabServeOptions& o, const BuiltTest& b,
                                lablink::DamperSpecimenOptions& so) {
  std::string command_from;
  if (o.simapp_command_dof && !std::isnan(o.simapp_command))
    throw ConfigError("rths lab --simapp: give one of --command A and --command-dof");
  if (o.simapp_command_dof) {
    so.command_dof = true;
    so.command = std::numeric_limits<double>::quiet_NaN();
    command_from = "DOF 2 of the client (--command-dof)";
  } else if (!std::isnan(o.simapp_command)) {
    so.command = o.simapp_command;
    command_from = "--command";
  } else if (auto* passive = dynamic_cast<control::PassiveController*>(b.controller)) {
    so.command = passive->Update({});  // the passive case's current, whatever the measurements
    command_from = fmt::format("control = {}", b.info.control);
  } else {
    throw ConfigError::At(s.path, "control", fmt::format("\"{}\"", b.info.control),
                          "`rths lab --simapp` has no damper command: a feedback controller needs the structure's "
                          "measurements, which a SimApp client does not send; give --command A, set "
                          "control=passive_on or passive_off, or let the client send it as DOF 2 (--command-dof)");
  }
  return command_from;
}

}  // namespace

int ServeHybridSimApp(const Scenario& s, const LabServeOptions& o, double timeout_s, const std::atomic<bool>* stop) {
  BuiltTest b = BuildTest(s);
  if (!b.parts.damper) throw ConfigError::At(s.path, "damper", "", "the scenario has no damper to serve");
  auto log = [&](const std::string& m) {
    if (o.log) o.log(m);
  };
  lablink::DamperSpecimenOptions so;
  so.step_s = o.simapp_dt_s;
  const std::string command_from = ChooseSimAppCommand(s, o, b, so);
  lablink::SimAppServer server(lablink::ParseEndpoint(o.listen), o.allow_remote);
  if (o.on_listening) o.on_listening(server.port());
  log(std::isnan(so.command)
          ? fmt::format("rths lab --simapp: {} damper; command from {}", b.info.damper, command_from)
          : fmt::format("rths lab --simapp: {} damper at command {} ({}){}", b.info.damper, so.command, command_from,
                        so.step_s > 0 ? fmt::format("; clients without time: dt = {} s (--dt)", so.step_s) : ""));
  int served = 0, failed = 0;
  std::string first_failure;
  for (int n = 0; o.sessions <= 0 || n < o.sessions; ++n) {
    if (stop && stop->load()) break;
    b.parts.damper->Reset();
    const std::string who = fmt::format("rths lab --simapp: client {}", n + 1);
    so.log = [&](const std::string& m) { log(who + ": " + m); };
    server.set_log(so.log);
    lablink::DamperSpecimen spec(*b.parts.damper, so);
    try {
      const lablink::SimAppSession st = server.Serve(spec, timeout_s);
      ++served;
      log(fmt::format("{} ended with action 99: {} trials in {} commits ({} Newton iterations beyond the first "
                      "trial of a step, at most {} trials per step), {} restarts, {} static steps, {} unsupported "
                      "actions answered with NaN",
                      who, st.trials, st.commits, spec.iterations(), spec.max_trials_per_step(), spec.restarts(),
                      spec.static_steps(), st.unsupported));
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      // Unlimited sessions: an idle wait for the next client is not a failed session.
      if (o.sessions <= 0 && what.find("no client connected") != std::string::npos) {
        --n;
        continue;
      }
      ++served;
      ++failed;
      if (first_failure.empty()) first_failure = fmt::format("client {}: {}", n + 1, what);
      log(fmt::format("{} failed: {}", who, what));
    }
  }
  if (o.sessions > 0 && served < o.sessions) {
    log(fmt::format("rths lab --simapp: interrupted after {} of {} sessions{}", served, o.sessions,
                    failed ? fmt::format("; {} failed, the first: {}", failed, first_failure) : ""));
    return 3;
  }
  if (failed) {
    log(fmt::format("rths lab --simapp: {} of {} sessions did not end with action 99; the first: {}", failed, served,
                    first_failure));
    return 3;
  }
  return 0;
}

}  // namespace rths::scenario
