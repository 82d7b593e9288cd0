// rths — the command-line tool.
//
//   rths run SCENARIO.toml [--set key=value]... [--out DIR] [--csv] [--quiet]
//            [--mode virtual|realtime|lab] [--lab HOST:PORT] [--rt-priority P] [--rt-cpu C] ...
//            [--dashboard HOST:PORT [--dashboard-channels a,b,...] [--dashboard-linger S]]
//   rths lab --listen HOST:PORT SCENARIO.toml [--set ...] [--faults SPEC] [--sessions N]
//   rths lab --simapp HOST:PORT SCENARIO.toml [--set ...] [--dt S] [--command A | --command-dof] [--sessions N]
//            (OpenFresco/OpenSees SimApp, TCP; exit 3 unless every session ended with action 99)
//   rths recover DIR|FILE.journal [--out FILE.h5]
//   rths table SCENARIO.toml --vary key=a,b,... [--vary ...] [--set ...] [--out DIR]
//   rths plot DIR [--out OUTDIR] [--compare OTHER_DIR]
//   rths stability FILE.toml [--json]     (a [dde] table, or a rotor-blade scenario)
//   rths sweep SWEEP.toml [--out DIR] [--threads N] [--quiet] [--no-plots]   (also under mpirun)
//   rths export --mat DIR [--out FILE.mat]
//
// Exit status: 0 completed; 2 bad input (scenario, record, command line); 3 the test stopped
// abnormally (failsafe, signal, ...); 1 an internal or I/O error.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "rths/core/error.h"
#if RTHS_HAVE_DASHBOARD
#include "dashboard_module.h"
#endif
#include "rths/runtime/journal.h"
#include "rths/scenario/kinds.h"
#include "rths/scenario/modes.h"
#include "rths/scenario/run.h"
#include "rths/scenario/scenario.h"
#include "cli_util.h"
#include "export_cmd.h"
#include "stability_cmd.h"
#include "sweep_cmd.h"
#include "table.h"

namespace {

std::atomic<const char*> g_stop{nullptr};
std::atomic<bool> g_stop_bool{false};
extern "C" void OnSignal(int) {
  g_stop.store("signal");
  g_stop_bool.store(true);
}

// `rths run --dashboard`: where to serve the live page and what it shows first.
struct DashboardArgs {
  std::string endpoint;         // empty: no dashboard
  std::string channels;         // comma-separated
  double linger_s = 0;          // keep serving this long after the run
};

int CmdRun(const std::string& path, const std::vector<std::string>& sets, std::string out, bool csv,
           bool quiet, rths::scenario::RunOptions o, const DashboardArgs& dash) {
  auto s = rths::scenario::LoadScenario(path, sets);
  if (out.empty()) out = fmt::format("runs/{}-{}", s.name, rths::apps::Timestamp());
  o.out_dir = out;
  o.csv = csv;
  o.stop_flag = &g_stop;
  o.progress = rths::apps::MakeProgress(quiet, s.name);
  if (!quiet) o.message = [](const std::string& m) { std::fprintf(stderr, "%s\n", m.c_str()); };
#if RTHS_HAVE_DASHBOARD
  std::unique_ptr<rths::apps::DashboardModule> dashboard;
  if (!dash.endpoint.empty()) {
    if (!rths::scenario::KindOf(s).live_view)
      throw rths::ConfigError::At(
          s.path, "kind", fmt::format("\"{}\"", s.root["kind"].value_or(std::string())),
          fmt::format("--dashboard shows {}; this kind runs without a live view",
                      rths::scenario::DescribeKinds([](const rths::scenario::Kind& k) { return k.live_view; })));
    rths::dashboard::DashboardOptions d;
    d.endpoint = dash.endpoint;
    d.allow_remote = o.allow_remote;
    std::stringstream ss(dash.channels);
    for (std::string c; std::getline(ss, c, ',');)
      if (!c.empty()) d.channels.push_back(c);
    dashboard = std::make_unique<rths::apps::DashboardModule>(d);
    o.live = dashboard->view();
    // One line on stdout (flushed: a script or a test reads the URL and the token from it).
    std::cout << "dashboard: " << dashboard->url() << " token " << dashboard->token() << std::endl;
  }
#else
  if (!dash.endpoint.empty())
    throw rths::ConfigError("--dashboard: this rths was built without cpp-httplib (libcpp-httplib-dev); run scripts/install-deps and rebuild");
#endif
  auto r = rths::scenario::RunScenario(s, o);
#if RTHS_HAVE_DASHBOARD
  if (dashboard && dash.linger_s > 0) {
    std::cerr << fmt::format("dashboard: serving the finished run for {} s more (Ctrl-C ends)\n", dash.linger_s);
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(dash.linger_s);
    while (std::chrono::steady_clock::now() < until && !g_stop_bool.load())
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
#endif
  std::cout << rths::scenario::FormatSummary(r.summary);
  std::cout << "written: " << out << "/ (";
  for (std::size_t i = 0; i < r.files.size(); ++i)
    std::cout << (i ? ", " : "") << std::filesystem::path(r.files[i]).filename().string();
  std::cout << ")\n";
  return r.exit_code;
}

// --link-busy-poll: a finite number in [0, 1] (CLI::Range lets a NaN through).
CLI::Validator BusyPollCheck() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        try {
          rths::lablink::CheckBusyPoll("--link-busy-poll", std::stod(v));
        } catch (const std::exception&) {
          return fmt::format("--link-busy-poll = {}: the busy-poll part of the loop period must be a number in [0, 1]", v);
        }
        return {};
      },
      "FRACTION in [0, 1]");
}

