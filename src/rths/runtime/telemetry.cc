#include "rths/runtime/telemetry.h"

#include <fmt/format.h>

#include <chrono>
#include <stdexcept>

namespace rths::runtime {

TelemetryTap::TelemetryTap(std::size_t channel_count, RowConsumer* consumer, std::size_t ring_rows, double poll_s)
    : ring_(ring_rows, channel_count), consumer_(consumer), poll_s_(poll_s) {
  if (!consumer_) throw std::invalid_argument("TelemetryTap: no consumer");
  if (!(poll_s_ > 0 && poll_s_ <= 1))
    throw std::invalid_argument(fmt::format("TelemetryTap: poll_s = {}: allowed (0, 1] s", poll_s_));
  buffer_.resize(ring_rows * channel_count);
  thread_ = std::thread([this] { Loop(); });
}

TelemetryTap::~TelemetryTap() { Close(); }

void TelemetryTap::Close() {
  if (!thread_.joinable()) return;
  stop_.store(true);
  thread_.join();
  Drain();
}

bool TelemetryTap::Drain() {
  bool any = false;
  for (;;) {
    const auto c = ring_.PopChunk(buffer_, ring_.capacity());
    if (c.rows == 0) return any;
    any = true;
    consumer_->OnRows(c.first_seq, {buffer_.data(), c.rows * ring_.channel_count()}, c.rows);
  }
}

void TelemetryTap::Loop() {
  const auto poll = std::chrono::duration<double>(poll_s_);
  while (!stop_.load()) {
    if (!Drain()) std::this_thread::sleep_for(poll);
  }
}

}  // namespace rths::runtime
