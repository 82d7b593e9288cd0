// rths scenario: the kinds of test a scenario can be (its top-level `kind` key), as one registry.
//
// Each kind names itself, says how to recognise a scenario of its kind, and declares what every
// front end does with it:
//   rths run        its runner, the run modes it runs in, whether it feeds a live view
//                   (`--dashboard`), and how its summary.json is printed;
//   rths table      its own layout (the building's seed 002 Table 1 of scenario/table.h, the rail
//                   vehicle's seed 003 Table 5 of scenario/rail_hil.h), or one line per variant
//                   with the kind's declared columns, each a value of the variant's summary.json
//                   (the rotor RTDS test of seed 000 Sec. 3); a kind with neither has no table;
//   rths lab        the lab side it serves over the lab link (a builder called once per session),
//                   and the specimen it serves over the OpenFresco SimApp protocol;
//   rths sweep      every kind runs a sweep of summary.json outputs; a kind with a grid analysis
//                   (the rotor steady state, seed 001 Sec. 5) also runs a sweep without outputs as
//                   that analysis (scenario/sweep.h);
//   rths stability  its delay-stability model (seed 000 Sec. 4), if it has one.
// Callers ask the registry (KindOf, FindKind, the Describe* messages); none lists kinds itself.
#pragma once

#include <nlohmann/json.hpp>

#include <atomic>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "rths/scenario/run.h"
#include "rths/scenario/table.h"

namespace rths::scenario {

struct LabRig;            // scenario/modes.h: what `rths lab` serves in one session
struct LabServeOptions;   // scenario/modes.h

// One column of a one-line-per-variant table: a number (or a string) of summary.json.
struct TableColumn {
  std::string header;  // the printed header, with its unit
  std::string csv;     // its table.csv column and its key in table.json `values`
  std::string path;    // its place in summary.json, a JSON pointer ("/tracking/rms_error_mm")
  double scale = 1.0;  // printed and written = summary value x scale (units of the header)
  int digits = 3;      // printed decimals; -1: the value is a string
};

using TableRunner = TableResult (*)(const std::string& path, const std::vector<Vary>& varies,
                                    const std::vector<std::string>& common, const TableOptions& o);
// `rths lab --simapp`: serves the kind's specimen to SimApp clients (scenario/modes.h ServeSimApp).
using SimAppServer = int (*)(const Scenario& s, const LabServeOptions& o, double timeout_s,
                             const std::atomic<bool>* stop);
// `rths stability`: the delay-stability prediction of a scenario, as `--json` prints it and as
// text (the lines after "FILE: ").
struct StabilityReport {
  nlohmann::json json;
  std::string text;
};
using StabilityModel = StabilityReport (*)(const Scenario& s);

struct Kind {
  std::string name = {};                       // the `kind` value ("hybrid": a scenario without one)
  std::string scenarios = {};                  // how messages name its scenarios ("" : "kind NAME")
  bool (*matches)(const Scenario&) = nullptr;  // a scenario of this kind
  // rths run
  RunResult (*run)(const Scenario&, const RunOptions&) = nullptr;
  std::vector<std::string> modes = {};         // the run modes (RunModes()) it runs in
  bool live_view = false;                      // RunOptions::live feeds a live view (`--dashboard`)
  std::string (*format_summary)(const nlohmann::json& summary) = nullptr;  // what `rths run` prints
  void (*validate)(const Scenario&) = nullptr;  // reads every key; throws ConfigError
  // rths table
  TableRunner table = nullptr;                  // the kind's own `rths table` layout, or
  std::vector<TableColumn> table_columns = {};  // one line per variant with these columns
  // rths lab
  LabRig (*lab_rig)(const Scenario&) = nullptr;  // the lab side of one session (throws ConfigError)
  SimAppServer simapp = nullptr;                 // the SimApp specimen
  // rths sweep
  bool sweep_analysis = false;  // a sweep without outputs is the kind's grid analysis
  // rths stability
  StabilityModel stability = nullptr;
};

// Every kind, in matching order; the hybrid test last (it takes any scenario no other kind claims).
const std::vector<Kind>& Kinds();
const Kind& KindOf(const Scenario& s);
// The kind named `name` (a summary.json `kind`, "hybrid" when it has none); null when none is.
const Kind* FindKind(std::string_view name);
// Whether k runs in the run mode `mode`.
bool RunsIn(const Kind& k, std::string_view mode);

// The kinds that have something, for messages: "hybrid-test scenarios (...) and kinds a and b",
// in registry order with the hybrid test first; and their names alone, comma separated.
std::string DescribeKinds(const std::function<bool(const Kind&)>& has);
std::string KindNames(const std::function<bool(const Kind&)>& has);
// The names of the kinds `rths table` runs, comma separated.
std::string TableKindNames();

// `rths table` of a kind with declared columns: every variant validated first, then run; text,
// table.csv (the varied keys, then the columns) and table.json (`columns`, and per row `values`
// keyed by the columns' csv names, null where the summary has no number).
TableResult RunColumnTable(const Kind& kind, const std::string& path, const std::vector<Vary>& varies,
                           const std::vector<std::string>& common, const TableOptions& o);

// `rths stability` of a scenario: its kind's model; a file without a `kind` but with a [blade]
// table is a rotor-blade file, read by the rotor kinds' model. Null when there is none.
StabilityModel StabilityModelOf(const Scenario& s);

}  // namespace rths::scenario
