// realtime_latency_bench: the real-time executive's wake-up latency and period jitter at 1, 4 and
// 10 kHz (docs/realtime.md defines the figures), the same loop with the journal recording 32
// channels at every step, and the throughput of the SPSC ring and of the journal writer.
//
// Each latency benchmark runs the executive for RTHS_RT_BENCH_SECONDS (default 5) seconds with
// an empty step (the cost of the loop itself, comparable to cyclictest) and reports, as
// counters in µs: wake_p50, wake_p99, wake_p999, wake_max (every step, catch-up lag included),
// slept_wake_p50 … slept_wake_max (steps that slept: the OS wake-up latency), jitter_p50 … jitter_max,
// compute_p99, plus overruns and sched_fifo (1 when SCHED_FIFO was granted).
// RTHS_RT_PRIORITY (default 80) and RTHS_RT_CPU (default: not pinned) set the options; like
// cyclictest, the runs lock memory and hold /dev/cpu_dma_latency at 0.
// bench/cyclictest_compare.sh runs these beside cyclictest at the same intervals.
#include <benchmark/benchmark.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "rths/core/recording.h"
#include "rths/runtime/executive.h"
#include "rths/runtime/journal.h"
#include "rths/runtime/spsc_ring.h"

namespace {

using rths::runtime::JournalWriter;
using rths::runtime::RealtimeExecutive;
using rths::runtime::RealtimeOptions;
using rths::runtime::RealtimeReport;
using rths::runtime::SpscRing;

double EnvDouble(const char* name, double fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::atof(v) : fallback;
}

RealtimeOptions Options(double rate_hz) {
  RealtimeOptions o;
  o.rate_hz = rate_hz;
  o.priority = static_cast<int>(EnvDouble("RTHS_RT_PRIORITY", 80));
  o.cpu = static_cast<int>(EnvDouble("RTHS_RT_CPU", -1));
  o.cpu_dma_latency_us = 0;    // as cyclictest does
  o.abort_after_overruns = 0;  // measure, never abort
  o.on_warning = [](std::string w) { std::fprintf(stderr, "%s\n", w.c_str()); };
  return o;
}

void Report(benchmark::State& state, const RealtimeReport& r) {
  auto& c = state.counters;
  c["wake_p50"] = r.wakeup_latency_us.p50;
  c["wake_p99"] = r.wakeup_latency_us.p99;
  c["wake_p999"] = r.wakeup_latency_us.p999;
  c["wake_max"] = r.wakeup_latency_us.max;
  c["slept_wake_p50"] = r.slept_wakeup_latency_us.p50;
  c["slept_wake_p99"] = r.slept_wakeup_latency_us.p99;
  c["slept_wake_p999"] = r.slept_wakeup_latency_us.p999;
  c["slept_wake_max"] = r.slept_wakeup_latency_us.max;
  c["slept_steps"] = static_cast<double>(r.slept_wakeup_latency_us.count);
  c["jitter_p50"] = r.period_jitter_us.p50;
  c["jitter_p99"] = r.period_jitter_us.p99;
  c["jitter_p999"] = r.period_jitter_us.p999;
  c["jitter_max"] = r.period_jitter_us.max;
  c["compute_p99"] = r.compute_us.p99;
  c["overruns"] = static_cast<double>(r.overruns);
  c["steps"] = static_cast<double>(r.steps);
  c["sched_fifo"] = r.sched_fifo ? 1 : 0;
}

// The executive alone, empty step.
void BM_RealtimeLatency(benchmark::State& state) {
  const double rate = static_cast<double>(state.range(0));
  const double seconds = EnvDouble("RTHS_RT_BENCH_SECONDS", 5);
  const auto steps = static_cast<std::uint64_t>(rate * seconds);
  RealtimeReport report;
  for (auto _ : state) {
    RealtimeExecutive ex(Options(rate));
    report = ex.Run([] { return true; }, steps);
    state.SetIterationTime(static_cast<double>(report.steps) / rate);
  }
  Report(state, report);
}
BENCHMARK(BM_RealtimeLatency)
    ->Arg(1000)->Arg(4000)->Arg(10000)
    ->Iterations(1)->UseManualTime()->Unit(benchmark::kMillisecond);

// The executive with a 32-channel Recording whose rows stream into the journal at every step.
void BM_RealtimeLatencyWithJournal(benchmark::State& state) {
  const double rate = static_cast<double>(state.range(0));
  const double seconds = EnvDouble("RTHS_RT_BENCH_SECONDS", 5);
  const auto steps = static_cast<std::uint64_t>(rate * seconds);
  const auto dir = std::filesystem::temp_directory_path() / "rths_realtime_bench";
  std::filesystem::create_directories(dir);
  rths::Recording rec;
  for (int c = 0; c < 32; ++c) rec.Add("ch" + std::to_string(c), "1", "bench channel");
  rec.Reserve(steps);
  RealtimeReport report;
  std::uint64_t overflows = 0;
  for (auto _ : state) {
    rec.Clear();
    JournalWriter journal((dir / "signals.journal").string(), rec, {"bench", rate, {}});
    rec.AttachSink(&journal);
    RealtimeExecutive ex(Options(rate));
    std::uint64_t k = 0;
    report = ex.Run(
        [&] {
          for (int c = 0; c < 32; ++c) rec.Set(c, static_cast<double>(k) + c);
          rec.Commit();
          ++k;
          return true;
        },
        steps);
    journal.Close();
    rec.AttachSink(nullptr);
    overflows = journal.ring_overflows();
    state.SetIterationTime(static_cast<double>(report.steps) / rate);
  }
  Report(state, report);
  state.counters["ring_overflows"] = static_cast<double>(overflows);
}
BENCHMARK(BM_RealtimeLatencyWithJournal)
    ->Arg(4096)->Arg(10000)
    ->Iterations(1)->UseManualTime()->Unit(benchmark::kMillisecond);

// TryPush then PopChunk of one 32-channel row on one thread: the ring's own cost per row.
void BM_RingPushPop(benchmark::State& state) {
  constexpr std::size_t kChannels = 32;
  SpscRing ring(1 << 14, kChannels);
  std::array<double, kChannels> row{}, out{};
  std::uint64_t k = 0;
  for (auto _ : state) {
    row[0] = static_cast<double>(k++);
    ring.TryPush(row);
    benchmark::DoNotOptimize(ring.PopChunk(out, 1));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RingPushPop);

// Journal writer throughput: rows of `channels` doubles pushed as fast as the writer takes them
// (the producer waits for room, so nothing is dropped), to a file in the temp directory.
void BM_JournalThroughput(benchmark::State& state) {
  const auto channels = static_cast<std::size_t>(state.range(0));
  constexpr std::uint64_t kRows = 200'000;
  const auto dir = std::filesystem::temp_directory_path() / "rths_realtime_bench";
  std::filesystem::create_directories(dir);
  rths::Recording layout;
  for (std::size_t c = 0; c < channels; ++c) layout.Add("ch" + std::to_string(c), "1", "");
  std::vector<double> row(channels, 1.0);
  std::uint64_t overflows = 0;
  for (auto _ : state) {
    JournalWriter journal((dir / "throughput.journal").string(), layout, {"bench", 1e4, {}});
    for (std::uint64_t k = 0; k < kRows; ++k) {
      row[0] = static_cast<double>(k);
      while (journal.ring_backlog() >= journal.ring_capacity()) std::this_thread::yield();
      journal.Push(row);
    }
    journal.Close();
    overflows += journal.ring_overflows();
  }
  state.SetItemsProcessed(state.iterations() * kRows);
  state.SetBytesProcessed(state.iterations() * kRows * channels * sizeof(double));
  state.counters["ring_overflows"] = static_cast<double>(overflows);
}
BENCHMARK(BM_JournalThroughput)->Arg(8)->Arg(32)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