int CmdLab(const std::string& path, const std::vector<std::string>& sets, const std::string& listen,
           const std::string& simapp, const std::string& faults, bool allow_remote, int sessions, double idle_s,
           int rt_priority, double simapp_dt, double simapp_command, bool simapp_command_dof, double busy_poll) {
  auto s = rths::scenario::LoadScenario(path, sets);
  rths::scenario::LabServeOptions o;
  o.busy_poll = busy_poll;
  o.rt_priority = rt_priority;
  o.listen = simapp.empty() ? listen : simapp;
  o.allow_remote = allow_remote;
  o.sessions = sessions;
  o.idle_timeout_s = idle_s;
  o.simapp_dt_s = simapp_dt;
  o.simapp_command = simapp_command;
  o.simapp_command_dof = simapp_command_dof;
  if (!faults.empty()) {
    try {
      o.faults = rths::lablink::ParseFaults(faults);
    } catch (const std::exception& e) {
      throw rths::ConfigError(fmt::format("--faults '{}': {}", faults, e.what()));
    }
  }
  o.log = [](const std::string& m) { std::fprintf(stderr, "%s\n", m.c_str()); };
  const bool sim = !simapp.empty();
  o.on_listening = [&](int port) {
    std::fprintf(stdout, "rths lab: %s rig of %s listening on %s:%d\n", sim ? "SimApp (TCP)" : "lab-link (UDP)",
                 s.path.c_str(), rths::lablink::ParseEndpoint(o.listen).host.c_str(), port);
    std::fflush(stdout);
  };
  if (sim) return rths::scenario::ServeSimApp(s, o, idle_s, &g_stop_bool);
  return rths::scenario::ServeLab(s, o, &g_stop_bool);
}

int CmdRecover(const std::string& in, std::string out) {
  namespace fs = std::filesystem;
  fs::path j = in;
  if (fs::is_directory(j)) j /= "signals.journal";
  if (!fs::exists(j)) throw rths::ConfigError(fmt::format("{}: no such journal (rths recover takes a run directory or its signals.journal)", j.string()));
  if (out.empty()) out = (j.parent_path() / "signals.h5").string();
  auto info = rths::runtime::RecoverToHdf5(j.string(), out);
  std::cout << fmt::format("recovered {} samples ({:.3f} s at {} Hz) from {} into {}{}{}\n", info.samples,
                           info.file_info.rate_hz > 0 ? static_cast<double>(info.samples) / info.file_info.rate_hz : 0.0,
                           info.file_info.rate_hz, j.string(), out,
                           info.closed_cleanly ? "" : " (the run did not end cleanly)",
                           info.torn_tail ? "; a torn last record was dropped" : "");
  return 0;
}

