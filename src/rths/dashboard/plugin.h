// rths dashboard: the interface of librths_dashboard.so, the module that holds the live web
// dashboard (dashboard.h) for the `rths` program.
//
// The dashboard's HTTP server is Debian's libcpp-httplib, a shared library built with OpenSSL
// and brotli; linked into `rths`, those libraries were loaded and initialised by every command
// (1.8 ms of each start, docs/performance.md). `rths run --dashboard` loads the module (dlopen)
// beside the executable; every other command never maps it.
//
// Both sides are compiled from this tree with the same compiler and standard library, so the
// functions pass C++ objects; exceptions do not cross: an error comes back as its message and kind.
#pragma once

#include <string>

#include "rths/runtime/telemetry.h"

namespace rths::dashboard {

struct DashboardOptions;

// What rths_dashboard_create reports besides the dashboard.
struct PluginResult {
  std::string url, token;  // the page's address and the control token (dashboard.h)
  std::string error;       // set when the dashboard could not be created
  bool config_error = false;  // the error is the user's input (rths::ConfigError), not the system's
};

using CreateFn = runtime::LiveView* (*)(const DashboardOptions&, PluginResult&);
using DestroyFn = void (*)(runtime::LiveView*);

inline constexpr const char* kPluginFile = "librths_dashboard.so";
inline constexpr const char* kCreateSymbol = "rths_dashboard_create";
inline constexpr const char* kDestroySymbol = "rths_dashboard_destroy";

}  // namespace rths::dashboard
