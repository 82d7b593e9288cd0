#include "cli_util.h"

#include <unistd.h>

#include <cstdio>
#include <ctime>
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

std::string Timestamp() {
  std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&t));
  return buf;
}

}  // namespace rths::apps