int CmdPlot(const std::string& dir, const std::string& out, const std::string& compare) {
  std::string py = RTHS_PYTHON;
  std::string cmd = fmt::format("PYTHONPATH='{}'${{PYTHONPATH:+:$PYTHONPATH}} '{}' -m rths.plot '{}'", RTHS_PYTHON_DIR, py, dir);
  if (!out.empty()) cmd += fmt::format(" --out '{}'", out);
  if (!compare.empty()) cmd += fmt::format(" --compare '{}'", compare);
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
  rths::scenario::RunOptions run_opts;
  std::string link_policy = "hold";
  run->add_option("--mode", run_opts.mode, "virtual (as fast as possible), realtime (paced by the clock) or lab (paced, against `rths lab`)")
      ->check(CLI::IsMember(rths::scenario::RunModes()));
  run->add_option("--lab", run_opts.lab, "The rig's address for --mode lab: HOST:PORT of `rths lab --listen`");
  run->add_flag("--allow-remote", run_opts.allow_remote, "Allow a non-loopback rig or dashboard address");
  DashboardArgs dash;
  run->add_option("--dashboard", dash.endpoint, "Serve the live web dashboard on HOST:PORT (loopback unless --allow-remote; port 0: any free port); prints the URL and the control token");
  run->add_option("--dashboard-channels", dash.channels, "Channels the dashboard plots first: a,b,... (default: the interface channels)");
  run->add_option("--dashboard-linger", dash.linger_s, "Keep serving the dashboard this many seconds after the run ends (default 0)")->check(CLI::Range(0.0, 86400.0));
  run->add_option("--rt-priority", run_opts.rt_priority, "SCHED_FIFO priority of the step thread (0: do not ask; default 80)")->check(CLI::Range(0, 99));
  run->add_option("--rt-cpu", run_opts.rt_cpu, "Pin the step thread to this CPU (default: not pinned)")->check(CLI::Range(-1, 4095));
  run->add_option("--overrun-abort", run_opts.abort_after_overruns, "Consecutive overruns that trip the failsafe (0: never; default 10)")->check(CLI::Range(0, 1000000));
  run->add_option("--link-policy", link_policy, "Missing lab-link reply: hold (last feedback) or extrapolate (linear)")->check(CLI::IsMember({"hold", "extrapolate"}));
  run->add_option("--link-max-missing", run_opts.link.max_missing, "Consecutive missing replies filled before the link counts as lost (default 5)")->check(CLI::Range(0, 100000));
  run->add_option("--link-timeout-ms", run_opts.link.reply_timeout_s, "Reply deadline in ms (default: one loop period)")->check(CLI::Range(0.0, 10000.0));
  run->add_option("--link-busy-poll", run_opts.link.busy_poll, "Poll for the lab-link reply without blocking for up to this part of the period, then block (0 to 1; default 0)")->check(BusyPollCheck());

  std::string lab_listen, lab_simapp, lab_faults;
  bool lab_allow_remote = false;
  int lab_sessions = 0;
  double lab_idle = 5.0, lab_busy_poll = 0;
  int lab_priority = 80;
  double lab_dt = 0, lab_command = std::numeric_limits<double>::quiet_NaN();
  bool lab_command_dof = false;
  auto* lab = app.add_subcommand("lab", "Run the emulated rig (actuator, specimen, sensors) of a scenario as its own process, serving the lab link (UDP) or the OpenFresco SimApp protocol (TCP)");
  lab->add_option("scenario", path, "Scenario file (.toml)")->required();
  lab->add_option("--set", sets, "Override a scenario key: key=value (TOML value); repeatable");
  lab->add_option("--listen", lab_listen, "Serve the lab link on HOST:PORT (UDP; loopback unless --allow-remote)");
  lab->add_option("--simapp", lab_simapp, "Serve the damper as an OpenFresco/OpenSees SimApp specimen on HOST:PORT (TCP)");
  lab->add_option("--faults", lab_faults, "Inject link faults into the replies: drop=P,dup=P,reorder=P,stall_at=S,stall=S,seed=N");
  lab->add_flag("--allow-remote", lab_allow_remote, "Allow binding a non-loopback address");
  lab->add_option("--sessions", lab_sessions, "Serve this many sessions, then exit (default: until interrupted)")->check(CLI::Range(0, 1000000));
  lab->add_option("--rt-priority", lab_priority, "SCHED_FIFO priority of the serving thread (0: do not ask; default 80)")->check(CLI::Range(0, 99));
  auto* lab_dt_opt = lab->add_option("--dt", lab_dt, "--simapp: time step (s) of a client that sends no time (OpenFresco's C or MATLAB genericClient); such a client is refused without it")->check(CLI::Range(1e-9, 3600.0));
  auto* lab_command_opt = lab->add_option("--command", lab_command, "--simapp: the damper command (A for MR dampers), instead of the scenario's control case")->check(CLI::Range(-1e6, 1e6));
  auto* lab_command_dof_opt = lab->add_flag("--command-dof", lab_command_dof, "--simapp: the client sends 2 DOF, DOF 2's displacement being the damper command (A)");
  lab->add_option("--link-busy-poll", lab_busy_poll, "Poll for the next COMMAND without blocking in a window of this part of the period around its due time (0 to 1; default 0)")->check(BusyPollCheck());
  lab->add_option("--idle-timeout", lab_idle, "Seconds without a datagram that end a session (default 5)")->check(CLI::Range(0.01, 86400.0));

  std::string recover_in, recover_out;
  auto* recover = app.add_subcommand("recover", "Turn the signals.journal of an interrupted or killed run into signals.h5");
  recover->add_option("journal", recover_in, "Run directory or its signals.journal")->required();
  recover->add_option("--out", recover_out, "HDF5 file to write (default: signals.h5 beside the journal)");

  auto* table = app.add_subcommand("table", "Run variants and print their table (building: seed 002 Table 1; rail_hil: seed 003 Table 5; rotor_rtds: a line per variant)");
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
  std::string plot_compare;
  plot->add_option("--compare", plot_compare,
                   "A second run directory: its interface-error spectrum beside DIR's in rtds_instability_spectrum.png "
                   "(seed 000 Fig. 14, stable against unstable)");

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

  std::string export_mat, export_out;
  auto* exp = app.add_subcommand("export", "Convert a run directory (signals.h5 + summary.json) to another format");
  exp->add_option("--mat", export_mat, "Run directory to write as a MATLAB .mat file (MAT v5, compressed)")->required();
  exp->add_option("--out", export_out, "The .mat file to write (default DIR/<dir name>.mat)");

  // The first word names the command: an unknown one (or none) is named with the list of commands
  // (CLI11 alone would say "A subcommand is required" or that the word was not expected).
  {
    std::vector<std::string> commands;
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
      commands.push_back(sub->get_name());
    const std::string first = argc > 1 ? argv[1] : "";
    if (first.empty() ||
        (first[0] != '-' && std::find(commands.begin(), commands.end(), first) == commands.end())) {
      std::cerr << "rths: error: " << rths::apps::CommandError(first, commands) << "\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  try {
    if (*run) {
      run_opts.link.policy = link_policy == "extrapolate" ? rths::lablink::MissingPolicy::kExtrapolate
                                                          : rths::lablink::MissingPolicy::kHold;
      run_opts.link.reply_timeout_s *= 1e-3;
      return CmdRun(path, sets, out, csv, quiet, run_opts, dash);
    }
    if (*lab) {
      if (lab_listen.empty() == lab_simapp.empty())
        throw rths::ConfigError("rths lab needs exactly one of --listen HOST:PORT (lab link) or --simapp HOST:PORT (SimApp)");
      if (lab_simapp.empty() && (lab_dt_opt->count() || lab_command_opt->count() || lab_command_dof_opt->count()))
        throw rths::ConfigError(fmt::format("rths lab: {} applies to --simapp only",
                                            lab_dt_opt->count() ? "--dt" : lab_command_opt->count() ? "--command" : "--command-dof"));
      return CmdLab(path, sets, lab_listen, lab_simapp, lab_faults, lab_allow_remote, lab_sessions, lab_idle, lab_priority,
                    lab_dt, lab_command, lab_command_dof, lab_busy_poll);
    }
    if (*recover) return CmdRecover(recover_in, recover_out);
    if (*table) return rths::apps::CmdTable(path, varies, sets, out, signals, quiet, &g_stop);
    if (*plot) return CmdPlot(plot_dir, out, plot_compare);
    if (*sweep) return rths::apps::CmdSweep(sweep_file, out, sweep_threads, quiet, !no_plots, &g_stop);
    if (*exp) return rths::apps::CmdExportMat(export_mat, export_out, std::cout);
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
