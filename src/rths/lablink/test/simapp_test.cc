// The SimApp server against a client written from the protocol description (raw sockets, the
// way OpenSees' GenericClient talks: int32[11] handshake, then dataSize-f64 messages, action in
// slot 0, disp/vel/accel/time in slots 1..4 for one DOF; update() sends 3 on every Newton
// iteration, getResistingForce() 10, commitState() 5, the destructor 99).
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

#include "rths/dampers/hyperbolic_tangent.h"
#include "rths/dampers/linear_viscous.h"

namespace rths::lablink {
namespace simapp_test {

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
  // Set trial, get force: the force.
  double Trial(std::initializer_list<double> values) {
    Send(3, values);
    Send(10);
    const std::vector<double> r = Receive();
    return r.empty() ? NAN : r[0];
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
        session = s.Serve(sp, 2.0);
        trials = session.trials;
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
  SimAppSession session;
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
  EXPECT_EQ(specimen.iterations(), 0);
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

// OpenFresco's server warns and goes on; rths also replies (NaN), so that nobody hangs.
TEST(SimApp, UnsupportedActionGetsANaNReplyAndAWarningAndTheSessionGoesOn) {
  const dampers::LinearViscousParams p{2.0e5, 0.0};
  dampers::LinearViscous damper(p);
  DamperSpecimen sp(damper);
  SimAppServer server({"127.0.0.1", 0});
  std::vector<std::string> log;
  server.set_log([&](const std::string& m) { log.push_back(m); });
  ServeThread serve(server, sp);
  RawClient c(server.port(), 256);
  c.Handshake({1, 1, 1, 0, 1, 0, 0, 0, 1, 0, 256});
  c.Send(4);  // execute: not served
  std::vector<double> r = c.Receive();
  ASSERT_EQ(r.size(), 256u);
  for (double x : r) ASSERT_TRUE(std::isnan(x));
  c.Send(8);  // get vel: sizeDaq[vel] = 0
  r = c.Receive();
  ASSERT_EQ(r.size(), 256u);
  EXPECT_TRUE(std::isnan(r[0]));
  c.Send(4);  // again: counted, not logged again
  EXPECT_EQ(c.Receive().size(), 256u);
  // The session goes on: the next step is right.
  EXPECT_EQ(c.Trial({0.001, 0.05, 0.0, 0.01}), p.c * 0.05);
  c.Send(5);
  c.Send(99);
  EXPECT_TRUE(c.Closed());
  serve.Join();
  EXPECT_EQ(serve.error, "");
  EXPECT_EQ(serve.session.unsupported, 3);
  ASSERT_EQ(log.size(), 2u);
  EXPECT_NE(log[0].find("action 4 is not supported"), std::string::npos) << log[0];
  EXPECT_NE(log[0].find("NaN"), std::string::npos) << log[0];
  EXPECT_NE(log[1].find("action 8 (get vel)"), std::string::npos) << log[1];
  for (const auto& l : log) EXPECT_EQ(l.find('\n'), std::string::npos);
}

TEST(SimApp, WrongHandshakeSizesAreRejected) {
  dampers::LinearViscous damper({1.0, 0.0});
  DamperSpecimen sp(damper);
  struct Case {
    std::array<std::int32_t, 11> id;
    const char* says;
  };
  const Case cases[] = {
      {{3, 3, 3, 0, 1, 0, 0, 0, 3, 0, 256}, "sizeCtrl[disp] = 3: the specimen has 1 DOF"},
      {{2, 2, 2, 0, 1, 0, 0, 0, 1, 0, 256}, "sizeCtrl[disp] = 2"},
      {{2, 2, 2, 0, 1, 0, 0, 0, 2, 0, 256}, "sizeCtrl[disp] = 2: the specimen has 1 DOF (the command as DOF 2 needs "
                                            "`--command-dof`)"},
      {{1, 1, 1, 0, 0, 0, 0, 0, 1, 0, 256}, "the client sends no time (sizeCtrl[time] = 0): give its time step with "
                                            "`rths lab --simapp ... --dt SECONDS`"},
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

// OpenSees' Newton-Raphson calls update() (action 3) on every iteration of a step, then
// getResistingForce() (10), and commitState() (5) once converged. Every trial is computed from
// the committed state, so the force of the last trial is the converged one: c·v.
TEST(SimApp, NewtonIterationsLastTrialOfAStepGivesCTimesV) {
  for (int iters : {2, 3}) {
    SCOPED_TRACE(iters);
    const dampers::LinearViscousParams p{2.0e5, 0.0};
    dampers::LinearViscous damper(p);
    DamperSpecimen sp(damper, SmallSignal(p));
    SimAppServer server({"127.0.0.1", 0});
    ServeThread serve(server, sp);
    RawClient c(server.port(), 256);
    c.Handshake({1, 1, 1, 0, 1, 0, 0, 0, 1, 0, 256});
    const double X = 0.01, w = 2 * M_PI * 2.0, dt = 0.01;
    double worst = 0;
    int first_iterate_differs = 0;
    for (int k = 1; k <= 100; ++k) {
      const double t = k * dt, x = X * std::sin(w * t), v = X * w * std::cos(w * t), a = -w * w * x;
      double f = NAN;
      for (int j = 0; j < iters; ++j) {
        const double e = 0.5 * (iters - 1 - j);  // the iterate's error, 0 at the converged one
        f = c.Trial({x + e * X, v + e * X * w, a, t});
        if (j == 0 && std::fabs(f - p.c * v) > 1.0) ++first_iterate_differs;
      }
      worst = std::max(worst, std::fabs(f - p.c * v));
      c.Send(5);
    }
    c.Send(99);
    serve.Join();
    EXPECT_EQ(serve.error, "");
    EXPECT_LE(worst, 1e-9);
    EXPECT_EQ(first_iterate_differs, 100);  // the first iterates' forces were not the converged ones
    EXPECT_EQ(sp.trials(), 100 * iters);
    EXPECT_EQ(sp.commits(), 100);
    EXPECT_EQ(sp.iterations(), 100 * (iters - 1));
    EXPECT_EQ(sp.max_trials_per_step(), iters);
  }
}

// A nonlinear damper with memory (the 200 kN MR damper at 2.5 A): three trials per step over the
// link give, bit for bit, the force of a twin damper advanced once per step.
TEST(SimApp, NewtonIterationsOnANonlinearDamperEqualASingleTrialRun) {
  dampers::HyperbolicTangentDamper served(dampers::Mr200kNInitialGuess()), twin(dampers::Mr200kNInitialGuess());
  DamperSpecimenOptions o;
  o.command = 2.5;
  DamperSpecimen sp(served, o);
  SimAppServer server({"127.0.0.1", 0});
  ServeThread serve(server, sp);
  RawClient c(server.port(), 256);
  c.Handshake({1, 1, 1, 0, 1, 0, 0, 0, 1, 0, 256});
  const double X = 0.01, w = 2 * M_PI * 1.0, dt = 1.0 / 1024;
  Motion m0{};
  int steps_iterates_differ = 0;
  for (int k = 1; k <= 1024; ++k) {
    const double t = k * dt;
    const Motion m1{X * std::sin(w * t), X * w * std::cos(w * t), -X * w * w * std::sin(w * t)};
    twin.Advance(dt, m0, m1, 2.5);
    const double f0 = c.Trial({m1.x + 0.2 * X, 1.5 * m1.v, m1.a, t});
    const double f1 = c.Trial({m1.x - 0.1 * X, -m1.v, m1.a, t});
    const double f = c.Trial({m1.x, m1.v, m1.a, t});
    steps_iterates_differ += f0 != twin.force() && f1 != twin.force();
    ASSERT_EQ(f, twin.force()) << "step " << k;
    c.Send(5);
    m0 = m1;
  }
  c.Send(99);
  serve.Join();
  EXPECT_EQ(serve.error, "");
  EXPECT_GT(steps_iterates_differ, 1000);
  EXPECT_GT(std::fabs(twin.force()), 1e3);  // a real force, not a damper at rest
}

// A static pre-analysis (LoadControl 0.1 × 10: Domain time = load factor 0.1 … 1, velocity 0),
// then `loadConst -time 0.0` and a transient analysis whose Domain time restarts at dt; twice.
// The forces are k·x in the static part and c·v + k·x from the first transient step on; the
// restart and a static step (a trial at the committed time) are logged once each.
TEST(SimApp, TimeResetAfterAStaticPreAnalysisForcesRightFromTheFirstTransientStep) {
  const dampers::LinearViscousParams p{2.0e5, 1.0e4};
  dampers::LinearViscous damper(p);
  std::vector<std::string> log;
  DamperSpecimenOptions o = SmallSignal(p);
  o.log = [&](const std::string& m) { log.push_back(m); };
  DamperSpecimen sp(damper, o);
  SimAppServer server({"127.0.0.1", 0});
  ServeThread serve(server, sp);
  RawClient c(server.port(), 256);
  c.Handshake({1, 1, 1, 0, 1, 0, 0, 0, 1, 0, 256});
  const double xs = 0.002;  // the static offset reached at load factor 1
  double worst_static = 0, worst_transient = 0;
  for (int k = 1; k <= 10; ++k) {
    const double lambda = 0.1 * k, x = xs * lambda;
    c.Trial({x + 1e-4, 0, 0, lambda});  // a first iterate, then the converged one
    worst_static = std::max(worst_static, std::fabs(c.Trial({x, 0, 0, lambda}) - p.k * x));
    c.Send(5);
  }
  const double X = 0.005, w = 2 * M_PI * 2.0, dt = 0.01;
  double x = 0;
  for (int cycle = 0; cycle < 2; ++cycle) {  // loadConst -time 0.0 before each
    for (int k = 1; k <= 50; ++k) {
      const double t = k * dt, v = X * w * std::cos(w * t);
      x = xs + X * std::sin(w * t);
      c.Trial({x + 1e-3, v + 0.1, 0, t});
      const double f = c.Trial({x, v, 0, t});
      worst_transient = std::max(worst_transient, std::fabs(f - (p.c * v + p.k * x)));
      if (k == 1) {
        EXPECT_NEAR(f, p.c * v + p.k * x, 1e-9) << "first transient step of cycle " << cycle;
      }
      c.Send(5);
    }
  }
  // A static step: a trial at the committed time (h = 0) with zero velocity: the static force.
  const double t_last = 50 * dt;
  EXPECT_NEAR(c.Trial({x + 0.001, 0, 0, t_last}), p.k * (x + 0.001), 1e-9);
  c.Send(5);
  c.Send(99);
  serve.Join();
  EXPECT_EQ(serve.error, "");
  EXPECT_LE(worst_static, 1e-9);
  EXPECT_LE(worst_transient, 1e-9);
  EXPECT_EQ(sp.restarts(), 2);
  EXPECT_EQ(sp.static_steps(), 1);
  int restart_lines = 0, static_lines = 0;
  for (const auto& l : log) {
    restart_lines += l.find("a restart") != std::string::npos;
    static_lines += l.find("a static step") != std::string::npos;
    EXPECT_EQ(l.find('\n'), std::string::npos);
  }
  EXPECT_EQ(restart_lines, 1);
  EXPECT_EQ(static_lines, 1);
  EXPECT_EQ(log.size(), 2u);
}

// OpenFresco's C genericClient and the MATLAB client send no time: the step comes from
// step_s (`rths lab --dt`), and without it the handshake is refused, naming --dt.
TEST(SimApp, ClientWithoutTimeNeedsTheStepAndThenGetsTheRightForce) {
  const dampers::LinearViscousParams p{2.0e5, 0.0};
  dampers::LinearViscous damper(p);
  {
    DamperSpecimen sp(damper);
    SimAppServer server({"127.0.0.1", 0});
    ServeThread serve(server, sp);
    RawClient c(server.port(), 256);
    c.Handshake({1, 0, 0, 0, 0, 0, 0, 0, 1, 0, 256});
    EXPECT_TRUE(c.Closed());
    serve.Join();
    EXPECT_NE(serve.error.find("handshake rejected"), std::string::npos) << serve.error;
    EXPECT_NE(serve.error.find("--dt"), std::string::npos) << serve.error;
    EXPECT_EQ(serve.error.find('\n'), std::string::npos) << serve.error;
  }
  DamperSpecimenOptions o;
  o.step_s = 0.01;  // the client's own step
  DamperSpecimen sp(damper, o);
  SimAppServer server({"127.0.0.1", 0});
  ServeThread serve(server, sp);
  RawClient c(server.port(), 256);
  c.Handshake({1, 0, 0, 0, 0, 0, 0, 0, 1, 0, 256});  // displacement only
  const double X = 0.01, w = 2 * M_PI * 2.0;
  double x_prev = 0, worst = 0;
  for (int k = 1; k <= 100; ++k) {
    const double x = X * std::sin(w * k * o.step_s);
    c.Trial({x + 0.002});  // an iterate
    const double f = c.Trial({x});
    worst = std::max(worst, std::fabs(f - p.c * (x - x_prev) / o.step_s));
    c.Send(5);
    x_prev = x;
  }
  c.Send(99);
  serve.Join();
  EXPECT_EQ(serve.error, "");
  EXPECT_LE(worst, 1e-9);
}

// The command as DOF 2: its "displacement" is the damper's command for that trial.
TEST(SimApp, CommandSentAsDof2DrivesTheDamperAndOneDofWithoutACommandIsRefused) {
  DamperSpecimenOptions o;
  o.command = NAN;
  o.no_command = "no damper command: reason given by the caller";
  {
    dampers::HyperbolicTangentDamper d(dampers::Mr200kNInitialGuess());
    DamperSpecimen sp(d, o);
    SimAppServer server({"127.0.0.1", 0});
    ServeThread serve(server, sp);
    RawClient c(server.port(), 256);
    c.Handshake({1, 1, 1, 0, 1, 0, 0, 0, 1, 0, 256});
    EXPECT_TRUE(c.Closed());
    serve.Join();
    EXPECT_NE(serve.error.find("reason given by the caller"), std::string::npos) << serve.error;
  }
  dampers::HyperbolicTangentDamper served(dampers::Mr200kNInitialGuess()), twin(dampers::Mr200kNInitialGuess()),
      off(dampers::Mr200kNInitialGuess());
  o.damping = 1234;
  o.command_dof = true;
  {  // With command_dof, a 1-DOF client is refused.
    dampers::HyperbolicTangentDamper d(dampers::Mr200kNInitialGuess());
    DamperSpecimen sp1(d, o);
    SimAppServer server({"127.0.0.1", 0});
    ServeThread serve(server, sp1);
    RawClient c(server.port(), 256);
    c.Handshake({1, 1, 1, 0, 1, 0, 0, 0, 1, 0, 256});
    EXPECT_TRUE(c.Closed());
    serve.Join();
    EXPECT_NE(serve.error.find("with --command-dof the client sends 2 DOF"), std::string::npos) << serve.error;
  }
  DamperSpecimen sp(served, o);
  SimAppServer server({"127.0.0.1", 0});
  ServeThread serve(server, sp);
  RawClient c(server.port(), 256);
  c.Handshake({2, 2, 2, 0, 1, 0, 0, 0, 2, 0, 256});  // GenericClient with 2 DOF
  const double X = 0.01, w = 2 * M_PI * 1.0, dt = 1.0 / 1024;
  Motion m0{};
  double largest_gap = 0;
  for (int k = 1; k <= 512; ++k) {
    const double t = k * dt, u = k <= 384 ? 2.5 : 0.0;
    const Motion m1{X * std::sin(w * t), X * w * std::cos(w * t), -X * w * w * std::sin(w * t)};
    twin.Advance(dt, m0, m1, u);
    off.Advance(dt, m0, m1, 0.0);
    c.Send(3, {m1.x, u, m1.v, 0, m1.a, 0, t});
    c.Send(10);
    const std::vector<double> r = c.Receive();
    ASSERT_EQ(r.size(), 256u);
    ASSERT_EQ(r[0], twin.force()) << k;
    ASSERT_EQ(r[1], 0.0);
    largest_gap = std::max(largest_gap, std::fabs(twin.force() - off.force()));
    c.Send(5);
    m0 = m1;
  }
  c.Send(14);
  const std::vector<double> cm = c.Receive();
  EXPECT_EQ(cm[0], 1234.0);
  EXPECT_EQ(cm[1], 0.0);
  EXPECT_EQ(cm[2], 0.0);
  EXPECT_EQ(cm[3], 0.0);
  c.Send(99);
  serve.Join();
  EXPECT_EQ(serve.error, "");
  EXPECT_EQ(sp.last_command(), 0.0);
  EXPECT_GT(largest_gap, 1e4);  // 2.5 A and 0 A differ by more than 10 kN: the command arrived
}

class NoSave final : public dampers::Damper {
 public:
  std::string_view name() const override { return "no_save"; }
  void Reset() override {}
  void Advance(double, const Motion&, const Motion&, double) noexcept override {}
  double force() const noexcept override { return 0; }
  bool healthy() const noexcept override { return true; }
};

TEST(SimApp, DamperThatCannotSaveItsStateIsRefused) {
  NoSave d;
  try {
    DamperSpecimen sp(d);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no_save model cannot save its state"), std::string::npos) << e.what();
  }
}

}  // namespace simapp_test
}  // namespace rths::lablink
