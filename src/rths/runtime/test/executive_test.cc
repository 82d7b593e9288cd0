#include "rths/runtime/executive.h"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <optional>
#include <thread>
#include <vector>

#include "rths/core/testing/limit_malloc.h"

namespace rths::runtime {
namespace {

constexpr std::int64_t kMs = 1'000'000;  // ns

// A clock the test drives: sleeping jumps to the deadline (plus an optional latency), a step
// advances time by its compute time. Deadlines asked for are kept (storage reserved up front).
class FakeClock final : public StepClock {
 public:
  explicit FakeClock(std::int64_t start = 1'000'000'000) : now(start) { sleeps.reserve(100'000); }
  std::int64_t NowNs() noexcept override { return now; }
  void SleepUntilNs(std::int64_t d) noexcept override {
    sleeps.push_back(d);
    if (now < d) now = d;
    if (latency) now += latency(sleeps.size() - 1);
  }
  std::int64_t now;
  std::vector<std::int64_t> sleeps;
  std::int64_t (*latency)(std::size_t) = nullptr;
};

RealtimeOptions Unprivileged(double rate_hz) {
  RealtimeOptions o;
  o.rate_hz = rate_hz;
  o.priority = 0;
  o.lock_memory = false;
  o.cpu = -1;
  return o;
}

TEST(Percentile, NearestRankMatchesHandComputedValues) {
  // 1..1000: p50 = x(500), p99 = x(990), p99.9 = x(999), mean 500.5.
  std::vector<float> v(1000);
  for (int i = 0; i < 1000; ++i) v[i] = float(1000 - i);  // any order
  StatSummary s = Summarize(v);
  EXPECT_EQ(s.count, 1000u);
  EXPECT_EQ(s.p50, 500.0);
  EXPECT_EQ(s.p99, 990.0);
  EXPECT_EQ(s.p999, 999.0);
  EXPECT_EQ(s.max, 1000.0);
  EXPECT_DOUBLE_EQ(s.mean, 500.5);
  // {3,1,4,1,5,9,2} sorted 1,1,2,3,4,5,9: p50 rank ⌈3.5⌉ = 4 → 3; p99 rank ⌈6.93⌉ = 7 → 9.
  const std::vector<float> w{3, 1, 4, 1, 5, 9, 2};
  s = Summarize(w);
  EXPECT_EQ(s.p50, 3.0);
  EXPECT_EQ(s.p99, 9.0);
  EXPECT_EQ(s.max, 9.0);
  EXPECT_DOUBLE_EQ(s.mean, 25.0 / 7.0);
  // Ten values: p10 = x(1), p11 = x(2), p0 = x(1), p100 = x(10).
  const std::vector<float> ten{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  EXPECT_EQ(NearestRankPercentile(ten, 10), 1.0);
  EXPECT_EQ(NearestRankPercentile(ten, 11), 2.0);
  EXPECT_EQ(NearestRankPercentile(ten, 0), 1.0);
  EXPECT_EQ(NearestRankPercentile(ten, 100), 10.0);
  EXPECT_EQ(Summarize(std::span<const float>{}).count, 0u);
}

TEST(RealtimeExecutive, RejectsBadOptions) {
  auto o = Unprivileged(0);
  EXPECT_THROW(RealtimeExecutive{o}, std::invalid_argument);
  o = Unprivileged(1000);
  o.priority = 100;
  try {
    RealtimeExecutive e(o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("priority = 100"), std::string::npos) << e.what();
  }
  o = Unprivileged(1000);
  o.abort_after_overruns = -1;
  EXPECT_THROW(RealtimeExecutive{o}, std::invalid_argument);
}

// At 3 kHz the period (333 333.3 ns) is not a whole number of ns: adding periods would drift
// (3000 × 333 333 ns = 0.999999 s). Absolute deadlines land exactly on whole seconds.
TEST(RealtimeExecutive, DeadlinesAreAbsoluteAndDoNotDrift) {
  FakeClock clock;
  clock.latency = [](std::size_t i) -> std::int64_t { return std::int64_t((i * 7919) % 50'000); };
  RealtimeExecutive ex(Unprivileged(3000), &clock);
  std::uint64_t calls = 0;
  auto report = ex.Run(
      [&] {
        clock.now += 20'000;  // 20 µs of compute
        ++calls;
        return true;
      },
      9001);
  ASSERT_EQ(report.steps, 9001u);
  EXPECT_EQ(calls, 9001u);
  EXPECT_TRUE(report.reached_max_steps);
  ASSERT_EQ(clock.sleeps.size(), 9001u);
  EXPECT_EQ(clock.sleeps[0], 1'000'000'000 + 333'333);  // one period after the start
  for (int m = 1; m <= 3; ++m) EXPECT_EQ(clock.sleeps[3000 * m] - clock.sleeps[0], m * 1'000'000'000LL);
  for (std::size_t k = 1; k < clock.sleeps.size(); ++k) {
    const auto d = clock.sleeps[k] - clock.sleeps[k - 1];
    ASSERT_TRUE(d == 333'333 || d == 333'334) << k << ": " << d;
  }
  // Wake-up latency is the injected latency; compute is the step's 20 µs.
  for (std::size_t k : {0u, 1u, 17u, 9000u})
    EXPECT_NEAR(ex.wakeup_latency_us()[k], double((k * 7919) % 50'000) * 1e-3, 1e-3) << k;
  EXPECT_FLOAT_EQ(report.compute_us.max, 20.0f);
  EXPECT_EQ(report.overruns, 0u);
  EXPECT_EQ(report.catch_up_steps, 0u);
}

// Hand-computed schedule at 1 kHz (T = 1 ms, D(k) = t0 + k ms): steps take 0.5 ms except step 10
// (2.5 ms) and steps 11, 12 (0.1 ms).
//   step 10: wakes D10, ends D12 + 0.5 > D11          → overrun 1
//   step 11: due D11, starts at once at D12 + 0.5     → catch-up, latency 1.5 ms, ends D12 + 0.6
//            > D12                                    → overrun 2 (2 consecutive)
//   step 12: due D12, starts at once at D12 + 0.6     → catch-up, latency 0.6 ms, ends D12 + 0.7
//   step 13: sleeps to D13: back on the grid.
TEST(RealtimeExecutive, OverrunsAreCountedAndTheLoopCatchesUpEveryTick) {
  FakeClock clock;
  std::thread::id caller = std::this_thread::get_id();
  std::vector<std::string> warnings;
  bool warned_on_caller_thread = true;
  auto o = Unprivileged(1000);
  o.on_warning = [&](std::string w) {
    warned_on_caller_thread = warned_on_caller_thread && std::this_thread::get_id() == caller;
    warnings.push_back(std::move(w));
  };
  RealtimeExecutive ex(o, &clock);
  std::uint64_t k = 0;
  auto report = ex.Run(
      [&] {
        clock.now += k == 10 ? 5 * kMs / 2 : (k == 11 || k == 12) ? kMs / 10 : kMs / 2;
        ++k;
        return k < 20;  // the step ends the run after 20 steps
      },
      1000);
  EXPECT_EQ(report.steps, 20u);
  EXPECT_FALSE(report.reached_max_steps);
  EXPECT_EQ(report.overruns, 2u);
  EXPECT_EQ(report.max_consecutive_overruns, 2u);
  EXPECT_EQ(report.catch_up_steps, 2u);
  EXPECT_EQ(clock.sleeps.size(), 18u);
  const std::int64_t t0 = 1'000'000'000 + kMs;
  EXPECT_EQ(clock.sleeps[10], t0 + 10 * kMs);
  EXPECT_EQ(clock.sleeps[11], t0 + 13 * kMs);  // steps 11, 12 did not sleep
  auto w = ex.wakeup_latency_us();
  auto j = ex.period_jitter_us();
  auto c = ex.compute_us();
  EXPECT_FLOAT_EQ(w[10], 0.0f);
  EXPECT_FLOAT_EQ(w[11], 1500.0f);
  EXPECT_FLOAT_EQ(w[12], 600.0f);
  EXPECT_FLOAT_EQ(w[13], 0.0f);
  EXPECT_FLOAT_EQ(c[10], 2500.0f);
  EXPECT_FLOAT_EQ(j[11], 1500.0f);  // |2.5 − 1| ms
  EXPECT_FLOAT_EQ(j[12], 900.0f);   // |0.1 − 1| ms
  EXPECT_FLOAT_EQ(j[13], 600.0f);   // |0.4 − 1| ms
  EXPECT_FLOAT_EQ(j[14], 0.0f);
  // Statistics: latency over 20 steps {0 × 18, 600, 1500}; jitter over steps 1..19.
  EXPECT_EQ(report.wakeup_latency_us.count, 20u);
  EXPECT_DOUBLE_EQ(report.wakeup_latency_us.mean, 105.0);
  EXPECT_EQ(report.wakeup_latency_us.p50, 0.0);
  EXPECT_EQ(report.wakeup_latency_us.p99, 1500.0);
  EXPECT_EQ(report.slept_wakeup_latency_us.count, 18u);  // the two catch-up steps left out
  EXPECT_EQ(report.slept_wakeup_latency_us.max, 0.0);
  EXPECT_EQ(report.period_jitter_us.count, 19u);
  EXPECT_DOUBLE_EQ(report.period_jitter_us.mean, 3000.0 / 19.0);
  EXPECT_EQ(report.period_jitter_us.max, 1500.0);
  // The overrun warning came through on_warning, from the thread that called Run.
  EXPECT_TRUE(warned_on_caller_thread);
  ASSERT_FALSE(warnings.empty());
  EXPECT_NE(warnings.back().find("2 overrun(s)"), std::string::npos) << warnings.back();
  // No prefix of its own: the caller adds "realtime: " (it was doubled on the command line).
  EXPECT_EQ(warnings.back().rfind("2 overrun(s)", 0), 0u) << warnings.back();
  const auto json = report.ToJson();
  EXPECT_EQ(json["overruns"], 2);
  EXPECT_EQ(json["wakeup_latency_us"]["p99"], 1500.0);
  for (const char* key : {"count", "mean", "p50", "p99", "p999", "max"})
    EXPECT_TRUE(json["period_jitter_us"].contains(key)) << key;
}

// From step 5 on every step takes 1.5 periods: steps 5, 6, 7 overrun; with a limit of 3
// consecutive overruns the run ends after step 7 (8 steps).
TEST(RealtimeExecutive, AbortsAfterNConsecutiveOverrunsOrNeverWhenZero) {
  for (int limit : {3, 0}) {
    FakeClock clock;
    auto o = Unprivileged(1000);
    o.abort_after_overruns = limit;
    RealtimeExecutive ex(o, &clock);
    std::uint64_t k = 0;
    auto report = ex.Run(
        [&] {
          clock.now += k++ < 5 ? kMs / 2 : 3 * kMs / 2;
          return true;
        },
        50);
    if (limit == 3) {
      EXPECT_TRUE(report.aborted_on_overruns);
      EXPECT_EQ(report.steps, 8u);
      EXPECT_EQ(k, 8u);
      EXPECT_EQ(report.overruns, 3u);
      ASSERT_FALSE(report.warnings.empty());
      EXPECT_EQ(report.warnings.back().rfind("aborted after 3 consecutive overruns", 0), 0u)
          << report.warnings.back();
    } else {
      EXPECT_FALSE(report.aborted_on_overruns);
      EXPECT_EQ(report.steps, 50u);
      EXPECT_EQ(report.overruns, 45u);
      EXPECT_EQ(report.max_consecutive_overruns, 45u);
      EXPECT_TRUE(report.reached_max_steps);
    }
  }
}

// (The overrun abort is off: on a loaded machine consecutive overruns would end the run before
// the 20 steps the stopper waits for, and the stopper would then wait forever.)
TEST(RealtimeExecutive, RequestStopFromAnotherThreadEndsTheRun) {
  auto o = Unprivileged(1000);
  o.abort_after_overruns = 0;
  RealtimeExecutive ex(o);
  std::atomic<std::uint64_t> calls{0};
  std::atomic<bool> ended{false};
  std::thread stopper([&] {
    while (calls.load() < 20 && !ended.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ex.RequestStop();
  });
  auto report = ex.Run([&] { ++calls; return true; }, 1'000'000);
  ended.store(true);
  stopper.join();
  EXPECT_TRUE(report.stopped_by_request);
  EXPECT_GE(report.steps, 20u);
  EXPECT_LT(report.steps, 1'000'000u);
  EXPECT_EQ(report.steps, calls.load());
}

TEST(RealtimeExecutive, RefusedAffinityIsAWarningAndTheRunGoesOn) {
  FakeClock clock;
  auto o = Unprivileged(1000);
  o.cpu = 1000;  // no such CPU: the kernel refuses with EINVAL
  RealtimeExecutive ex(o, &clock);
  auto report = ex.Run([&] { clock.now += 1000; return true; }, 10);
  EXPECT_EQ(report.steps, 10u);
  EXPECT_FALSE(report.pinned);
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_EQ(report.warnings[0],
            "CPU affinity to CPU 1000 refused (EINVAL): running unpinned; see docs/realtime.md");
}

// SCHED_FIFO refused: an unprivileged process (as root, a forked child that became `nobody`).
TEST(RealtimeExecutive, RefusedSchedFifoFallsBackToSchedOtherWithAWarning) {
  auto body = []() -> int {
    FakeClock clock;
    auto o = Unprivileged(1000);
    o.priority = 80;
    RealtimeExecutive ex(o, &clock);
    int policy = -1;
    auto report = ex.Run(
        [&] {
          clock.now += 1000;
          policy = sched_getscheduler(0);
          return true;
        },
        10);
    if (report.sched_fifo) return 2;  // granted after all (e.g. RLIMIT_RTPRIO): cannot test
    if (report.steps != 10 || policy != SCHED_OTHER) return 1;
    for (const auto& w : report.warnings)
      if (w == "SCHED_FIFO refused (EPERM): running SCHED_OTHER; see docs/realtime.md") return 0;
    return 1;
  };
  if (geteuid() != 0) {
    const int rc = body();
    if (rc == 2) GTEST_SKIP() << "SCHED_FIFO is granted to this unprivileged user";
    EXPECT_EQ(rc, 0);
    return;
  }
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    if (setgid(65534) != 0 || setuid(65534) != 0) _exit(3);
    _exit(body());
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  if (WEXITSTATUS(status) == 2) GTEST_SKIP() << "SCHED_FIFO is granted to user nobody";
  EXPECT_EQ(WEXITSTATUS(status), 0) << "3: cannot become nobody, 1: wrong fallback";
}

// One real run: 200 steps at 1 kHz with the default (privileged) options.
TEST(RealtimeExecutive, RealRunOf200StepsAt1kHzCompletesWithoutAllocating) {
  RealtimeOptions o;
  o.rate_hz = 1000;
  RealtimeExecutive ex(o);
  std::optional<testing::AllocationCounter> counter;
  std::size_t allocations = 0;
  std::uint64_t k = 0;
  auto report = ex.Run(
      [&] {
        if (k == 0) counter.emplace();  // counts this (the step) thread from step 0 on
        if (k == 199) allocations = counter->count();
        ++k;
        return true;
      },
      200);
  EXPECT_EQ(report.steps, 200u);
  EXPECT_TRUE(report.reached_max_steps);
  EXPECT_EQ(allocations, 0u);
  for (const auto* s : {&report.compute_us, &report.wakeup_latency_us, &report.period_jitter_us}) {
    EXPECT_GE(s->mean, 0);
    EXPECT_GE(s->p50, 0);
    EXPECT_GE(s->max, s->p999);
    EXPECT_GE(s->p999, s->p99);
    EXPECT_GE(s->p99, s->p50);
  }
  auto w = ex.wakeup_latency_us();
  EXPECT_TRUE(std::all_of(w.begin(), w.end(), [](float x) { return x >= 0; }));
  EXPECT_EQ(report.compute_us.count, 200u);
  EXPECT_EQ(report.period_jitter_us.count, 199u);
  for (const auto& warning : report.warnings) std::printf("warning: %s\n", warning.c_str());
}

TEST(RealtimeExecutive, StepThreadRunsUnderSchedFifoWhereGranted) {
  RealtimeOptions o;
  o.rate_hz = 1000;
  o.priority = 80;
  o.lock_memory = false;
  RealtimeExecutive ex(o);
  int policy = -1, priority = -1;
  auto report = ex.Run(
      [&] {
        sched_param sp{};
        pthread_getschedparam(pthread_self(), &policy, &sp);
        priority = sp.sched_priority;
        return true;
      },
      5);
  if (!report.sched_fifo) {
    std::string reason = report.warnings.empty() ? "SCHED_FIFO refused" : report.warnings[0];
    EXPECT_EQ(policy, SCHED_OTHER);
    GTEST_SKIP() << reason;
  }
  EXPECT_EQ(policy, SCHED_FIFO);
  EXPECT_EQ(priority, 80);
}

}  // namespace
}  // namespace rths::runtime
