#include "sweep_cmd.h"

#include "cli_util.h"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>

#include "rths/scenario/sweep.h"

namespace rths::apps {

int CmdSweep(const std::string& path, std::string out, int threads, bool quiet, bool plots,
             const std::atomic<const char*>* stop_flag) {
  const scenario::SweepSpec spec = scenario::ReadSweep(path);
  const std::string stem = std::filesystem::path(path).stem().string();
  if (out.empty()) out = !spec.out.empty() ? spec.out : fmt::format("runs/{}-{}", stem, Timestamp());
  scenario::SweepOptions o;
  o.threads = threads;
  o.stop_flag = stop_flag;
  o.progress = MakeProgress(quiet, stem);
  const scenario::SweepResult r = scenario::RunSweep(spec, o);
  const nlohmann::json j = scenario::WriteSweep(out, spec, r);
  const auto& c = j["counts"];
  std::cout << fmt::format("{}: {} grid points, {} feasible, {} computed, {} converged; {:.2f} s wall on {} threads{}\n",
                           stem, c["grid"].get<int>(), c["feasible"].get<int>(), c["computed"].get<int>(),
                           c["converged"].get<int>(), r.wall_s, r.threads, r.stopped ? " (stopped)" : "");
  std::cout << fmt::format("reference: J_XY {:.1f} N, peak damper force {:.2f} kN\n", r.reference.jxy,
                           r.reference.peak_force / 1e3);
  for (const char* n : {"O", "S", "N", "R"}) {
    const auto& p = j["points"][n];
    if (p.is_null()) {
      std::cout << fmt::format("  {}: none\n", n);
      continue;
    }
    std::string v;
    for (const auto& [k, x] : p["values"].items()) v += fmt::format(" {}={:.3f}", k, x.get<double>());
    std::cout << fmt::format("  {}:{}  J_XY {:.3f}  F_peak {:.3f}  |M_Z| {:.3f}\n", n, v, p["J_XY"].get<double>(),
                             p["F_peak"].get<double>(), p["hub_5rev"]["M_Z"].get<double>());
  }
  std::cout << "written: " << out << "/ (sweep.csv, sweep.json, points.h5)\n";
  if (plots && !r.stopped) {
    std::string cmd = fmt::format("PYTHONPATH='{}'${{PYTHONPATH:+:$PYTHONPATH}} '{}' -m rths.sweep_plot '{}'",
                                  RTHS_PYTHON_DIR, RTHS_PYTHON, out);
    int rc = std::system(cmd.c_str());
    if (rc != 0) std::cerr << "rths: warning: plotting failed; sweep.csv and sweep.json are written\n";
  }
  return r.stopped ? 3 : 0;
}

}  // namespace rths::apps
