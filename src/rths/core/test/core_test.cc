#include <gtest/gtest.h>

#include <vector>

#include "rths/core/error.h"
#include "rths/core/testing/limit_malloc.h"
#include "rths/core/time.h"

namespace rths {
namespace {

TEST(TimeBase, TickTimesAreExactMultiples) {
  TimeBase tb(1024.0);
  // 1/1024 is exact in binary: t = k/1024 exactly, with no accumulated drift.
  double accumulated = 0.0;
  for (Tick k = 0; k < 100000; ++k) accumulated += tb.dt();
  EXPECT_EQ(tb.TimeOf(100000), 100000.0 / 1024.0);
  TimeBase tb1000(1000.0);
  double acc = 0.0;
  for (int k = 0; k < 100000; ++k) acc += tb1000.dt();
  // An accumulated float drifts; the tick time does not.
  EXPECT_NE(acc, 100.0);
  EXPECT_EQ(tb1000.TimeOf(100000), 100.0);
}

TEST(TimeBase, StepsInRoundsToNearestTick) {
  TimeBase tb(1024.0);
  EXPECT_EQ(tb.StepsIn(53.74), 55030);
  EXPECT_EQ(TimeBase(1000.0).StepsIn(0.3), 300);
}

TEST(ConfigError, MessageNamesFileKeyValueAndAllowed) {
  auto e = ConfigError::At("s.toml", "control", "\"foo\"", "unknown control", "a, b");
  EXPECT_STREQ(e.what(), "s.toml: key 'control' = \"foo\": unknown control; allowed: a, b");
}

TEST(AllocationCounter, CountsHeapAllocations) {
  testing::AllocationCounter c;
  std::vector<int>* v = new std::vector<int>(10);
  EXPECT_GE(c.count(), 2u);
  delete v;
  testing::AllocationCounter c2;
  int x = 0;
  for (int i = 0; i < 10; ++i) x += i;
  EXPECT_EQ(c2.count(), 0u);
  EXPECT_EQ(x, 45);
}

}  // namespace
}  // namespace rths

#include "rths/core/recording.h"

#include <array>

