// The SimApp server against a client written from the protocol description (raw sockets, the
// way OpenSees' GenericClient talks: int32[11] handshake, then dataSize-f64 messages).
#include "rths/lablink/simapp.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "rths/dampers/linear_viscous.h"

namespace rths::lablink {
namespace {

class RawClient {
 public:
  RawClient(int port, int data_size) : n_(data_size) {
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    timeval tv{2, 0};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    // Nagle stays on, as in OpenSees' TCP_Socket: the server's quick ACKs keep this fast.
  }
  ~RawClient() { close(fd_); }
  bool connected() const { return connected_; }
  void Handshake(std::array<std::int32_t, 11> id) { send(fd_, id.data(), sizeof id, MSG_NOSIGNAL); }
  // One message: action in slot 0, `values` from slot 1.
  void Send(double action, std::initializer_list<double> values = {}) {
    std::vector<double> m(n_, 0.0);
    m[0] = action;
    std::size_t i = 1;
    for (double v : values) m[i++] = v;
    send(fd_, m.data(), m.size() * sizeof(double), MSG_NOSIGNAL);
  }
  std::vector<double> Receive() {
    std::vector<double> m(n_, 0.0);
    auto* p = reinterpret_cast<std::uint8_t*>(m.data());
    std::size_t got = 0, want = m.size() * sizeof(double);
    while (got < want) {
      const ssize_t r = recv(fd_, p + got, want - got, 0);
      if (r <= 0) return {};
      got += static_cast<std::size_t>(r);
    }
    return m;
  }
  // True when the server closed the connection (recv returns 0).
  bool Closed() {
    char c;
    return recv(fd_, &c, 1, 0) == 0;
  }

