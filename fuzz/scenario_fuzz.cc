// libFuzzer target: the scenario parser. The input is written to a temporary .toml file (the
// parser's entry point takes a path) and read as `rths run` reads it: LoadScenario, then the
// reader of the scenario's kind (rail HIL, rotor RTDS, or the hybrid-test builder).
//
// Bad input must end in rths::ConfigError (or std::runtime_error) with a message; any other
// exception, a crash, a sanitizer report or a hang is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>

#include "rths/core/error.h"
#include "rths/scenario/build.h"
#include "rths/scenario/characterization.h"
#include "rths/scenario/rail_hil.h"
#include "rths/scenario/rotor_rtds.h"
#include "rths/scenario/scenario.h"

namespace {

const std::string& TempPath() {
  static const std::string path = [] {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir && *dir ? dir : "/tmp") + "/rths_scenario_fuzz_" + std::to_string(getpid()) + ".toml";
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64 * 1024) return 0;
  const std::string& path = TempPath();
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  } else {
    std::abort();
  }
  namespace sc = rths::scenario;
  try {
    const sc::Scenario s = sc::LoadScenario(path);
    if (sc::IsRailHil(s)) {
      (void)sc::ReadRailHil(s);
    } else if (sc::IsRotorRtds(s)) {
      (void)sc::ReadRotorRtds(s);
    } else if (!sc::IsCharacterization(s)) {
      (void)sc::BuildTest(s);
    }
  } catch (const rths::ConfigError&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
