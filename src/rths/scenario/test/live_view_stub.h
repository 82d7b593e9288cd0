// A live view for the scenario tests: keeps the run's parameter registry and operator stop (what
// the dashboard gets) and counts the rows it is fed.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <span>

#include "rths/runtime/parameters.h"
#include "rths/runtime/telemetry.h"

namespace rths::scenario::test_support {

class View final : public runtime::LiveView, runtime::RowConsumer {
 public:
  void BeginRun(const runtime::LiveRun& run) override {
    params = run.parameters;
    stop = run.stop;
  }
  runtime::RowConsumer* rows() override { return this; }
  void EndRun(const nlohmann::json&) override { ended = true; }
  void OnRows(std::uint64_t, std::span<const double>, std::size_t n) override { rows_seen += n; }
  runtime::ParameterRegistry* params = nullptr;
  std::function<void()> stop;
  std::uint64_t rows_seen = 0;
  bool ended = false;
};

}  // namespace rths::scenario::test_support
