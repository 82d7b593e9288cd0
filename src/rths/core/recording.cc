#include "rths/core/recording.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rths {

Recording::Channel Recording::Add(std::string name, std::string unit, std::string description) {
  if (Find(name) >= 0) throw std::logic_error("Recording: duplicate channel " + name);
  names_.push_back(std::move(name));
  units_.push_back(std::move(unit));
  descriptions_.push_back(std::move(description));
  data_.emplace_back(capacity_, 0.0);
  pending_.push_back(std::nan(""));
  return static_cast<Channel>(names_.size() - 1);
}

void Recording::Reserve(std::size_t samples) {
  capacity_ = samples;
  for (auto& d : data_) d.assign(samples, 0.0);
  size_ = 0;
}

bool Recording::Commit() noexcept {
  if (size_ >= capacity_) {
    ++overflows_;
    return false;
  }
  for (std::size_t c = 0; c < data_.size(); ++c) data_[c][size_] = pending_[c];
  ++size_;
  if (sink_) sink_->OnCommit(pending_);
  return true;
}

Recording Recording::Head(std::size_t n) const {
  Recording r;
  r.names_ = names_;
  r.units_ = units_;
  r.descriptions_ = descriptions_;
  r.size_ = std::min(n, size_);
  r.capacity_ = r.size_;
  r.data_.reserve(data_.size());
  for (const auto& d : data_) r.data_.emplace_back(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(r.size_));
  r.pending_.assign(names_.size(), std::nan(""));
  return r;
}

Recording::Channel Recording::Find(std::string_view name) const {
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return static_cast<Channel>(i);
  return -1;
}

}  // namespace rths
