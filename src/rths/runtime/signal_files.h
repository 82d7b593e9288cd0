// rths runtime: writing a run's recording to files (HDF5 and CSV).
//
// signals.h5 layout (read by rths plot and the Python tools):
//   root attributes: scenario (string), rate_hz (double), rths_version (string), plus any extra
//                    string attributes given;
//   /signals/<channel>: 1-D float64 dataset, one per channel, with string attributes `unit` and
//                    `description`; all channels have the same length;
//   /<group>/<channel>: further recordings in the same layout (e.g. /realtime/: the real-time
//                    executive's per-step figures, one sample per step), when given.
#pragma once

#include <map>
#include <string>

#include "rths/core/recording.h"

namespace rths::runtime {

struct SignalFileInfo {
  std::string scenario;
  double rate_hz = 0;
  std::map<std::string, std::string> attributes;
  // Further groups: name → recording (not owned; must outlive the write).
  std::map<std::string, const Recording*> groups = {};
};

// Throws std::runtime_error naming the path when the file cannot be written.
void WriteSignalsHdf5(const std::string& path, const Recording& rec, const SignalFileInfo& info);
// One header row "name [unit]", one row per sample, full double precision.
void WriteSignalsCsv(const std::string& path, const Recording& rec);

// Reads back the channel names and data of an rths signals.h5 (used by tests and tools).
std::map<std::string, std::vector<double>> ReadSignalsHdf5(const std::string& path);

}  // namespace rths::runtime
