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

// Before a run file is written: removes the regular file at `path` if there is one (not a
// symbolic link, a directory or anything else), so that the file written next is a new inode.
// Truncating the old file in place instead waits for its pages to reach the disk when it was
// written moments ago (ext4 starts writing back a file replaced by truncation as soon as it is
// closed): 3-4 ms per file when a run rewrites the same --out directory (docs/performance.md).
// A file that cannot be removed is left for the open to report.
void RemoveOldRunFile(const std::string& path) noexcept;

// Throws std::runtime_error naming the path when the file cannot be written (the old file at
// path, if any, is replaced: RemoveOldRunFile).
void WriteSignalsHdf5(const std::string& path, const Recording& rec, const SignalFileInfo& info);
// One header row "name [unit]", one row per sample, full double precision.
void WriteSignalsCsv(const std::string& path, const Recording& rec);

// Reads back the channel names and data of an rths signals.h5 (used by tests and tools).
std::map<std::string, std::vector<double>> ReadSignalsHdf5(const std::string& path);

}  // namespace rths::runtime
