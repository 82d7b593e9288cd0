// rths — the command-line tool.
//
//   rths run SCENARIO.toml [--set key=value]... [--out DIR] [--csv] [--quiet]
//   rths table SCENARIO.toml --vary key=a,b,... [--vary ...] [--set ...] [--out DIR]
//   rths plot DIR [--out OUTDIR]
//   rths stability FILE.toml [--json]     (a [dde] table, or a rotor-blade scenario)
//   rths sweep SWEEP.toml [--out DIR] [--threads N] [--quiet] [--no-plots]
//
// Exit status: 0 completed; 2 bad input (scenario, record, command line); 3 the test stopped
// abnormally (failsafe, signal, ...); 1 an internal or I/O error.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>

#include "rths/core/error.h"
#include "rths/scenario/run.h"
#include "rths/scenario/scenario.h"
#include "cli_util.h"
#include "stability_cmd.h"
#include "sweep_cmd.h"
#include "table.h"

namespace {

std::atomic<const char*> g_stop{nullptr};
extern "C" void OnSignal(int) { g_stop.store("signal"); }

int CmdRun(const std::string& path, const std::vector<std::string>& sets, std::string out, bool csv,
           bool quiet) {
  auto s = rths::scenario::LoadScenario(path, sets);
  if (out.empty()) out = fmt::format("runs/{}-{}", s.name, rths::apps::Timestamp());
  rths::scenario::RunOptions o;
  o.out_dir = out;
  o.csv = csv;
  o.stop_flag = &g_stop;
  o.progress = rths::apps::MakeProgress(quiet, s.name);
  if (!quiet) o.message = [](const std::string& m) { std::fprintf(stderr, "%s\n", m.c_str()); };
  auto r = rths::scenario::RunScenario(s, o);
  std::cout << rths::scenario::FormatSummary(r.summary);
  std::cout << "written: " << out << "/ (";
  for (std::size_t i = 0; i < r.files.size(); ++i)
    std::cout << (i ? ", " : "") << std::filesystem::path(r.files[i]).filename().string();
  std::cout << ")\n";
  return r.exit_code;
}

int CmdPlot(const std::string& dir, const std::string& out) {
  std::string py = RTHS_PYTHON;
  std::string cmd = fmt::format("PYTHONPATH='{}'${{PYTHONPATH:+:$PYTHONPATH}} '{}' -m rths.plot '{}'", RTHS_PYTHON_DIR, py, dir);
  if (!out.empty()) cmd += fmt::format(" --out '{}'", out);
  int rc = std::system(cmd.c_str());
  if (rc == -1) return 1;
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rths — real-time hybrid simulation of dampers"};
  app.require_subcommand(1);
  app.set_version_flag("--version", RTHS_VERSION);

  std::string path, out, plot_dir;
  std::vector<std::string> sets, varies;
  bool csv = false, quiet = false;

  auto* run = app.add_subcommand("run", "Run one test definition and write summary.json and signals.h5");
  run->add_option("scenario", path, "Scenario file (.toml)")->required();
  run->add_option("--set", sets, "Override a scenario key: key=value (TOML value); repeatable");
  run->add_option("--out", out, "Output directory (default runs/<scenario>-<timestamp>/)");
  run->add_flag("--csv", csv, "Also write signals.csv");
  run->add_flag("--quiet", quiet, "No progress output");

  auto* table = app.add_subcommand("table", "Run variants and print the seed 002 Table 1 layout");
  table->add_option("scenario", path, "Scenario file (.toml)")->required();
  table->add_option("--vary", varies, "key=a,b,...; several --vary give their cross product")->required();
  table->add_option("--set", sets, "Override a scenario key for every variant; repeatable");
  table->add_option("--out", out, "Output directory (default runs/<scenario>-table-<timestamp>/)");
  bool signals = false;
  table->add_flag("--signals", signals, "Also write each variant's signals.h5");
  table->add_flag("--quiet", quiet, "No progress output");

  auto* plot = app.add_subcommand("plot", "Write PNG plots of a run directory");
  plot->add_option("dir", plot_dir, "Run directory (with signals.h5 and summary.json)")->required();
  plot->add_option("--out", out, "Where to write the PNGs (default: DIR)");

  std::string stability_file;
  bool stability_json = false;
  auto* stability = app.add_subcommand("stability", "Critical delay of a linear delay system: a [dde] table, or a rotor-blade scenario (blade + damper slopes c1, c2)");
  stability->add_option("file", stability_file, "TOML file with a [dde] table (M, C, K, Cd, Kd, SI) or a rotor scenario ([blade], [damper], [stability])")->required();
  stability->add_flag("--json", stability_json, "Print the result as JSON");

  std::string sweep_file;
  int sweep_threads = 0;
  bool no_plots = false;
  auto* sweep = app.add_subcommand("sweep", "Run a scenario over a grid of keys (sweep.csv, sweep.json, plots)");
  sweep->add_option("sweep", sweep_file, "Sweep file (.toml): scenario, [grid], [reference]")->required();
  sweep->add_option("--out", out, "Output directory (default: the file's `out`, else runs/<sweep>-<timestamp>/)");
  sweep->add_option("--threads", sweep_threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  sweep->add_flag("--quiet", quiet, "No progress output");
  sweep->add_flag("--no-plots", no_plots, "Do not write the plots");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  try {
    if (*run) return CmdRun(path, sets, out, csv, quiet);
    if (*table) return rths::apps::CmdTable(path, varies, sets, out, signals, quiet, &g_stop);
    if (*plot) return CmdPlot(plot_dir, out);
    if (*sweep) return rths::apps::CmdSweep(sweep_file, out, sweep_threads, quiet, !no_plots, &g_stop);
    if (*stability) return rths::apps::CmdStability(stability_file, stability_json, std::cout);
  } catch (const rths::ConfigError& e) {
    std::cerr << "rths: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rths: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
