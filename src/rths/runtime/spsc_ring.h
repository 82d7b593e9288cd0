// rths runtime: lock-free single-producer / single-consumer ring of fixed-width rows.
//
// The step thread (producer) pushes one row of `channel_count` doubles per sample; a writer
// thread (consumer) pops them in chunks. Capacity is a power of two of rows, allocated at
// construction; TryPush and PopChunk never allocate, lock or block.
//
// Every push attempt gets the next sequence number (0, 1, 2, ...), whether it is stored or not.
// A push into a full ring is dropped and counted (overflows()), never blocks the producer and is
// never silent: the consumer sees the gap in the sequence numbers. PopChunk returns only rows
// with consecutive sequence numbers, so a chunk is always a contiguous run of samples.
//
// Synchronisation (the classic Lamport queue): the producer owns head_, the consumer tail_;
// the producer writes the slot and then publishes head_ with release; the consumer reads head_
// with acquire, copies the slots, and frees them by publishing tail_ with release (which the
// producer reads with acquire before reusing a slot). Each side caches the other's index to touch
// the shared cache line only when the cached value says full / empty.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>
#include <span>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

namespace rths::runtime {

class SpscRing {
 public:
  // A contiguous run of rows taken by PopChunk: rows [first_seq, first_seq + rows).
  struct Chunk {
    std::uint64_t first_seq = 0;
    std::size_t rows = 0;
  };

  // capacity_rows: a power of two ≥ 2; channel_count ≥ 1. Throws std::invalid_argument.
  SpscRing(std::size_t capacity_rows, std::size_t channel_count)
      : capacity_(capacity_rows), mask_(capacity_rows - 1), channels_(channel_count) {
    if (capacity_rows < 2 || (capacity_rows & (capacity_rows - 1)) != 0)
      throw std::invalid_argument(
          fmt::format("SpscRing: capacity {} rows is not a power of two >= 2", capacity_rows));
    if (channel_count == 0) throw std::invalid_argument("SpscRing: channel_count must be >= 1");
    data_.assign(capacity_ * channels_, 0.0);
    seq_.assign(capacity_, 0);
  }
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  // Producer. Stores the row (which must have channel_count values; a row of another width is
  // dropped and counted like an overflow) and returns true, or counts an overflow and returns
  // false when the ring is full. Either way the row consumes one sequence number.
  bool TryPush(std::span<const double> row) noexcept {
    const std::uint64_t seq = next_seq_++;
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (row.size() != channels_) {
      overflows_.store(overflows_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
      return false;
    }
    if (head - cached_tail_ >= capacity_) {
      cached_tail_ = tail_.load(std::memory_order_acquire);
      if (head - cached_tail_ >= capacity_) {
        overflows_.store(overflows_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
        return false;
      }
    }
    const std::size_t slot = static_cast<std::size_t>(head & mask_);
    std::memcpy(&data_[slot * channels_], row.data(), channels_ * sizeof(double));
    seq_[slot] = seq;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Consumer. Copies up to max_rows rows (row-major, channel_count values each) into out, which
  // must hold max_rows * channel_count values, stopping before a gap in the sequence numbers.
  // Returns the run taken (rows == 0 when the ring is empty).
  Chunk PopChunk(std::span<double> out, std::size_t max_rows) noexcept {
    if (out.size() < max_rows * channels_) max_rows = out.size() / channels_;
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (cached_head_ == tail) cached_head_ = head_.load(std::memory_order_acquire);
    std::uint64_t available = cached_head_ - tail;
    if (available == 0 || max_rows == 0) return {};
    if (available > max_rows) available = max_rows;
    Chunk c;
    c.first_seq = seq_[static_cast<std::size_t>(tail & mask_)];
    std::size_t n = 0;
    for (; n < available; ++n) {
      const std::size_t slot = static_cast<std::size_t>((tail + n) & mask_);
      if (seq_[slot] != c.first_seq + n) break;  // a dropped row: end the run here
      std::memcpy(&out[n * channels_], &data_[slot * channels_], channels_ * sizeof(double));
    }
    c.rows = n;
    tail_.store(tail + n, std::memory_order_release);
    return c;
  }

  // Rows dropped because the ring was full (or had the wrong width). Any thread.
  std::uint64_t overflows() const noexcept { return overflows_.load(std::memory_order_relaxed); }
  // Rows waiting for the consumer (exact from the consumer thread, approximate elsewhere).
  std::size_t size_approx() const noexcept {
    return static_cast<std::size_t>(head_.load(std::memory_order_acquire) -
                                    tail_.load(std::memory_order_acquire));
  }
  std::size_t capacity() const noexcept { return capacity_; }
  std::size_t channel_count() const noexcept { return channels_; }

 private:
  static constexpr std::size_t kLine = 64;

  const std::size_t capacity_, mask_, channels_;
  std::vector<double> data_;
  std::vector<std::uint64_t> seq_;
  // Producer side.
  alignas(kLine) std::atomic<std::uint64_t> head_{0};
  std::uint64_t cached_tail_ = 0;
  std::uint64_t next_seq_ = 0;
  std::atomic<std::uint64_t> overflows_{0};
  // Consumer side.
  alignas(kLine) std::atomic<std::uint64_t> tail_{0};
  std::uint64_t cached_head_ = 0;
};

}  // namespace rths::runtime
