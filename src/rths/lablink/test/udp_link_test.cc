#include "rths/lablink/udp_link.h"

#include <arpa/inet.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>
#include <vector>

#include "rths/core/error.h"
#include "rths/core/testing/limit_malloc.h"

namespace rths::lablink {
namespace udp_link_test {

const Layout kLayout{1000.0, {"x_cmd_m", "current_A"}, {"force_N", "x_meas_m"}};

// The deterministic rig of these tests: fb0 = 0.5 tick + 3 cmd0, fb1 = cmd1 − 0.25 tick.
double Fb0(std::uint64_t k, double c0) { return 0.5 * static_cast<double>(k) + 3 * c0; }
double Fb1(std::uint64_t k, double c1) { return c1 - 0.25 * static_cast<double>(k); }
double Cmd0(std::uint64_t k) { return 0.001 * static_cast<double>(k % 97); }
double Cmd1(std::uint64_t k) { return 0.5 * static_cast<double>(k % 5); }

struct Record {
  std::uint64_t tick;
  double c0;
};

class FormulaRig : public RigHandler {
 public:
  explicit FormulaRig(std::vector<Record>* log) : log_(log) {}
  void Step(std::uint64_t tick, std::span<const double> cmd, std::span<double> fb) override {
    if (log_) log_->push_back({tick, cmd[0]});
    fb[0] = Fb0(tick, cmd[0]);
    fb[1] = Fb1(tick, cmd[1]);
  }

 private:
  std::vector<Record>* log_;
};

// A LabServer serving one session on its own thread.
struct Rig {
  explicit Rig(FaultInjection faults = {}, double idle_s = 3.0, double busy_poll = 0)
      : server({"127.0.0.1", 0}) {
    thread = std::thread([this, faults, idle_s, busy_poll] {
      stats = server.Serve(
          [this](const Layout& asked) -> std::unique_ptr<RigHandler> {
            if (const std::string d = DescribeLayoutDifference(kLayout, asked, "at the client"); !d.empty())
              throw std::runtime_error("rig layout: " + d);
            return std::make_unique<FormulaRig>(&log);
          },
          faults, idle_s, &stop, busy_poll);
    });
  }
  ~Rig() { Join(); }
  void Join() {
    if (thread.joinable()) thread.join();
  }
  Endpoint endpoint() const { return {"127.0.0.1", server.port()}; }
  LabServer server;
  std::atomic<bool> stop{false};
  std::vector<Record> log;
  LinkStats stats;
  std::thread thread;
};

TEST(LabLink, HandshakeAgreesAndByeEndsTheSession) {
  Rig rig;
  {
    LabClient c(rig.endpoint(), kLayout);
    EXPECT_NE(c.session(), 0u);
    c.Close();
  }
  rig.Join();
  EXPECT_EQ(rig.stats.end, SessionEnd::kBye);
}

TEST(LabLink, LayoutMismatchIsRejectedWithTheRigsText) {
  Rig rig;
  Layout other = kLayout;
  other.feedback[0] = "force_kN";
  try {
    LabClient c(rig.endpoint(), other);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("the rig rejected the session: rig layout: feedback channel 0: "
                                         "'force_N' here, 'force_kN' at the client"),
              std::string::npos)
        << e.what();
  }
  rig.Join();
  EXPECT_EQ(rig.stats.end, SessionEnd::kRejected);
}

// A fake rig answering WELCOME with another rate: the client's own check.
TEST(LabLink, ClientRefusesAWelcomeWithAnotherLayout) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  socklen_t len = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  std::thread fake([fd] {
    DatagramBuffer rx, tx;
    sockaddr_in from{};
    socklen_t fl = sizeof from;
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 2000) <= 0) return;
    const ssize_t n = recvfrom(fd, rx.data(), rx.size(), 0, reinterpret_cast<sockaddr*>(&from), &fl);
    Header h;
    if (Decode({rx.data(), static_cast<std::size_t>(n)}, &h, nullptr) != DecodeError::kOk) return;
    Layout l = kLayout;
    l.rate_hz = 2000;
    const auto block = EncodeLayout(l);
    const std::size_t m = EncodeBytes(MessageType::kWelcome, h.session, 0, 0, block, tx);
    sendto(fd, tx.data(), m, 0, reinterpret_cast<sockaddr*>(&from), fl);
  });
  try {
    LabClient c({"127.0.0.1", ntohs(a.sin_port)}, kLayout);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("the rig's layout differs: rate 1000 Hz here, 2000 Hz at the rig"),
              std::string::npos)
        << e.what();
  }
  fake.join();
  close(fd);
}

