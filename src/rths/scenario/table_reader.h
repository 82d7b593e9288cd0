// rths scenario: typed, checked access to one TOML table of a scenario file.
//
// Every getter records the key as known; CheckUnknown() then rejects any key the reader was
// not asked for, naming it, the file and the keys that are allowed. Errors are one line:
//   scenarios/b.toml: key 'damper.substeps' = -1: must be an integer in [1, 1000]
#pragma once

#include <toml++/toml.h>

#include <Eigen/Dense>
#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace rths::scenario {

// The open end of a key's allowed range (TableReader::Number's lo, hi).
inline constexpr double kInf = std::numeric_limits<double>::infinity();

class TableReader {
 public:
  // t may be null (an absent table: every getter returns its default).
  TableReader(const toml::table* t, std::string file, std::string prefix);

  const std::string& file() const { return file_; }
  // Full dotted name of a key in this table, e.g. "damper.substeps".
  std::string Path(std::string_view key) const;
  bool Has(std::string_view key) const;
  bool present() const { return t_ != nullptr; }
  // The keys of this table in file order (none for an absent table).
  std::vector<std::string> Keys() const;

  double Number(std::string_view key, double def, double min, double max);
  double RequiredNumber(std::string_view key, double min, double max);
  std::optional<double> OptionalNumber(std::string_view key, double min, double max);
  std::int64_t Integer(std::string_view key, std::int64_t def, std::int64_t min, std::int64_t max);
  bool Bool(std::string_view key, bool def);
  // allowed empty: any string.
  std::string String(std::string_view key, std::string_view def,
                     const std::vector<std::string>& allowed = {});
  std::optional<std::string> OptionalString(std::string_view key);
  std::vector<double> NumberArray(std::string_view key, std::size_t expected_size = 0);
  Eigen::MatrixXd Matrix(std::string_view key);  // array of equal-length number arrays
  TableReader Sub(std::string_view key);         // sub-table (absent: empty reader)
  // Marks keys as known without reading them (tables read elsewhere).
  void Accept(std::string_view key) { known_.insert(std::string(key)); }

  // Throws ConfigError on the first key that no getter asked for.
  void CheckUnknown() const;

  [[noreturn]] void Fail(std::string_view key, std::string_view problem,
                         std::string_view allowed = {}) const;

 private:
  const toml::node* Node(std::string_view key);
  std::string Show(std::string_view key) const;

  const toml::table* t_;
  std::string file_, prefix_;
  std::set<std::string> known_;
};

// Renders a TOML node as it would appear in a file (strings quoted), for error messages.
std::string ShowNode(const toml::node& n);

// Applies one "--set key=value" override to a parsed scenario: the value is parsed as a TOML
// value (numbers, booleans, arrays, quoted strings); a bare word that is not valid TOML is
// taken as a string (so --set control=passive_on works). Dotted keys create sub-tables.
void ApplyOverride(toml::table& root, std::string_view assignment, std::string_view origin);

}  // namespace rths::scenario
