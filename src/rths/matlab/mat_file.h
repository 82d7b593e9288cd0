// rths matlab: MATLAB .mat exchange through matio (docs/matlab.md).
//
// Writing (ExportRunToMat, `rths export --mat DIR`): a run directory (signals.h5 + summary.json)
// becomes one MAT v5 file (zlib-compressed, the layout MATLAB calls -v7, read by MATLAB, Octave
// and scipy.io.loadmat; v7.3 is HDF5 and scipy cannot read it):
//   t                 N×1 double, s: the recording's channel "t" when it has one (every rths run
//                     records it), else sample k at k / rate_hz (signals.h5 attribute rate_hz)
//   <channel>         N×1 double per channel of /signals, named MatlabName(channel)
//   units             struct, one char field per channel (the channel's unit)
//   descriptions      struct, one char field per channel
//   channels          struct mapping each MATLAB name to the original channel name
//   summary           summary.json as a nested struct: objects → structs, arrays of numbers →
//                     1×n double rows, strings → char, booleans → logical, null → [] (0×0
//                     double), other arrays → 1×n cells; keys made valid names by MatlabName
//   realtime          (when signals.h5 has /realtime) a struct of N×1 doubles, the executive's
//                     per-step figures
//   rths_version, scenario, rate_hz
// MatlabName: a valid MATLAB identifier — characters outside [A-Za-z0-9_] become '_', a name not
// starting with a letter gets the prefix "x", at most 63 characters; a clash after sanitizing
// (or with t, units, descriptions, channels, summary, realtime, rths_version, scenario, rate_hz)
// gets the suffix _2, _3, ...
//
// Reading (MatFile): variables by name, with errors that name the file, the variable and what is
// wrong (missing: lists the variables present; wrong class; wrong shape); a file that is not a
// MAT file is reported as such. Numeric classes double and single are accepted (and integer
// classes, converted to double); logical, char, struct and cell are not numbers.
// Configure/analysis time only (allocates, throws).
#pragma once

#include <nlohmann/json.hpp>

#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace rths::matlab {

// The MATLAB identifier for `name` (see the header comment); `taken` holds names already used and
// receives the result.
std::string MatlabName(const std::string& name, std::set<std::string>* taken = nullptr);

// A numeric variable read as double, column-major (MATLAB order): element (i, j) at i + j·rows.
struct MatMatrix {
  std::string name;
  std::size_t rows = 0, cols = 0;
  std::vector<double> data;
  double at(std::size_t i, std::size_t j) const { return data[i + j * rows]; }
  bool is_vector() const { return rows == 1 || cols == 1; }
  std::size_t length() const { return rows * cols; }
};

// A .mat file opened for reading. Throws rths::ConfigError ("<file>: not a MATLAB .mat file ...")
// when the file is missing or not a MAT v4/v5/v7/v7.3 file.
class MatFile {
 public:
  explicit MatFile(const std::string& path);
  ~MatFile();
  MatFile(const MatFile&) = delete;
  MatFile& operator=(const MatFile&) = delete;

  const std::string& path() const { return path_; }
  // Variable names in file order, and their class ("double", "char", "struct", ...) and size
  // ("1000x2").
  const std::vector<std::string>& names() const { return names_; }
  bool Has(const std::string& name) const;
  std::string ClassOf(const std::string& name) const;
  std::string SizeOf(const std::string& name) const;
  // "ag (double 1000x1), t (double 1000x1)".
  std::string Listing() const;

  // A numeric 2-D variable. Errors: missing (lists the variables), not numeric (names the class),
  // more than two dimensions, complex, empty, non-finite values. `what` says what the variable is
  // for, e.g. "excitation.variable" (the scenario key that named it).
  MatMatrix Matrix(const std::string& name, const std::string& what) const;
  // A numeric vector (1×N or N×1) of at least min_length values; otherwise the shape error says
  // "expected a vector (N×1 or 1×N) ..." with `shape_hint` appended.
  std::vector<double> Vector(const std::string& name, const std::string& what, std::size_t min_length = 1,
                             const std::string& shape_hint = "") const;
  // A real scalar (1×1).
  double Scalar(const std::string& name, const std::string& what) const;

  [[noreturn]] void Fail(const std::string& name, const std::string& what, const std::string& problem) const;

 private:
  std::string path_;
  void* mat_ = nullptr;  // mat_t*
  std::vector<std::string> names_;
  std::map<std::string, std::pair<std::string, std::string>> info_;  // name → class, size
};

// --- writing -----------------------------------------------------------------------------------

struct MatChannel {
  std::string name;  // original name (sanitized on writing)
  std::string unit, description;
  std::vector<double> data;
};

struct RunSignals {
  std::string scenario;
  std::string rths_version;
  double rate_hz = 0;
  std::vector<MatChannel> signals;   // /signals
  std::vector<MatChannel> realtime;  // /realtime (may be empty)
};

// Reads an rths signals.h5 (runtime/signal_files.h layout) with units and descriptions.
// Throws std::runtime_error naming the file when it is not one.
RunSignals ReadRunSignals(const std::string& path);

struct ExportInfo {
  std::string file;
  std::size_t channels = 0, samples = 0;
  std::map<std::string, std::string> renamed;  // channel → MATLAB name, where they differ
};

// Writes `out` (MAT v5, compressed) from the run: see the header comment. summary may be null
// (no `summary` variable then).
ExportInfo WriteRunMat(const std::string& out, const RunSignals& run, const nlohmann::json& summary);

// `rths export --mat DIR [--out FILE]`: DIR/signals.h5 and DIR/summary.json → FILE (default
// DIR/<dir name>.mat). Errors naming the missing file are ConfigErrors.
ExportInfo ExportRunToMat(const std::string& run_dir, std::string out = "");

}  // namespace rths::matlab
