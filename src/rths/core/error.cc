#include "rths/core/error.h"

#include <fmt/format.h>

namespace rths {

std::string FormatConfigMessage(std::string_view file, std::string_view key,
                                std::string_view value, std::string_view problem,
                                std::string_view allowed) {
  std::string m;
  if (!file.empty()) {
    m += file;
    m += ": ";
  }
  if (!key.empty()) {
    m += "key '";
    m += key;
    m += "'";
    if (!value.empty()) {
      m += " = ";
      m += value;
    }
    m += ": ";
  } else if (!value.empty()) {
    m += value;
    m += ": ";
  }
  m += problem;
  if (!allowed.empty()) {
    m += "; allowed: ";
    m += allowed;
  }
  return m;
}

ConfigError ConfigError::At(std::string_view file, std::string_view key, std::string_view value,
                            std::string_view problem, std::string_view allowed) {
  return ConfigError(FormatConfigMessage(file, key, value, problem, allowed));
}

void RequireValue(bool ok, std::string_view where, std::string_view key, double value,
                  std::string_view problem) {
  if (!ok) throw ConfigError::At(where, key, fmt::format("{}", value), problem);
}

void RequireInRange(bool ok, std::string_view file, std::string_view prefix, std::string_view field,
                    double value, std::string_view allowed) {
  if (ok) return;
  std::string key(prefix);
  key += ".";
  key += field;
  throw ConfigError::At(file, key, fmt::format("{}", value), "out of range", allowed);
}

}  // namespace rths
