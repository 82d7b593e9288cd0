#include "table.h"

#include "cli_util.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>

#include "rths/scenario/scenario.h"
#include "rths/scenario/table.h"

namespace rths::apps {

int CmdTable(const std::string& path, const std::vector<std::string>& varies,
             const std::vector<std::string>& sets, std::string out, bool signals, bool quiet,
             const std::atomic<const char*>* stop_flag) {
  std::vector<scenario::Vary> v;
  for (const auto& a : varies) v.push_back(scenario::ParseVary(a));
  if (out.empty()) {
    out = fmt::format("runs/{}-table-{}", std::filesystem::path(path).stem().string(), Timestamp());
  }
  scenario::TableOptions o;
  o.out_dir = out;
  o.write_signals = signals;
  o.stop_flag = stop_flag;
  if (!quiet) {
    const bool tty = isatty(STDERR_FILENO);
    o.progress = [tty](const std::string& label, double f) {
      if (tty) {
        std::fprintf(stderr, "\r%-60s %3d%%", label.c_str(), static_cast<int>(f * 100));
        if (f >= 1.0) std::fprintf(stderr, "\r%-66s\r", "");
      } else if (f >= 1.0) {
        std::fprintf(stderr, "%s: done\n", label.c_str());
      }
      std::fflush(stderr);
    };
  }
  auto r = scenario::RunTable(path, v, sets, o);
  std::cout << r.text;
  std::cout << "written: " << out << "/ (table.csv, table.json, table.txt, <variant>/summary.json)\n";
  return r.exit_code;
}

}  // namespace rths::apps