TEST(LabLink, NonLoopbackIsRefusedUnlessAllowed) {
  // Refused before any socket exists: nothing is sent anywhere.
  for (const char* host : {"10.1.2.3", "192.168.0.1", "8.8.8.8"}) {
    try {
      LabClient c({host, 5500}, kLayout);
      FAIL() << host;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("is not a loopback address"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("allow_remote"), std::string::npos) << e.what();
    }
    EXPECT_THROW(LabServer({host, 0}), std::runtime_error);
  }
  EXPECT_NO_THROW(LabServer({"localhost", 0}));
}

TEST(LabLink, NoRigMeansAClearHandshakeTimeout) {
  int port;
  {
    LabServer s({"127.0.0.1", 0});  // reserve a port, then free it: nobody listens there
    port = s.port();
  }
  ClientOptions o;
  o.handshake_timeout_s = 0.2;
  try {
    LabClient c({"127.0.0.1", port}, kLayout, o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no answer to HELLO within 0.2 s"), std::string::npos) << e.what();
  }
}

TEST(LabLink, EndpointsAndFaultsParse) {
  const Endpoint e = ParseEndpoint("127.0.0.1:5500");
  EXPECT_EQ(e.host, "127.0.0.1");
  EXPECT_EQ(e.port, 5500);
  EXPECT_THROW(ParseEndpoint("127.0.0.1"), ConfigError);
  EXPECT_THROW(ParseEndpoint("127.0.0.1:70000"), ConfigError);
  EXPECT_THROW(ParseEndpoint(":5"), ConfigError);
  try {
    ParseEndpoint("host:port");
    FAIL();
  } catch (const ConfigError& err) {
    EXPECT_NE(std::string(err.what()).find("lab endpoint 'host:port': port 'port'"), std::string::npos) << err.what();
  }
  const FaultInjection f = ParseFaults("drop=0.01,dup=0.02,reorder=0.03,stall_at=2,stall=0.005,seed=3");
  EXPECT_EQ(f.drop_probability, 0.01);
  EXPECT_EQ(f.duplicate_probability, 0.02);
  EXPECT_EQ(f.reorder_probability, 0.03);
  EXPECT_EQ(f.stall_at_s, 2.0);
  EXPECT_EQ(f.stall_s, 0.005);
  EXPECT_EQ(f.seed, 3u);
  EXPECT_EQ(ParseFaults("").drop_probability, 0.0);
  EXPECT_THROW(ParseFaults("drop=2"), ConfigError);
  EXPECT_THROW(ParseFaults("jitter=0.1"), ConfigError);
  EXPECT_THROW(ParseFaults("seed=-1"), ConfigError);
}

TEST(LabLink, PerfectLinkReturnsTheRigsOutputExactly) {
  Rig rig;
  ClientOptions o;
  o.reply_timeout_s = 0.5;  // a loaded machine must not turn this test into a loss test
  LabClient c(rig.endpoint(), kLayout, o);
  double fb[2];
  for (std::uint64_t k = 0; k < 2000; ++k) {
    const double cmd[2] = {Cmd0(k), Cmd1(k)};
    ASSERT_EQ(c.Exchange(k, cmd, fb), Reply::kOk) << k;
    ASSERT_EQ(fb[0], Fb0(k, cmd[0])) << k;
    ASSERT_EQ(fb[1], Fb1(k, cmd[1])) << k;
  }
  const LinkStats s = c.stats();
  c.Close();
  rig.Join();
  EXPECT_EQ(s.sent, 2000u);
  EXPECT_EQ(s.missing + s.lost + s.late + s.duplicated + s.reordered + s.corrupt + s.foreign, 0u);
  EXPECT_EQ(s.rtt.count(), 2000u);
  EXPECT_GT(s.rtt.Percentile_us(0.5), 0.0);
  EXPECT_LE(s.rtt.Percentile_us(0.5), s.rtt.Percentile_us(0.99));
  EXPECT_LE(s.rtt.Percentile_us(0.99), s.rtt.max_us() + 1.0);
  // The rig stepped every tick exactly once, in order, with the command of that tick.
  ASSERT_EQ(rig.log.size(), 2000u);
  for (std::uint64_t k = 0; k < 2000; ++k) {
    ASSERT_EQ(rig.log[k].tick, k);
    ASSERT_EQ(rig.log[k].c0, Cmd0(k));
  }
  EXPECT_EQ(rig.stats.steps, 2000u);
  EXPECT_EQ(rig.stats.sent, 2000u);
}

// Busy-polling (client for the reply, rig for the next COMMAND) changes when each side looks at
// its socket, never what it receives: every reply is the rig's formula of that tick's command.
// With the client sending back to back (not paced), the rig's window is mostly missed, and both
// fall back to blocking: the exchange must be exact either way.
TEST(LabLink, BusyPollOnBothSidesReturnsTheRigsOutputExactly) {
  for (double busy : {0.5, 1.0}) {
    Rig rig({}, 3.0, busy);
    ClientOptions o;
    o.reply_timeout_s = 0.5;
    o.busy_poll = busy;
    LabClient c(rig.endpoint(), kLayout, o);
    double fb[2];
    c.Exchange(0, std::array<double, 2>{Cmd0(0), Cmd1(0)}, fb);
    rths::testing::AllocationCounter counter;
    for (std::uint64_t k = 1; k < 500; ++k) {
      const double cmd[2] = {Cmd0(k), Cmd1(k)};
      ASSERT_EQ(c.Exchange(k, cmd, fb), Reply::kOk) << k;
      ASSERT_EQ(fb[0], Fb0(k, cmd[0])) << k;
      ASSERT_EQ(fb[1], Fb1(k, cmd[1])) << k;
    }
    EXPECT_EQ(counter.count(), 0u);  // the polling step path allocates nothing
    const LinkStats s = c.stats();
    c.Close();
    rig.Join();
    EXPECT_EQ(s.missing + s.lost + s.corrupt, 0u);
    EXPECT_EQ(rig.stats.steps, 500u);
  }
}

TEST(LabLink, BadBusyPollIsRefusedNamingTheKeyAndValue) {
  for (double bad : {-0.1, 1.5, std::nan("")}) {
    try {
      CheckBusyPoll("--link-busy-poll", bad);
      ADD_FAILURE() << bad;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("--link-busy-poll = " + fmt::format("{}", bad)), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(CheckBusyPoll("k", 0.0));
  EXPECT_NO_THROW(CheckBusyPoll("k", 1.0));
  Rig rig;
  ClientOptions o;
  o.busy_poll = 2;
  EXPECT_THROW(LabClient(rig.endpoint(), kLayout, o), ConfigError);
  LabServer server({"127.0.0.1", 0});
  EXPECT_THROW(server.Serve([](const Layout&) { return std::unique_ptr<RigHandler>(); }, {}, 0.1, nullptr, -1), ConfigError);
  rig.stop = true;
}

TEST(LabLink, ExchangeAllocatesNothing) {
  Rig rig;
  ClientOptions o;
  o.reply_timeout_s = 0.5;
  LabClient c(rig.endpoint(), kLayout, o);
  double fb[2];
  const double cmd[2] = {0, 0};
  c.Exchange(0, cmd, fb);
  rths::testing::AllocationCounter counter;
  for (std::uint64_t k = 1; k < 200; ++k) c.Exchange(k, cmd, fb);
  EXPECT_EQ(counter.count(), 0u);
}

TEST(LabLink, OnePercentDropsAreCountedAndHeld) {
  FaultInjection f;
  f.drop_probability = 0.01;
  f.seed = 11;
  Rig rig(f);
  ClientOptions o;
  o.reply_timeout_s = 0.03;
  o.max_missing = 5;
  LabClient c(rig.endpoint(), kLayout, o);
  double fb[2], last[2] = {0, 0};
  for (std::uint64_t k = 0; k < 1500; ++k) {
    const double cmd[2] = {Cmd0(k), Cmd1(k)};
    const Reply r = c.Exchange(k, cmd, fb);
    ASSERT_NE(r, Reply::kTrip) << k;
    if (r == Reply::kOk) {
      ASSERT_EQ(fb[0], Fb0(k, cmd[0]));
      last[0] = fb[0];
      last[1] = fb[1];
    } else {  // hold: the last reply, unchanged
      ASSERT_EQ(fb[0], last[0]);
      ASSERT_EQ(fb[1], last[1]);
    }
  }
  const LinkStats s = c.stats();
  c.Close();
  rig.Join();
  EXPECT_GT(rig.stats.injected_drops, 5u);
  // A reply that is merely slow on a busy machine is late, not lost: lost equals the drops.
  EXPECT_EQ(s.lost, rig.stats.injected_drops);
  EXPECT_EQ(s.missing, s.filled);
  EXPECT_EQ(s.missing, s.lost + s.late + s.reordered);
  EXPECT_EQ(s.trips, 0u);
}

TEST(LabLink, ExtrapolationIsExactOnALinearSignal) {
  FaultInjection f;
  f.drop_probability = 0.05;
  f.seed = 5;
  Rig rig(f);
  ClientOptions o;
  o.reply_timeout_s = 0.02;
  o.policy = MissingPolicy::kExtrapolate;
  LabClient c(rig.endpoint(), kLayout, o);
  double fb[2];
  std::uint64_t filled = 0;
  for (std::uint64_t k = 0; k < 600; ++k) {
    const double cmd[2] = {0.25, 1.0};  // fb0 = 0.5 k + 0.75, fb1 = 1 − 0.25 k: linear in k
    const Reply r = c.Exchange(k, cmd, fb);
    ASSERT_NE(r, Reply::kTrip);
    if (k < 2) continue;  // extrapolation needs two replies
    filled += r == Reply::kFilled;
    ASSERT_EQ(fb[0], 0.5 * k + 0.75) << k;
    ASSERT_EQ(fb[1], 1.0 - 0.25 * k) << k;
  }
  c.Close();
  rig.Join();
  EXPECT_GT(filled, 10u);
}

TEST(LabLink, StallTripsAfterMaxMissing) {
  FaultInjection f;
  f.stall_at_s = 0.2;
  f.stall_s = 0.05;  // ticks 200..249 unanswered at 1 kHz
  Rig rig(f);
  ClientOptions o;
  o.reply_timeout_s = 0.02;  // far above loopback latency, so only the stall misses
  o.max_missing = 5;
  LabClient c(rig.endpoint(), kLayout, o);
  double fb[2];
  std::int64_t first_trip = -1, ok_after = -1;
  for (std::uint64_t k = 0; k < 270; ++k) {
    const double cmd[2] = {Cmd0(k), Cmd1(k)};
    const Reply r = c.Exchange(k, cmd, fb);
    if (r == Reply::kTrip && first_trip < 0) first_trip = static_cast<std::int64_t>(k);
    if (r == Reply::kOk && k >= 250 && ok_after < 0) ok_after = static_cast<std::int64_t>(k);
  }
  const LinkStats s = c.stats();
  c.Close();
  rig.Join();
  EXPECT_EQ(first_trip, 205);  // ticks 200..204 filled, the sixth miss trips
  EXPECT_EQ(ok_after, 250);    // the link comes back after the stall
  EXPECT_EQ(rig.stats.injected_stalls, 50u);
  EXPECT_EQ(s.max_consecutive_missing, 50u);
  EXPECT_EQ(s.trips, 45u);
}

TEST(LabLink, DuplicatesAreCountedAndDiscarded) {
  FaultInjection f;
  f.duplicate_probability = 0.05;
  f.seed = 7;
  Rig rig(f);
  ClientOptions o;
  o.reply_timeout_s = 0.5;
  LabClient c(rig.endpoint(), kLayout, o);
  double fb[2];
  for (std::uint64_t k = 0; k < 1000; ++k) {
    const double cmd[2] = {Cmd0(k), Cmd1(k)};
    ASSERT_EQ(c.Exchange(k, cmd, fb), Reply::kOk);
    ASSERT_EQ(fb[0], Fb0(k, cmd[0]));
  }
  const LinkStats s = c.stats();
  c.Close();
  rig.Join();
  EXPECT_GT(rig.stats.injected_duplicates, 10u);
  // Every copy but possibly the last one (still in the socket at Close) was seen.
  EXPECT_LE(s.duplicated, rig.stats.injected_duplicates);
  EXPECT_GE(s.duplicated + 1, rig.stats.injected_duplicates);
}

TEST(LabLink, ReorderedRepliesAreCountedNotLost) {
  FaultInjection f;
  f.reorder_probability = 0.03;
  f.seed = 9;
  Rig rig(f);
  ClientOptions o;
  o.reply_timeout_s = 0.02;  // a held reply misses its deadline, then arrives after the next one
  LabClient c(rig.endpoint(), kLayout, o);
  double fb[2];
  for (std::uint64_t k = 0; k < 600; ++k) {
    const double cmd[2] = {Cmd0(k), Cmd1(k)};
    ASSERT_NE(c.Exchange(k, cmd, fb), Reply::kTrip);
  }
  const LinkStats s = c.stats();
  c.Close();
  rig.Join();
  EXPECT_GT(rig.stats.injected_reorders, 5u);
  EXPECT_EQ(s.reordered, rig.stats.injected_reorders);
  EXPECT_LE(s.lost, 1u);  // a reply still held back when the session ended
}

TEST(LabLink, RigStepsMissingTicksWithTheLastCommandAndNeverTwice) {
  // A raw client from the wire format: HELLO, COMMAND 0, 1, 2, then 5 (3, 4 never sent), then 5 again.
  Rig rig;
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(rig.server.port()));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  timeval tv{1, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  DatagramBuffer tx, rx;
  const std::uint32_t session = 0xC0FFEE;
  const auto block = EncodeLayout(kLayout);
  send(fd, tx.data(), EncodeBytes(MessageType::kHello, session, 0, 0, block, tx), 0);
  Header h;
  ssize_t n = recv(fd, rx.data(), rx.size(), 0);
  ASSERT_GT(n, 0);
  ASSERT_EQ(Decode({rx.data(), static_cast<std::size_t>(n)}, &h, nullptr), DecodeError::kOk);
  ASSERT_EQ(h.type, MessageType::kWelcome);
  std::vector<std::vector<std::uint8_t>> replies;
  std::uint32_t seq = 1;
  for (std::uint64_t k : {0, 1, 2, 5, 5}) {
    const double cmd[2] = {1.0 + static_cast<double>(k), 0};
    send(fd, tx.data(), EncodeValues(MessageType::kCommand, session, seq++, k, cmd, tx), 0);
    n = recv(fd, rx.data(), rx.size(), 0);
    ASSERT_GT(n, 0);
    std::span<const std::uint8_t> p;
    ASSERT_EQ(Decode({rx.data(), static_cast<std::size_t>(n)}, &h, &p), DecodeError::kOk);
    EXPECT_EQ(h.tick, k);
    double fb[2];
    DecodeValues(p, fb);
    EXPECT_EQ(fb[0], Fb0(k, cmd[0]));
    replies.emplace_back(rx.begin(), rx.begin() + n);
  }
  EXPECT_EQ(replies[3], replies[4]);  // the duplicate gets the cached datagram, byte for byte
  send(fd, tx.data(), EncodeBytes(MessageType::kBye, session, seq++, 5, {}, tx), 0);
  close(fd);
  rig.Join();
  ASSERT_EQ(rig.log.size(), 6u);  // 0, 1, 2, 3, 4, 5: each once, in order
  for (std::uint64_t k = 0; k < 6; ++k) EXPECT_EQ(rig.log[k].tick, k);
  EXPECT_EQ(rig.log[3].c0, 3.0);  // ticks 3, 4 held the command of tick 2
  EXPECT_EQ(rig.log[4].c0, 3.0);
  EXPECT_EQ(rig.log[5].c0, 6.0);
  EXPECT_EQ(rig.stats.lost, 2u);
  EXPECT_EQ(rig.stats.duplicated, 1u);
  EXPECT_EQ(rig.stats.end, SessionEnd::kBye);
}

TEST(LabLink, StoppedRigTripsTheClientWithinMaxMissingDeadlines) {
  auto rig = std::make_unique<Rig>();
  ClientOptions o;
  o.reply_timeout_s = 0.01;
  o.max_missing = 5;
  LabClient c(rig->endpoint(), kLayout, o);
  double fb[2];
  const double cmd[2] = {0, 0};
  for (std::uint64_t k = 0; k < 50; ++k) ASSERT_NE(c.Exchange(k, cmd, fb), Reply::kTrip);
  rig->stop = true;
  rig.reset();  // the rig thread ends and its socket closes
  const auto t0 = std::chrono::steady_clock::now();
  std::uint64_t k = 50;
  Reply r;
  while ((r = c.Exchange(k, cmd, fb)) != Reply::kTrip && k < 100) ++k;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r, Reply::kTrip);
  EXPECT_EQ(k, 55u);  // 50..54 filled, 55 trips
  EXPECT_LT(elapsed, 6 * 0.01 + 0.5);
  EXPECT_EQ(c.stats().end, SessionEnd::kBye);  // the rig said goodbye when stopped
}

TEST(LabLink, IdleRigReturns) {
  LabServer s({"127.0.0.1", 0});
  const auto t0 = std::chrono::steady_clock::now();
  const LinkStats st = s.Serve([](const Layout&) { return std::unique_ptr<RigHandler>(); }, {}, 0.1);
  EXPECT_EQ(st.end, SessionEnd::kIdleTimeout);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
}

}  // namespace udp_link_test
}  // namespace rths::lablink
