// rths core: configuration errors and step-path fault values.
//
// Configure-time errors are exceptions whose message names the file, the key, the offending
// value and what is allowed, in one line:
//   scenarios/x.toml: key 'control' = "foo": unknown control; allowed: uncontrolled, passive_off, ...
// The step path never throws: it reports faults as values (see Fault).
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace rths {

// A bad input (scenario, record, parameter file, command-line value). The CLI maps it to exit 2.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& message) : std::runtime_error(message) {}

  // "<file>: key '<key>' = <value>: <problem>; allowed: <allowed>" (parts left out when empty).
  static ConfigError At(std::string_view file, std::string_view key, std::string_view value,
                        std::string_view problem, std::string_view allowed = {});
};

// Throws ConfigError::At(file, "<prefix>.<field>", value, "out of range", allowed) unless ok:
// the check of a parameter struct's Validate(file, prefix).
void RequireInRange(bool ok, std::string_view file, std::string_view prefix, std::string_view field,
                    double value, std::string_view allowed);

// Throws ConfigError::At(where, key, value, problem) unless ok: the check of one numeric key.
void RequireValue(bool ok, std::string_view where, std::string_view key, double value,
                  std::string_view problem);

// Composes the one-line message used by ConfigError::At.
std::string FormatConfigMessage(std::string_view file, std::string_view key,
                                std::string_view value, std::string_view problem,
                                std::string_view allowed);

}  // namespace rths
