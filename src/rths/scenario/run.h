// rths scenario: running a test definition end to end and reporting it (summary.json,
// signals.h5, CSV) — what `rths run` and `rths table` do, usable from other front ends.
#pragma once

#include <nlohmann/json.hpp>

#include <atomic>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "rths/core/recording.h"
#include "rths/lablink/udp_link.h"
#include "rths/runtime/parameters.h"
#include "rths/runtime/signal_files.h"
#include "rths/runtime/telemetry.h"
#include "rths/scenario/build.h"

namespace rths::scenario {

struct RunOptions {
  std::string out_dir;        // "" : do not write files
  bool write_signals = true;  // signals.h5
  bool csv = false;           // signals.csv
  bool reference = true;      // with a transfer system, also run setup=sim for J4–J9
  std::function<void(double fraction)> progress;  // called about 100 times per run
  std::function<void(const std::string&)> message;  // one-line notes before/while running (may be empty)
  const std::atomic<const char*>* stop_flag = nullptr;  // non-null value stops the run (signal)

  // How the test runs (modes.h): "virtual" (as fast as possible), "realtime" (paced by the clock
  // on the real-time executive) or "lab" (paced, the lab side in an `rths lab` process at `lab`).
  std::string mode = "virtual";
  std::string lab;                 // HOST:PORT of the rig (mode "lab")
  bool allow_remote = false;       // allow a non-loopback rig address
  lablink::ClientOptions link;     // missing-reply policy of the lab link
  int rt_priority = 80;            // SCHED_FIFO priority of the step thread (0: do not ask)
  int rt_cpu = -1;                 // CPU the step thread is pinned to (-1: not pinned)
  int abort_after_overruns = 10;   // consecutive overruns that trip the failsafe (0: never)
  double journal_flush_s = 0.25;   // the crash-safe journal's flush interval (realtime, lab)

  // Called once at the end of the run with the recorded signals (and the signals.h5 metadata),
  // before any file is written, whether or not out_dir is set: how a front end that keeps the
  // signals in memory (the Python module) gets them. May be empty.
  std::function<void(const Recording& rec, const runtime::SignalFileInfo& info)> recording;
  // A live view of the run (the dashboard, `rths run --dashboard`): fed from the recorder side,
  // offered the test's parameters and an operator stop (modes.h). Null: none. The kinds with
  // Kind::live_view (scenario/kinds.h); the other kinds ignore it.
  runtime::LiveView* live = nullptr;
};

// The run modes, in documentation order.
const std::vector<std::string>& RunModes();

struct RunResult {
  nlohmann::json summary;  // exactly what summary.json holds
  int exit_code = 0;       // 0 completed, 3 stopped abnormally
  std::vector<std::string> files;
};

RunResult RunScenario(const Scenario& s, const RunOptions& o);
// The same with the test already built from s (BuildTest(s)), so a caller that validated it by
// building it does not build it again.
RunResult RunScenario(const Scenario& s, BuiltTest built, const RunOptions& o);

// The keys every summary.json starts with: rths_version, scenario, scenario_file, overrides,
// mode ("virtual") and, when kind is not empty, kind.
nlohmann::json SummaryHeader(const Scenario& s, std::string_view kind, std::string_view mode = "virtual");

// The files of one run in o.out_dir (nothing when it is empty): signals.h5 (o.write_signals),
// signals.csv (o.csv) and summary.json (r.summary); the paths are added to r.files, summary.json
// first. Every runner (hybrid, characterization, rotor_steady_state, rotor_rtds, rail_hil) ends
// with it. Throws std::runtime_error naming the file when a write fails.
void WriteRunFiles(const RunOptions& o, const Recording& rec, const runtime::SignalFileInfo& info,
                   RunResult& r);

// summary.json "live_parameters" of a run with a live view: for each run-time parameter
// (runtime/parameters.h; `current_scale`, the controller's live gains, `gamma`)
// {"unit", "min", "max", "initial", "final", "changed"} (null for NaN, i.e. "not set"); changed
// is final != initial (NaN equal to NaN). An empty registry gives an empty object.
nlohmann::json LiveParametersJson(const runtime::ParameterRegistry& params);

// Human-readable summary (what `rths run` prints): the format of the summary's kind
// (scenario/kinds.h; "hybrid" when it has no `kind`).
std::string FormatSummary(const nlohmann::json& summary);
// The hybrid test's (a scenario without a kind).
std::string FormatHybridSummary(const nlohmann::json& summary);
// "live parameters changed: NAME initial -> final ...\n" of a summary with `live_parameters`
// ("" when none changed).
std::string LiveParametersChanged(const nlohmann::json& summary);

// Peaks and tracking criteria of one recording (the summary's "peaks" and "tracking").
// Tracking: J1..J3 from xd and xm; with a reference recording and floor1_interface (a 3-storey
// structure whose interface displacement is x1, as in seed 002), J4..J9 too, the measured floor-1
// response being xm / displacement_scale (analysis/tracking.h).
nlohmann::json Peaks(const Recording& rec, int floors, bool has_damper);
nlohmann::json Tracking(const Recording& rec, const Recording* reference, bool floor1_interface,
                        double displacement_scale, double dt);

}  // namespace rths::scenario