 private:
  int fd_;
  int n_;
  bool connected_ = false;
};

// Serves on a thread and keeps the result or the error text.
struct ServeThread {
  ServeThread(SimAppServer& s, SimAppSpecimen& sp) {
    th = std::thread([&] {
      try {
        trials = s.Serve(sp, 2.0);
      } catch (const std::exception& e) {
        error = e.what();
      }
    });
  }
  ~ServeThread() { Join(); }
  void Join() {
    if (th.joinable()) th.join();
  }
  std::thread th;
  long trials = -1;
  std::string error;
};

TEST(SimApp, GenericClientSinusoidOnALinearViscousDamperGivesCTimesV) {
  const dampers::LinearViscousParams p{2.0e5, 0.0};
  dampers::LinearViscous damper(p);
  DamperSpecimen specimen(damper, SmallSignal(p));
  SimAppServer server({"127.0.0.1", 0});
  ServeThread serve(server, specimen);
  // GenericClient's handshake for 1 basic DOF: sizeCtrl {1,1,1,0,1}, sizeDaq {0,0,0,1,0}, 256.
  RawClient c(server.port(), 256);
  ASSERT_TRUE(c.connected());
  c.Handshake({1, 1, 1, 0, 1, 0, 0, 0, 1, 0, 256});
  const double X = 0.01, w = 2 * M_PI * 2.0, dt = 1.0 / 1024;
  for (int k = 1; k <= 300; ++k) {
    const double t = k * dt;
    const double x = X * std::sin(w * t), v = X * w * std::cos(w * t), a = -X * w * w * std::sin(w * t);
    c.Send(3, {x, v, a, t});
    c.Send(10);
    const std::vector<double> r = c.Receive();
    ASSERT_EQ(r.size(), 256u);
    ASSERT_EQ(r[0], p.c * v) << k;  // exactly the damper law
    ASSERT_EQ(r[1], 0.0);
    c.Send(5);
  }
  c.Send(13);
  const std::vector<double> kt = c.Receive();
  EXPECT_EQ(kt[0], 0.0);
  c.Send(14);
  EXPECT_EQ(c.Receive()[0], p.c);
  c.Send(99);
  EXPECT_TRUE(c.Closed());
  serve.Join();
  EXPECT_EQ(serve.error, "");
  EXPECT_EQ(serve.trials, 300);
  EXPECT_EQ(specimen.commits(), 300);
  EXPECT_EQ(specimen.advances(), 300);
}

// A 2-DOF linear spring with a non-symmetric K, to check sizes, packing and column-major order.
class Spring2 : public SimAppSpecimen {
 public:
  int size() const override { return 2; }
  void SetTrial(std::span<const double> d, std::span<const double> v, std::span<const double>, double t) override {
    d_[0] = d[0], d_[1] = d[1];
    v_ok = v.size() == 2;
    t_ = t;
  }
  void GetForce(std::span<double> f) override {
    f[0] = K[0][0] * d_[0] + K[0][1] * d_[1];
    f[1] = K[1][0] * d_[0] + K[1][1] * d_[1];
  }
  void Commit() override {}
  void Matrix(int action, std::span<double> m) override {
    ASSERT_EQ(m.size(), 4u);
    const double s = action == 15 ? 0.5 : 1.0;
    m[0] = s * K[0][0], m[1] = s * K[1][0], m[2] = s * K[0][1], m[3] = s * K[1][1];  // column-major
  }
  static constexpr double K[2][2] = {{1, 2}, {3, 4}};
  double d_[2] = {0, 0}, t_ = 0;
  bool v_ok = false;
};

TEST(SimApp, MatricesAndDaqRepliesHaveTheRightSizeAndOrder) {
  Spring2 sp;
  SimAppServer server({"127.0.0.1", 0});
  ServeThread serve(server, sp);
  RawClient c(server.port(), 8);
  // ctrl: disp 2, vel 2, time; daq: disp 2, force 2, time 1 → reply 5 values from slot 0.
  c.Handshake({2, 2, 0, 0, 1, 2, 0, 0, 2, 1, 8});
  c.Send(3, {0.1, 0.2, 9, 9, 0.75});  // disp, vel, time
  c.Send(6);
  const std::vector<double> daq = c.Receive();
  ASSERT_EQ(daq.size(), 8u);
  EXPECT_EQ(daq[0], 0.1);
  EXPECT_EQ(daq[1], 0.2);
  EXPECT_EQ(daq[2], 1 * 0.1 + 2 * 0.2);
  EXPECT_EQ(daq[3], 3 * 0.1 + 4 * 0.2);
  EXPECT_EQ(daq[4], 0.75);
  EXPECT_EQ(daq[5], 0.0);
  c.Send(10);
  const std::vector<double> f = c.Receive();  // forces at their daq offset (after disp)
  EXPECT_EQ(f[0], 0.0);
  EXPECT_EQ(f[2], 1 * 0.1 + 2 * 0.2);
  EXPECT_EQ(f[3], 3 * 0.1 + 4 * 0.2);
  for (int action : {12, 13, 14, 15}) {
    c.Send(action);
    const std::vector<double> m = c.Receive();
    const double s = action == 15 ? 0.5 : 1.0;
    EXPECT_EQ(m[0], s * 1);
    EXPECT_EQ(m[1], s * 3);
    EXPECT_EQ(m[2], s * 2);
    EXPECT_EQ(m[3], s * 4);
    EXPECT_EQ(m[4], 0.0);
  }
  c.Send(99);
  serve.Join();
  EXPECT_EQ(serve.error, "");
  EXPECT_TRUE(sp.v_ok);
  EXPECT_EQ(sp.t_, 0.75);
}

TEST(SimApp, UnsupportedActionClosesWithAClearError) {
  Spring2 sp;
  SimAppServer server({"127.0.0.1", 0});
  ServeThread serve(server, sp);
  RawClient c(server.port(), 8);
  c.Handshake({2, 2, 2, 0, 1, 0, 0, 0, 2, 0, 8});
  c.Send(4);  // execute: not served
  EXPECT_TRUE(c.Closed());
  serve.Join();
  EXPECT_NE(serve.error.find("action 4 is not supported"), std::string::npos) << serve.error;
}

TEST(SimApp, WrongHandshakeSizesAreRejected) {
  dampers::LinearViscous damper({1.0, 0.0});
  DamperSpecimen sp(damper);
  struct Case {
    std::array<std::int32_t, 11> id;
    const char* says;
  };
  const Case cases[] = {
      {{2, 2, 2, 0, 1, 0, 0, 0, 2, 0, 256}, "sizeCtrl[disp] = 2: the specimen has 1 DOF"},
      {{1, 1, 1, 0, 1, 0, 0, 0, 1, 0, 4}, "dataSize = 4: allowed 5..65536"},
      {{1, 1, 1, 1, 1, 0, 0, 0, 1, 0, 256}, "force control is not supported"},
      {{1, 0, 0, 0, 1, 0, 1, 0, 1, 0, 256}, "sizeDaq[vel] = 1 but sizeCtrl[vel] = 0"},
      {{1, 1, 1, 0, 3, 0, 0, 0, 1, 0, 256}, "sizeCtrl[time] = 3: allowed 0 or 1"},
  };
  for (const Case& k : cases) {
    SimAppServer server({"127.0.0.1", 0});
    ServeThread serve(server, sp);
    RawClient c(server.port(), 256);
    c.Handshake(k.id);
    EXPECT_TRUE(c.Closed());
    serve.Join();
    EXPECT_NE(serve.error.find("handshake rejected: "), std::string::npos) << serve.error;
    EXPECT_NE(serve.error.find(k.says), std::string::npos) << serve.error;
  }
}

TEST(SimApp, ClientVanishingOrSilentIsAnErrorNotAHang) {
  Spring2 sp;
  SimAppServer server({"127.0.0.1", 0});
  {
    ServeThread serve(server, sp);
    {
      RawClient c(server.port(), 8);
      c.Handshake({2, 2, 2, 0, 1, 0, 0, 0, 2, 0, 8});
      c.Send(3, {0, 0, 0, 0, 0, 0, 1});
    }  // closed without 99
    serve.Join();
    EXPECT_NE(serve.error.find("without action 99"), std::string::npos) << serve.error;
  }
  // Nobody connects: Serve gives up after its timeout.
  EXPECT_THROW(server.Serve(sp, 0.1), std::runtime_error);
  EXPECT_THROW(SimAppServer({"10.0.0.1", 0}), std::runtime_error);
}

TEST(SimApp, DamperSpecimenWithoutVelocityOrTimeChannels) {
  const dampers::LinearViscousParams p{100.0, 0.0};
  dampers::LinearViscous damper(p);
  DamperSpecimenOptions o;
  o.step_s = 0.5;
  DamperSpecimen sp(damper, o);
  double f[1];
  sp.SetTrial(std::vector<double>{0.25}, {}, {}, NAN);  // v = (0.25 − 0) / 0.5
  sp.GetForce(f);
  EXPECT_EQ(f[0], 100.0 * 0.5);
  sp.SetTrial(std::vector<double>{0.75}, std::vector<double>{3.0}, {}, 1.0);
  sp.SetTrial(std::vector<double>{0.80}, std::vector<double>{4.0}, {}, 1.0);  // same time: iteration
  sp.GetForce(f);
  EXPECT_EQ(f[0], 300.0);
  EXPECT_EQ(sp.retrials(), 1);
  DamperSpecimen no_step(damper);
  EXPECT_THROW(no_step.SetTrial(std::vector<double>{0.1}, {}, {}, NAN), std::runtime_error);
}

}  // namespace
}  // namespace rths::lablink
