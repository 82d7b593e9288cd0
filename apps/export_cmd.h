// rths CLI: `rths export --mat DIR [--out FILE.mat]` — a run directory (signals.h5 + summary.json)
// as a MATLAB .mat file (MAT v5, compressed; layout in docs/matlab.md).
#pragma once

#include <ostream>
#include <string>

namespace rths::apps {

int CmdExportMat(const std::string& run_dir, const std::string& out, std::ostream& os);

}  // namespace rths::apps
