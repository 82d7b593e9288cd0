// rths CLI: the live dashboard of `rths run --dashboard`, from librths_dashboard.so beside the
// executable (dashboard/plugin.h), loaded only by a run that asks for it.
#pragma once

#include <memory>
#include <string>

#include "rths/dashboard/dashboard.h"
#include "rths/runtime/telemetry.h"

namespace rths::apps {

class DashboardModule {
 public:
  // Loads the module and starts serving. Throws rths::ConfigError for the user's input (the
  // endpoint) and std::runtime_error naming the module when it cannot be loaded, or the address
  // when it cannot be bound: the same errors as constructing the Dashboard in the program.
  explicit DashboardModule(const dashboard::DashboardOptions& options);
  ~DashboardModule();  // stops serving; the module stays mapped until exit
  DashboardModule(const DashboardModule&) = delete;
  DashboardModule& operator=(const DashboardModule&) = delete;

  runtime::LiveView* view() const { return view_; }
  const std::string& url() const { return url_; }
  const std::string& token() const { return token_; }

 private:
  runtime::LiveView* view_ = nullptr;
  void (*destroy_)(runtime::LiveView*) = nullptr;
  std::string url_, token_;
};

}  // namespace rths::apps
