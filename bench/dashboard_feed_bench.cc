// dashboard_feed_bench: what the live dashboard costs the recorder side (the journal's writer
// thread or the telemetry tap's thread, never the step thread): Dashboard::OnRows per chunk of
// 256 rows × 24 channels at 1024 Hz (decimated to 100 rows/s), alone and with 1 or 4 HTTP
// clients polling /api/poll as fast as they can (the worst case of browsers on the page: the
// page itself polls 25 times a second). items/s = rows/s the draining thread could forward;
// a realtime run produces rate_hz rows/s.
#include <benchmark/benchmark.h>
#include <httplib.h>

#include <atomic>
#include <thread>
#include <vector>

#include "rths/dashboard/dashboard.h"

namespace {

void BM_DashboardOnRows(benchmark::State& state) {
  const int pollers = static_cast<int>(state.range(0));
  rths::Recording layout;
  layout.Add("t", "s", "time");
  for (int c = 1; c < 24; ++c) layout.Add("c" + std::to_string(c), "1", "channel");
  rths::runtime::LiveRun run;
  run.scenario = "bench";
  run.mode = "realtime";
  run.rate_hz = 1024;
  run.layout = &layout;
  run.status = [] { return nlohmann::json{{"phase", "running"}}; };
  rths::dashboard::DashboardOptions o;
  rths::dashboard::Dashboard dash(o);
  dash.BeginRun(run);
  std::atomic<bool> stop{false};
  std::atomic<long> polls{0};
  std::vector<std::thread> clients;
  for (int i = 0; i < pollers; ++i)
    clients.emplace_back([&] {
      httplib::Client c("127.0.0.1", dash.port());
      std::uint64_t next = 0;
      while (!stop.load()) {
        auto r = c.Get(("/api/poll?since=" + std::to_string(next) + "&channels=c1,c2,c3,c4").c_str());
        if (r && r->status == 200) {
          next = nlohmann::json::parse(r->body)["telemetry"]["next"].get<std::uint64_t>();
          polls.fetch_add(1);
        }
      }
    });
  const std::size_t n = 256, ch = layout.channel_count();
  std::vector<double> rows(n * ch, 0.5);
  std::uint64_t first = 0;
  for (auto _ : state) {
    for (std::size_t r = 0; r < n; ++r) rows[r * ch] = static_cast<double>(first + r) / 1024.0;
    dash.rows()->OnRows(first, rows, n);
    first += n;
  }
  stop = true;
  for (auto& t : clients) t.join();
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
  state.counters["polls"] = benchmark::Counter(static_cast<double>(polls.load()), benchmark::Counter::kIsRate);
  dash.EndRun({{"phase", "stopped"}});
}
BENCHMARK(BM_DashboardOnRows)->Arg(0)->Arg(1)->Arg(4)->UseRealTime()->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
