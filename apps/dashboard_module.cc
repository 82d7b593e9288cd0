#include "dashboard_module.h"

#include <dlfcn.h>
#include <fmt/format.h>

#include <stdexcept>

#include "rths/core/error.h"
#include "cli_util.h"
#include "rths/dashboard/plugin.h"

namespace rths::apps {

DashboardModule::DashboardModule(const dashboard::DashboardOptions& options) {
  const std::string module = BesideExecutable(dashboard::kPluginFile);
  // RTLD_LOCAL: the module's copies of the rths libraries it links stay its own.
  void* h = dlopen(module.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) throw std::runtime_error(fmt::format("--dashboard: cannot load {}: {}", module, dlerror()));
  auto create = reinterpret_cast<dashboard::CreateFn>(dlsym(h, dashboard::kCreateSymbol));
  destroy_ = reinterpret_cast<dashboard::DestroyFn>(dlsym(h, dashboard::kDestroySymbol));
  if (!create || !destroy_)
    throw std::runtime_error(fmt::format("--dashboard: {}: no symbol {}", module,
                                         create ? dashboard::kDestroySymbol : dashboard::kCreateSymbol));
  dashboard::PluginResult r;
  view_ = create(options, r);
  if (!view_) {
    if (r.config_error) throw ConfigError(r.error);
    throw std::runtime_error(r.error);
  }
  url_ = std::move(r.url);
  token_ = std::move(r.token);
}

DashboardModule::~DashboardModule() {
  if (view_) destroy_(view_);
}

}  // namespace rths::apps
