// rths CLI: helpers shared by the subcommands (progress output, output-directory names).
#pragma once

#include <functional>
#include <string>

namespace rths::apps {

// A progress bar on a terminal, plain progress lines (every 25 %) otherwise; empty when quiet.
std::function<void(double fraction)> MakeProgress(bool quiet, const std::string& label);

// Local time as YYYYmmdd-HHMMSS, for default run directories.
std::string Timestamp();

}  // namespace rths::apps
