#include "rths/control/controller.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace rths::control {
namespace {

std::string Names(std::span<const LiveGain> gains) {
  std::string s;
  for (const LiveGain& g : gains) s += (s.empty() ? "" : ", ") + g.name;
  return s.empty() ? "none" : s;
}

}  // namespace

LiveGainSet::LiveGainSet(std::string owner, std::vector<LiveGain> gains)
    : owner_(std::move(owner)), gains_(std::move(gains)), sources_(gains_.size(), nullptr) {
  for (std::size_t i = 0; i < gains_.size(); ++i) {
    const LiveGain& g = gains_[i];
    if (g.name.empty()) throw std::invalid_argument(fmt::format("controller {}: live gain {} has no name", owner_, i));
    for (std::size_t j = 0; j < i; ++j)
      if (gains_[j].name == g.name)
        throw std::invalid_argument(fmt::format("controller {}: live gain {} declared twice", owner_, g.name));
    if (!std::isfinite(g.min) || !std::isfinite(g.max) || !(g.min <= g.design && g.design <= g.max))
      throw std::invalid_argument(fmt::format("controller {}: live gain {}: design value {} outside [{}, {}]", owner_,
                                              g.name, g.design, g.min, g.max));
  }
}

void LiveGainSet::Bind(std::string_view name, const std::atomic<double>* source) {
  for (std::size_t i = 0; i < gains_.size(); ++i) {
    if (gains_[i].name == name) {
      sources_[i] = source;
      return;
    }
  }
  throw std::invalid_argument(fmt::format("controller {}: no live gain \"{}\" (it has: {})", owner_, name,
                                          Names(gains_)));
}

void Controller::BindGain(std::string_view gain, const std::atomic<double>* /*source*/) {
  throw std::invalid_argument(fmt::format("controller {}: no live gain \"{}\" (it has: none)", name(), gain));
}

}  // namespace rths::control
