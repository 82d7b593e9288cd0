// librths_dashboard.so (plugin.h): creates and destroys the Dashboard for `rths run --dashboard`.
#include "rths/dashboard/plugin.h"

#include <exception>

#include "rths/core/error.h"
#include "rths/dashboard/dashboard.h"

extern "C" {

// Returns the dashboard (serving) or nullptr with r.error set.
__attribute__((visibility("default"))) rths::runtime::LiveView* rths_dashboard_create(
    const rths::dashboard::DashboardOptions& options, rths::dashboard::PluginResult& r) {
  try {
    auto* d = new rths::dashboard::Dashboard(options);
    r.url = d->url();
    r.token = d->token();
    return d;
  } catch (const rths::ConfigError& e) {
    r.error = e.what();
    r.config_error = true;
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  return nullptr;
}

__attribute__((visibility("default"))) void rths_dashboard_destroy(rths::runtime::LiveView* view) {
  delete static_cast<rths::dashboard::Dashboard*>(view);
}

}  // extern "C"
