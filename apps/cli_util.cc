#include "cli_util.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>

namespace rths::apps {

std::function<void(double)> MakeProgress(bool quiet, const std::string& label) {
  if (quiet) return {};
  const bool tty = isatty(STDERR_FILENO);
  auto last = std::make_shared<int>(-1);
  return [tty, last, label](double f) {
    int pct = static_cast<int>(f * 100.0 + 1e-9);
    if (tty) {
      if (pct == *last) return;
      *last = pct;
      int w = 30, filled = pct * w / 100;
      std::fprintf(stderr, "\r%s [%s%s] %3d%%", label.c_str(), std::string(filled, '#').c_str(),
                   std::string(w - filled, '.').c_str(), pct);
      if (pct >= 100) std::fprintf(stderr, "\n");
    } else {
      int bucket = pct / 25;
      if (bucket == *last) return;
      *last = bucket;
      std::fprintf(stderr, "%s: %d%%\n", label.c_str(), bucket * 25);
    }
    std::fflush(stderr);
  };
}

std::string BesideExecutable(const std::string& file) {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ((ec ? std::filesystem::path(".") : exe.parent_path()) / file).string();
}

std::string Timestamp() {
  std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&t));
  return buf;
}

namespace {

// Levenshtein distance (insertions, deletions, substitutions of one character each).
std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string CommandError(std::string_view given, const std::vector<std::string>& commands) {
  std::string list;
  for (const std::string& c : commands) list += (list.empty() ? "" : ", ") + c;
  if (given.empty())
    return "a command is required; commands: " + list + " (rths --help describes them)";
  std::string msg = "unknown command '" + std::string(given) + "'";
  std::string best;
  std::size_t best_d = 3;  // suggest only within two edits
  for (const std::string& c : commands) {
    const std::size_t d = EditDistance(given, c);
    if (d < best_d) best_d = d, best = c;
  }
  if (!best.empty()) msg += "; did you mean '" + best + "'?";
  return msg + "; commands: " + list + " (rths --help describes them)";
}

}  // namespace rths::apps
