// rths CLI: helpers shared by the subcommands (progress output, output-directory names).
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace rths::apps {

// A progress bar on a terminal, plain progress lines (every 25 %) otherwise; empty when quiet.
std::function<void(double fraction)> MakeProgress(bool quiet, const std::string& label);

// Local time as YYYYmmdd-HHMMSS, for default run directories.
std::string Timestamp();

// The path of `file` in the directory of the running executable (/proc/self/exe, symbolic links
// resolved; the current directory if that cannot be read): where the modules that rths loads on
// demand live (librths_mpi.so, librths_dashboard.so).
std::string BesideExecutable(const std::string& file);

// The one-line error for a command line whose first word is not one of `commands` (`given` empty:
// no command at all), e.g.
//   unknown command 'frobnicate'; commands: run, lab, ... (rths --help describes them)
// with "did you mean 'run'?" when a command is within two edits of `given`.
std::string CommandError(std::string_view given, const std::vector<std::string>& commands);

}  // namespace rths::apps
