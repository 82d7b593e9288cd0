#include "rths/runtime/spsc_ring.h"

#include <gtest/gtest.h>

#include <array>
#include <thread>
#include <vector>

#include "rths/core/testing/limit_malloc.h"

namespace rths::runtime {
namespace {

TEST(SpscRing, RejectsACapacityThatIsNotAPowerOfTwo) {
  EXPECT_THROW(SpscRing(1000, 2), std::invalid_argument);
  EXPECT_THROW(SpscRing(1, 2), std::invalid_argument);
  EXPECT_THROW(SpscRing(8, 0), std::invalid_argument);
  try {
    SpscRing r(12, 2);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("12"), std::string::npos) << e.what();
  }
}

TEST(SpscRing, FullRingDropsAndCountsAndTheGapIsVisibleToTheConsumer) {
  SpscRing r(4, 2);
  testing::AllocationCounter alloc;
  // 6 pushes into 4 slots: seq 4 and 5 are dropped.
  for (int k = 0; k < 6; ++k) {
    const std::array<double, 2> row{double(k), 10.0 * k};
    EXPECT_EQ(r.TryPush(row), k < 4);
  }
  EXPECT_EQ(r.overflows(), 2u);
  std::array<double, 16> out{};
  auto c = r.PopChunk(out, 3);
  EXPECT_EQ(c.first_seq, 0u);
  ASSERT_EQ(c.rows, 3u);
  EXPECT_EQ(out[4], 2.0);
  EXPECT_EQ(out[5], 20.0);
  // seq 6 is stored after the slot of seq 3; the consumer gets 3, then (after the gap) 6.
  const std::array<double, 2> row6{6.0, 60.0};
  EXPECT_TRUE(r.TryPush(row6));
  c = r.PopChunk(out, 8);
  EXPECT_EQ(c.first_seq, 3u);
  EXPECT_EQ(c.rows, 1u);
  c = r.PopChunk(out, 8);
  EXPECT_EQ(c.first_seq, 6u);
  EXPECT_EQ(c.rows, 1u);
  EXPECT_EQ(out[1], 60.0);
  EXPECT_EQ(r.PopChunk(out, 8).rows, 0u);
  // A row of the wrong width is dropped and counted, never read past.
  const std::array<double, 3> wide{1, 2, 3};
  EXPECT_FALSE(r.TryPush(wide));
  EXPECT_EQ(r.overflows(), 3u);
  EXPECT_EQ(alloc.count(), 0u);
}

// Two threads, 1e6 rows carrying their sequence number: every row arrives once, in order, with
// its own values, or is counted as dropped. The producer alternates blocks of 10 000 rows that
// wait for room (so that both threads run at once on a nearly full ring) with blocks pushed
// flat out (so that the ring overflows).
TEST(SpscRing, TwoThreadsEveryRowArrivesInOrderOrIsCountedAsDropped) {
  constexpr std::uint64_t kRows = 1'000'000;
  constexpr std::size_t kChannels = 3;
  SpscRing r(1024, kChannels);
  std::atomic<bool> done{false};
  std::thread producer([&] {
    std::array<double, kChannels> row{};
    for (std::uint64_t k = 0; k < kRows; ++k) {
      if ((k / 10'000) % 2 == 0)
        while (r.size_approx() >= r.capacity()) std::this_thread::yield();
      row = {double(k), -double(k), 0.5 * double(k)};
      r.TryPush(row);
    }
    done.store(true, std::memory_order_release);
  });
  std::vector<double> out(256 * kChannels);
  std::uint64_t received = 0, next_min = 0, bad = 0, chunks = 0;
  for (;;) {
    const bool finished = done.load(std::memory_order_acquire);
    auto c = r.PopChunk(out, 256);
    if (c.rows == 0) {
      if (finished) break;
      std::this_thread::yield();
      continue;
    }
    ++chunks;
    if (c.first_seq < next_min) ++bad;  // out of order or repeated
    for (std::size_t i = 0; i < c.rows; ++i) {
      const double s = double(c.first_seq + i);
      if (out[i * kChannels] != s || out[i * kChannels + 1] != -s || out[i * kChannels + 2] != 0.5 * s)
        ++bad;
    }
    next_min = c.first_seq + c.rows;
    received += c.rows;
  }
  producer.join();
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(received + r.overflows(), kRows);
  EXPECT_GE(received, kRows / 2);  // every waiting block arrives whole
  std::printf("received %llu rows in %llu chunks, %llu dropped\n",
              static_cast<unsigned long long>(received), static_cast<unsigned long long>(chunks),
              static_cast<unsigned long long>(r.overflows()));
}

}  // namespace
}  // namespace rths::runtime
