#include "rths/excitation/ground_acceleration.h"

#include <gtest/gtest.h>

#include "rths/core/testing/limit_malloc.h"
#include "rths/core/units.h"
#include "rths/excitation/test/test_util.h"

namespace rths::excitation {
namespace ground_acceleration_test {

using test::CommittedRecord;
using test::ExpectConfigError;

TEST(GroundAccelerationTable, ZeroOutsideAndAllocationFreeReads) {
  const GroundAccelerationTable table({1.0, 2.0, 3.0}, 0.01);
  EXPECT_EQ(table.size(), 3);
  EXPECT_EQ(table.At(-1), 0.0);
  EXPECT_EQ(table.At(0), 1.0);
  EXPECT_EQ(table.At(2), 3.0);
  EXPECT_EQ(table.At(3), 0.0);
  EXPECT_EQ(table.At(1'000'000'000'000LL), 0.0);
  double sum = 0.0;
  {
    testing::AllocationCounter counter;
    for (Tick k = -10; k < 100000; ++k) sum += table.At(k);
    EXPECT_EQ(counter.count(), 0u);
  }
  EXPECT_EQ(sum, 6.0);
}

TEST(GroundAccelerationTable, RejectsBadInput) {
  ExpectConfigError([] { GroundAccelerationTable({1.0}, 0.0); }, {"'dt' = 0"});
  ExpectConfigError(
      [] {
        GroundAccelerationTable({1.0, NAN}, 0.01);
      },
      {"'sample 1'", "non-finite"});
}

// El Centro at the benchmark's 1024 Hz: ticks on the record's 0.02 s grid (every 0.5 s is
// both k/1024 and i*0.02) carry the record's own values; the end is at rest.
TEST(GroundAccelerationTable, ElCentroAt1024Hz) {
  const std::string path = CommittedRecord("elcentro_ns_1940.txt");
  ASSERT_TRUE(std::filesystem::is_regular_file(path));
  RecordSpec spec;
  spec.path = path;
  const GroundMotion m = ReadGroundMotion(spec);
  const TimeBase tb(1024.0);
  const GroundAccelerationTable table = MakeGroundAccelerationTable(m, tb);
  EXPECT_EQ(table.size(), tb.StepsIn(53.74) + 1);  // ticks 0..55030
  EXPECT_EQ(table.dt(), 1.0 / 1024.0);
  for (int half_seconds = 0; half_seconds <= 107; ++half_seconds) {
    const Tick k = 512 * half_seconds;
    EXPECT_NEAR(table.At(k), m.accel[25 * half_seconds], 1e-12) << "t = " << 0.5 * half_seconds;
  }
  EXPECT_EQ(table.At(table.size() - 1), 0.0);  // 55030/1024 s is past 53.74 s
  EXPECT_EQ(table.At(table.size()), 0.0);
  // A longer test duration is padded with rest.
  const GroundAccelerationTable padded =
      MakeGroundAccelerationTable(m, tb, ResampleMethod::kCubic, 60.0);
  EXPECT_EQ(padded.size(), 60 * 1024 + 1);
  EXPECT_EQ(padded.At(58 * 1024), 0.0);
  EXPECT_EQ(padded.At(512), table.At(512));
}

}  // namespace ground_acceleration_test
}  // namespace rths::excitation