namespace rths {
namespace {

TEST(Recording, CommitsSamplesWithoutAllocatingAndCountsOverflow) {
  Recording r;
  auto a = r.Add("a", "m", "first");
  auto b = r.Add("b", "N", "second");
  r.Reserve(3);
  testing::AllocationCounter c;
  for (int k = 0; k < 4; ++k) {
    r.Set(a, k);
    r.Set(b, 10.0 * k);
    r.Commit();
  }
  EXPECT_EQ(c.count(), 0u);
  EXPECT_EQ(r.size(), 3u);
  EXPECT_EQ(r.overflows(), 1u);
  EXPECT_EQ(r.data(b)[2], 20.0);
  EXPECT_EQ(r.Find("b"), b);
  EXPECT_EQ(r.Find("zz"), -1);
  EXPECT_EQ(r.unit(a), "m");
}

// The storage is one block of channels x capacity (huge-page sized from 2 MiB): a channel added
// after Reserve, Prefault, copies and Head must keep every committed sample of every channel.
TEST(Recording, KeepsCommittedSamplesThroughAddPrefaultCopyAndHead) {
  for (std::size_t cap : {std::size_t{5}, std::size_t{300000}}) {  // 300000 x 2 x 8 B > 2 MiB
    Recording r;
    auto a = r.Add("a", "m", "first");
    r.Reserve(cap);
    r.Set(a, 1.5);
    r.Commit();
    auto b = r.Add("b", "N", "added after Reserve");
    r.Prefault();
    r.Set(a, 2.5);
    r.Set(b, -7.0);
    r.Commit();
    ASSERT_EQ(r.size(), 2u);
    ASSERT_EQ(r.capacity(), cap);
    EXPECT_EQ(r.data(a)[0], 1.5);
    EXPECT_EQ(r.data(a)[1], 2.5);
    EXPECT_EQ(r.data(b)[1], -7.0);
    const Recording copy = r;
    Recording assigned;
    assigned = r;
    const Recording head = r.Head(1);
    for (const Recording* x : std::initializer_list<const Recording*>{&copy, &assigned}) {
      ASSERT_EQ(x->size(), 2u);
      EXPECT_EQ(x->data(a)[1], 2.5);
      EXPECT_EQ(x->data(b)[1], -7.0);
      EXPECT_EQ(x->name(b), "b");
    }
    ASSERT_EQ(head.size(), 1u);
    EXPECT_EQ(head.data(a)[0], 1.5);
    // The copy is independent storage.
    r.Clear();
    r.Set(a, 9.0);
    r.Commit();
    EXPECT_EQ(copy.data(a)[0], 1.5);
  }
}

// A sink that keeps the rows it receives in preallocated storage.
class CapturingSink : public RecordingSink {
 public:
  void OnCommit(std::span<const double> row) noexcept override {
    if (n_ < rows_.size() && row.size() == 2) rows_[n_++] = {row[0], row[1]};
    widths_ok_ = widths_ok_ && row.size() == 2;
  }
  std::array<std::array<double, 2>, 8> rows_{};
  std::size_t n_ = 0;
  bool widths_ok_ = true;
};

TEST(Recording, SinkSeesEveryStoredRowInChannelOrderAndNotTheOverflowedOnes) {
  Recording r;
  auto a = r.Add("a", "m", "first");
  auto b = r.Add("b", "N", "second");
  r.Reserve(3);
  CapturingSink sink;
  r.AttachSink(&sink);
  testing::AllocationCounter c;
  for (int k = 0; k < 5; ++k) {
    r.Set(b, 10.0 * k);  // set out of channel order: the row is still [a, b]
    r.Set(a, k);
    EXPECT_EQ(r.Commit(), k < 3);
  }
  EXPECT_EQ(c.count(), 0u);
  EXPECT_TRUE(sink.widths_ok_);
  ASSERT_EQ(sink.n_, 3u);  // the two overflowed commits are not passed on
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(sink.rows_[k][0], k);
    EXPECT_EQ(sink.rows_[k][1], 10.0 * k);
  }
  // Detached: storage goes on, the sink sees nothing more.
  r.Clear();
  r.AttachSink(nullptr);
  r.Set(a, 7);
  r.Set(b, 8);
  EXPECT_TRUE(r.Commit());
  EXPECT_EQ(sink.n_, 3u);
  EXPECT_EQ(r.data(a)[0], 7.0);
}

}  // namespace
}  // namespace rths

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "rths/core/small_product.h"

namespace rths {
namespace {

// The 3 × 3 path of AssignProduct/SubtractProduct gives Eigen's general matrix–vector kernel's
// results to the last bit (the shipped results must not move: docs/performance.md), on values
// spread over many binades so that a different summation order would show; other sizes are
// Eigen's product itself.
TEST(SmallProduct, ThreeByThreeEqualsEigensKernelBitForBit) {
  std::mt19937_64 gen(20261221);
  std::uniform_real_distribution<double> mant(-1.0, 1.0);
  std::uniform_int_distribution<int> expo(-30, 30);
  auto value = [&] { return std::ldexp(mant(gen), expo(gen)); };
  int differing_orders = 0;
  for (int n : {3, 2, 4}) {
    for (int trial = 0; trial < 2000; ++trial) {
      Eigen::MatrixXd a(n, n);
      Eigen::VectorXd x(n), y0(n);
      for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = value();
      for (int i = 0; i < n; ++i) {
        x(i) = value();
        y0(i) = value();
      }
      Eigen::VectorXd want_assign(n), got_assign(n);
      want_assign.noalias() = a * x;
      AssignProduct(got_assign, a, x);
      Eigen::VectorXd want_sub = y0, got_sub = y0;
      want_sub.noalias() -= a * x;
      SubtractProduct(got_sub, a, x);
      for (int i = 0; i < n; ++i) {
        ASSERT_EQ(got_assign(i), want_assign(i)) << "n " << n << " trial " << trial << " row " << i;
        ASSERT_EQ(got_sub(i), want_sub(i)) << "n " << n << " trial " << trial << " row " << i;
      }
      // The test can tell summation orders apart: pairing the last two terms first differs.
      if (n == 3) {
        const double other = a(2, 0) * x(0) + (a(2, 1) * x(1) + a(2, 2) * x(2));
        differing_orders += other != want_assign(2);
      }
    }
  }
  EXPECT_GT(differing_orders, 100);
}

}  // namespace
}  // namespace rths
