#include "export_cmd.h"

#include <fmt/format.h>

#include "rths/matlab/mat_file.h"

namespace rths::apps {

int CmdExportMat(const std::string& run_dir, const std::string& out, std::ostream& os) {
  const matlab::ExportInfo info = matlab::ExportRunToMat(run_dir, out);
  os << fmt::format("written: {} ({} channels × {} samples, t, units, descriptions, channels, summary)\n", info.file,
                    info.channels, info.samples);
  for (const auto& [from, to] : info.renamed) os << fmt::format("  channel {} is the variable {}\n", from, to);
  return 0;
}

}  // namespace rths::apps
