// lab_link_bench: the lab link's round trip on loopback, client and rig on two threads of this
// process (the rig a trivial handler, so the time is the link's own: encode, send, the rig's
// receive/decode/step/encode/send, receive, decode).
//
//   BM_LabLinkRoundTrip/N   one Exchange with N command and N feedback channels, back to back;
//                           counters: rtt_p50_us, rtt_p99_us, rtt_max_us from the client's own
//                           histogram (1 µs bins), missing (should be 0).
//   BM_SimAppRoundTrip      one OpenFresco SimApp step as GenericClient sends it: set trial (3),
//                           get force (10, reply), commit (5), over TCP on loopback.
#include <arpa/inet.h>
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "rths/dampers/linear_viscous.h"
#include "rths/lablink/simapp.h"
#include "rths/lablink/udp_link.h"

namespace {

using namespace rths::lablink;

class EchoRig : public RigHandler {
 public:
  void Step(std::uint64_t, std::span<const double> cmd, std::span<double> fb) override {
    for (std::size_t i = 0; i < fb.size(); ++i) fb[i] = cmd[i % cmd.size()];
  }
};

void BM_LabLinkRoundTrip(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Layout layout{4096.0, {}, {}};
  for (int i = 0; i < n; ++i) {
    layout.command.push_back(fmt::format("c{}", i));
    layout.feedback.push_back(fmt::format("f{}", i));
  }
  LabServer server({"127.0.0.1", 0});
  std::atomic<bool> stop{false};
  std::thread rig([&] {
    server.Serve([](const Layout&) { return std::make_unique<EchoRig>(); }, {}, 10.0, &stop);
  });
  ClientOptions o;
  o.reply_timeout_s = 0.1;
  LabClient client({"127.0.0.1", server.port()}, layout, o);
  std::vector<double> cmd(n, 0.5), fb(n);
  std::uint64_t tick = 0;
  for (auto _ : state) {
    cmd[0] = static_cast<double>(tick);
    benchmark::DoNotOptimize(client.Exchange(tick++, cmd, fb));
  }
  const LinkStats& s = client.stats();
  state.counters["rtt_p50_us"] = s.rtt.Percentile_us(0.5);
  state.counters["rtt_p99_us"] = s.rtt.Percentile_us(0.99);
  state.counters["rtt_max_us"] = s.rtt.max_us();
  state.counters["missing"] = static_cast<double>(s.missing);
  client.Close();
  stop = true;
  rig.join();
}
BENCHMARK(BM_LabLinkRoundTrip)->Arg(2)->Arg(8)->Arg(32)->UseRealTime();

void BM_SimAppRoundTrip(benchmark::State& state) {
  rths::dampers::LinearViscous damper({2.0e5, 0.0});
  DamperSpecimen specimen(damper);
  SimAppServer server({"127.0.0.1", 0});
  std::thread serve([&] { server.Serve(specimen, 10.0); });
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(server.port()));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    state.SkipWithError("connect failed");
    serve.join();
    return;
  }
  const int dsize = 256;  // GenericClient's default dataSize
  const std::int32_t id[11] = {1, 1, 1, 0, 1, 0, 0, 0, 1, 0, dsize};
  send(fd, id, sizeof id, 0);
  std::vector<double> msg(dsize, 0.0), reply(dsize);
  auto recv_all = [&] {
    auto* p = reinterpret_cast<char*>(reply.data());
    std::size_t got = 0;
    while (got < reply.size() * sizeof(double)) {
      const ssize_t r = recv(fd, p + got, reply.size() * sizeof(double) - got, 0);
      if (r <= 0) return false;
      got += static_cast<std::size_t>(r);
    }
    return true;
  };
  long k = 0;
  for (auto _ : state) {
    ++k;
    msg[0] = 3, msg[1] = 1e-3 * static_cast<double>(k % 100), msg[2] = 0.01, msg[3] = 0, msg[4] = k / 1024.0;
    send(fd, msg.data(), msg.size() * sizeof(double), 0);
    msg[0] = 10;
    send(fd, msg.data(), msg.size() * sizeof(double), 0);
    if (!recv_all()) {
      state.SkipWithError("connection lost");
      break;
    }
    msg[0] = 5;
    send(fd, msg.data(), msg.size() * sizeof(double), 0);
  }
  msg[0] = 99;
  send(fd, msg.data(), msg.size() * sizeof(double), 0);
  serve.join();
  close(fd);
}
BENCHMARK(BM_SimAppRoundTrip)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
