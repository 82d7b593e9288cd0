// rths core: in-memory signal recording with named channels and units.
//
// Channels are declared at configure time with a capacity (number of samples); the step path
// writes one value per channel per sample through integer handles (Set, Commit), which never
// allocates. Writers (HDF5, CSV, .mat) read the committed samples afterwards.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace rths {

class Recording {
 public:
  using Channel = int;

  // Declares a channel; returns its handle. Configure time only.
  Channel Add(std::string name, std::string unit, std::string description);
  // Allocates storage for `samples` samples in every channel. Configure time only.
  void Reserve(std::size_t samples);

  // Step path: write the value of one channel for the sample being built, then Commit it.
  void Set(Channel c, double value) noexcept { pending_[static_cast<std::size_t>(c)] = value; }
  // Appends the pending sample; returns false (and counts an overflow) when full.
  bool Commit() noexcept;

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  std::size_t overflows() const { return overflows_; }
  std::size_t channel_count() const { return names_.size(); }
  const std::string& name(Channel c) const { return names_[static_cast<std::size_t>(c)]; }
  const std::string& unit(Channel c) const { return units_[static_cast<std::size_t>(c)]; }
  const std::string& description(Channel c) const { return descriptions_[static_cast<std::size_t>(c)]; }
  // Committed samples of one channel.
  std::span<const double> data(Channel c) const {
    return {data_[static_cast<std::size_t>(c)].data(), size_};
  }
  // Handle of a channel by name, or -1.
  Channel Find(std::string_view name) const;
  void Clear() noexcept { size_ = 0; overflows_ = 0; }
  // A copy holding the channels and the first min(n, size()) samples (configure/report time).
  Recording Head(std::size_t n) const;

 private:
  std::vector<std::string> names_, units_, descriptions_;
  std::vector<std::vector<double>> data_;
  std::vector<double> pending_;
  std::size_t size_ = 0, capacity_ = 0, overflows_ = 0;
};

}  // namespace rths
