// End-to-end tests of the run modes on the command line: realtime and lab runs give the same
// results as a virtual run; lab-link faults (drops, a stall, a killed rig) are detected, counted
// and handled by the policy, and nothing hangs; kill -9 of a running test leaves a journal that
// `rths recover` turns into a readable signals.h5 holding at least (elapsed − 1 s) of samples.
// Each test runs a few seconds of test time at most.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kRths = std::string(RTHS_BINARY_DIR) + "/apps/rths";
const std::string kScenario = std::string(RTHS_SOURCE_DIR) + "/scenarios/building_mr_benchmark.toml";
// The benchmark on the synthetic motion (short and fast), Lehigh transfer system with its
// seeded sensor noise, so that the lab side carries real state.
const std::string kSets =
    " --set excitation.source=synthetic --set setup=lehigh --set control=clipped_optimal_bang_bang";
// Client-side runs: the overrun abort is off, so that a loaded test machine (a CI runner, ctest in
// parallel) cannot trip the test; the abort itself is tested with a fake clock in runtime/ and
// its safe stop in hybrid/. Overruns never change the results (catch-up steps every tick).
const std::string kNoAbort = " --overrun-abort 0";

fs::path Dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / "rths_modes_test" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

int Exit(int rc) { return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1; }

int RunCli(const std::string& args, const fs::path& dir) {
  std::string cmd = kRths + " " + args + " --quiet --out " + dir.string() + " > " + (dir / "stdout").string() +
                    " 2> " + (dir / "stderr").string();
  return Exit(std::system(cmd.c_str()));
}

json Summary(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  if (!in) return json();
  return json::parse(in);
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}

// A background process started through the shell; killed (SIGKILL) on destruction if still there.
struct Background {
  pid_t pid = -1;
  fs::path out;
  Background(const std::string& args, const fs::path& dir, const std::string& name) {
    out = dir / (name + ".out");
    std::string cmd = "exec " + kRths + " " + args + " > " + out.string() + " 2> " + (dir / (name + ".err")).string();
    pid = fork();
    if (pid == 0) {
      execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
  }
  // Waits for "listening on HOST:PORT" on stdout; returns the port (or -1 after 10 s).
  int Port() const {
    for (int i = 0; i < 1000; ++i) {
      std::string s = Slurp(out);
      auto p = s.find("listening on ");
      if (p != std::string::npos && s.find('\n', p) != std::string::npos) {
        auto colon = s.rfind(':', s.find('\n', p));
        return std::stoi(s.substr(colon + 1));
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return -1;
  }
  int Wait() {
    int st = 0;
    waitpid(pid, &st, 0);
    pid = -1;
    return st;
  }
  void Kill() {
    if (pid > 0) {
      kill(pid, SIGKILL);
      Wait();
    }
  }
  ~Background() { Kill(); }
};

void ExpectSamePeaks(const json& a, const json& b) {
  ASSERT_TRUE(a.contains("peaks") && b.contains("peaks"));
  EXPECT_EQ(a["peaks"], b["peaks"]);
  EXPECT_EQ(a["tracking"]["J2_pct"], b["tracking"]["J2_pct"]);
  EXPECT_EQ(a["stop"]["reason"], b["stop"]["reason"]);
}

TEST(Modes, RealtimeGivesTheVirtualResultsAndReportsItsTiming) {
  const std::string args = "run " + kScenario + kSets + " --set duration_s=1.5";
  auto dv = Dir("rt_virtual"), dr = Dir("rt_realtime");
  ASSERT_EQ(RunCli(args, dv), 0) << Slurp(dv / "stderr");
  ASSERT_EQ(RunCli(args + " --mode realtime" + kNoAbort, dr), 0) << Slurp(dr / "stderr");
  json v = Summary(dv), r = Summary(dr);
  EXPECT_EQ(r["mode"], "realtime");
  // Catch-up never skips a tick and the loop does not depend on the clock: equal results, with
  // or without overruns.
  ExpectSamePeaks(v, r);
  const json& rt = r["realtime"];
  ASSERT_TRUE(rt.is_object());
  EXPECT_GE(rt["overruns"].get<double>(), 0);
  for (const char* fig : {"wakeup_latency_us", "period_jitter_us", "compute_us"})
    for (const char* st : {"p50", "p99", "p999", "max"}) {
      ASSERT_TRUE(rt[fig].contains(st)) << fig << "." << st;
      EXPECT_GE(rt[fig][st].get<double>(), 0.0);
    }
  EXPECT_EQ(rt["steps"].get<long>(), 1536);
  EXPECT_EQ(r["recording"]["journal_ring_overflows"], 0);
  EXPECT_TRUE(fs::exists(dr / "signals.h5"));
  EXPECT_FALSE(fs::exists(dr / "signals.journal"));  // removed once signals.h5 is written
  // The per-step figures are in signals.h5 too: /realtime/<figure>, one sample per step.
  std::string cmd = "h5dump -H " + (dr / "signals.h5").string() + " > " + (dr / "dump").string() + " 2>&1";
  ASSERT_EQ(Exit(std::system(cmd.c_str())), 0);
  const std::string dump = Slurp(dr / "dump");
  for (const char* ch : {"rt_wakeup_latency_us", "rt_compute_us", "rt_period_jitter_us"})
    EXPECT_NE(dump.find(std::string("DATASET \"") + ch + "\""), std::string::npos) << ch;
  EXPECT_NE(dump.find("GROUP \"realtime\""), std::string::npos);
  EXPECT_NE(dump.find("( 1536 )"), std::string::npos);
}

// The rotor RTDS test (seed 000) runs its test phase on the executive too, with the same results.
TEST(Modes, RotorRtdsRealtimeGivesTheVirtualResults) {
  const std::string args = "run " + std::string(RTHS_SOURCE_DIR) +
                           "/scenarios/rotor_lag_damper_rtds.toml --set duration_s=1.5 --set identification.duration_s=5";
  auto dv = Dir("rotor_virtual"), dr = Dir("rotor_realtime");
  ASSERT_EQ(RunCli(args, dv), 0) << Slurp(dv / "stderr");
  ASSERT_EQ(RunCli(args + " --mode realtime" + kNoAbort, dr), 0) << Slurp(dr / "stderr");
  json v = Summary(dv), r = Summary(dr);
  EXPECT_EQ(r["mode"], "realtime");
  EXPECT_EQ(v["peaks"], r["peaks"]);
  EXPECT_EQ(v["stop"], r["stop"]);
  EXPECT_EQ(r["realtime"]["steps"].get<long>(), 1500);
}

TEST(Modes, LabModeWithAPerfectLinkGivesTheVirtualResults) {
  auto d = Dir("lab_perfect"), dv = Dir("lab_virtual");
  Background rig("lab --listen 127.0.0.1:0 " + kScenario + kSets + " --sessions 1", d, "rig");
  const int port = rig.Port();
  ASSERT_GT(port, 0) << Slurp(d / "rig.err");
  const std::string args = "run " + kScenario + kSets + " --set duration_s=1.5";
  ASSERT_EQ(RunCli(args, dv), 0) << Slurp(dv / "stderr");
  ASSERT_EQ(RunCli(args + " --mode lab --lab 127.0.0.1:" + std::to_string(port) + " --link-timeout-ms 50" + kNoAbort, d), 0)
      << Slurp(d / "stderr");
  json v = Summary(dv), l = Summary(d);
  EXPECT_EQ(l["mode"], "lab");
  ExpectSamePeaks(v, l);
  EXPECT_EQ(l["lab"]["datagrams_lost"], 0);
  EXPECT_EQ(l["lab"]["replies_filled"], 0);
  EXPECT_EQ(Exit(rig.Wait()), 0);
  EXPECT_NE(Slurp(d / "rig.err").find("1536 steps"), std::string::npos) << Slurp(d / "rig.err");
}

// Busy-polling on both sides (--link-busy-poll) changes only when each side reads its socket: the
// physics is the virtual run's exactly.
TEST(Modes, LabModeWithBusyPollGivesTheVirtualResults) {
  auto d = Dir("lab_busy"), dv = Dir("lab_busy_virtual");
  Background rig("lab --listen 127.0.0.1:0 " + kScenario + kSets + " --sessions 1 --link-busy-poll 0.3", d, "rig");
  const int port = rig.Port();
  ASSERT_GT(port, 0) << Slurp(d / "rig.err");
  const std::string args = "run " + kScenario + kSets + " --set duration_s=1.5";
  ASSERT_EQ(RunCli(args, dv), 0) << Slurp(dv / "stderr");
  ASSERT_EQ(RunCli(args + " --mode lab --lab 127.0.0.1:" + std::to_string(port) + " --link-timeout-ms 50 --link-busy-poll 0.3" +
                       kNoAbort,
                   d),
            0)
      << Slurp(d / "stderr");
  json v = Summary(dv), l = Summary(d);
  EXPECT_EQ(l["mode"], "lab");
  EXPECT_EQ(v["peaks"], l["peaks"]);
  EXPECT_EQ(v["stop"], l["stop"]);
  EXPECT_EQ(l["lab"]["replies_filled"], 0);
  EXPECT_EQ(Exit(rig.Wait()), 0);
}

TEST(Modes, LinkDropsAreCountedAndFilledByThePolicy) {
  auto d = Dir("lab_drops");
  Background rig("lab --listen 127.0.0.1:0 " + kScenario + kSets + " --sessions 1 --faults drop=0.01,dup=0.01,reorder=0.01,seed=7", d, "rig");
  const int port = rig.Port();
  ASSERT_GT(port, 0) << Slurp(d / "rig.err");
  const int rc = RunCli("run " + kScenario + kSets + " --set duration_s=1.5 --mode lab --lab 127.0.0.1:" +
                         std::to_string(port) + " --link-max-missing 5 --link-timeout-ms 20" + kNoAbort,
                     d);
  // The 20 ms reply deadline (default: one 0.98 ms period) keeps a reply that a loaded machine
  // delivers late from counting as missing: what is counted here is the rig's drops.
  json l = Summary(d);
  ASSERT_TRUE(l.contains("lab")) << Slurp(d / "stderr");
  EXPECT_EQ(rc, 0) << l["stop"].dump();
  // ~1 % of 1536 replies dropped by the rig: each one a lost datagram filled by "hold".
  EXPECT_GT(l["lab"]["datagrams_lost"].get<int>(), 3);
  EXPECT_LT(l["lab"]["datagrams_lost"].get<int>(), 60);
  EXPECT_EQ(l["lab"]["replies_filled"], l["lab"]["replies_missing"]);
  EXPECT_GT(l["lab"]["datagrams_duplicated"].get<int>() + l["lab"]["datagrams_reordered"].get<int>() +
                l["lab"]["datagrams_late"].get<int>(),
            0);
}

TEST(Modes, ALinkStallLongerThanThePolicyTripsWithTheReasonRecorded) {
  auto d = Dir("lab_stall");
  // The rig stalls for 300 ms at 0.5 s. With a 20 ms reply deadline the six missing replies that
  // trip the link take 120 ms, inside the stall; a loaded machine's scheduling delays of a few ms
  // (which the default one-period deadline would count as missing, and did, tripping the link at
  // 0.33 s in a fresh-clone `make test`) are not counted.
  Background rig("lab --listen 127.0.0.1:0 " + kScenario + kSets + " --sessions 1 --faults stall_at=0.5,stall=0.3", d, "rig");
  const int port = rig.Port();
  ASSERT_GT(port, 0) << Slurp(d / "rig.err");
  const int rc = RunCli("run " + kScenario + kSets + " --set duration_s=1.5 --mode lab --lab 127.0.0.1:" +
                         std::to_string(port) + " --link-max-missing 5 --link-timeout-ms 20" + kNoAbort,
                     d);
  EXPECT_EQ(rc, 3) << Slurp(d / "stderr");
  json l = Summary(d);
  EXPECT_EQ(l["stop"]["reason"], "failsafe:link");
  EXPECT_NEAR(l["stop"]["time_s"].get<double>(), 0.5 + 6.0 / 1024, 3.0 / 1024);
  EXPECT_EQ(l["lab"]["max_consecutive_missing"].get<int>(), 6);
  EXPECT_TRUE(fs::exists(d / "signals.h5"));
}

TEST(Modes, AKilledRigEndsTheTestOnTheLinkPolicyWithoutHanging) {
  auto d = Dir("lab_killed");
  Background rig("lab --listen 127.0.0.1:0 " + kScenario + kSets + " --sessions 1", d, "rig");
  const int port = rig.Port();
  ASSERT_GT(port, 0) << Slurp(d / "rig.err");
  Background test("run " + kScenario + kSets + " --set duration_s=20 --quiet --mode lab --lab 127.0.0.1:" +
                      std::to_string(port) + kNoAbort + " --out " + d.string(),
                  d, "test");
  // Kill the rig half a second into the paced run: the journal appears when the run starts (on a
  // loaded machine that can be well after the processes start).
  for (int i = 0; i < 400 && !fs::exists(d / "signals.journal"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  rig.Kill();
  auto t0 = std::chrono::steady_clock::now();
  const int st = test.Wait();
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(Exit(st), 3) << Slurp(d / "test.err");
  EXPECT_LT(waited, 5.0);  // a bound against a hang, not a speed figure
  json l = Summary(d);
  EXPECT_EQ(l["stop"]["reason"], "failsafe:link");
  EXPECT_GT(l["stop"]["time_s"].get<double>(), 0.3);
}

TEST(Modes, KillNineLeavesAJournalThatRecoverTurnsIntoHdf5) {
  auto d = Dir("kill9");
  Background test("run " + kScenario + kSets + " --set duration_s=30 --quiet --mode realtime" + kNoAbort + " --out " + d.string(), d, "test");
  auto t0 = std::chrono::steady_clock::now();
  // Wait for the journal to appear (the test has started), then let it run about 2.5 s.
  for (int i = 0; i < 500 && !fs::exists(d / "signals.journal"); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(fs::exists(d / "signals.journal")) << Slurp(d / "test.err");
  auto started = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  test.Kill();
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  (void)t0;
  auto dr = Dir("kill9_recover");
  std::string cmd = kRths + " recover " + d.string() + " --out " + (dr / "signals.h5").string() + " > " +
                    (dr / "stdout").string() + " 2>&1";
  ASSERT_EQ(Exit(std::system(cmd.c_str())), 0) << Slurp(dr / "stdout");
  // The recovered file opens (h5dump) and holds at least (elapsed − 1 s) of samples at 1024 Hz.
  std::string out = Slurp(dr / "stdout");
  auto p = out.find("recovered ");
  ASSERT_NE(p, std::string::npos) << out;
  const long samples = std::stol(out.substr(p + 10));
  EXPECT_GE(samples, static_cast<long>((elapsed - 1.0) * 1024)) << out;
  EXPECT_NE(out.find("did not end cleanly"), std::string::npos) << out;
  std::string h5 = "h5dump -H " + (dr / "signals.h5").string() + " > " + (dr / "dump").string() + " 2>&1";
  ASSERT_EQ(Exit(std::system(h5.c_str())), 0) << Slurp(dr / "dump");
  EXPECT_NE(Slurp(dr / "dump").find("\"xm\""), std::string::npos);
}

// A SimApp client written from OpenSees' GenericClient behaviour: int32[11] handshake, then
// dataSize doubles per message, action in slot 0 (3 update, 10 getResistingForce, 5 commitState,
// 99 destructor), disp/vel/accel/time in slots 1..4 for one DOF.
struct SimAppClient {
  int fd = -1;
  int n = 256;
  bool Connect(int port) {
    fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return false;
    timeval tv{5, 0};
    setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    return true;
  }
  ~SimAppClient() { Close(); }
  void Close() {
    if (fd >= 0) close(fd);
    fd = -1;
  }
  bool Handshake(std::array<std::int32_t, 11> id) {
    n = id[10];
    return send(fd, id.data(), sizeof id, MSG_NOSIGNAL) == static_cast<ssize_t>(sizeof id);
  }
  bool Message(std::initializer_list<double> v) {
    std::vector<double> m(n, 0.0);
    std::copy(v.begin(), v.end(), m.begin());
    return send(fd, m.data(), m.size() * sizeof(double), MSG_NOSIGNAL) == static_cast<ssize_t>(m.size() * sizeof(double));
  }
  std::vector<double> Reply() {
    std::vector<double> m(n, 0.0);
    auto* p = reinterpret_cast<char*>(m.data());
    std::size_t got = 0;
    while (got < m.size() * sizeof(double)) {
      ssize_t r = recv(fd, p + got, m.size() * sizeof(double) - got, 0);
      if (r <= 0) return {};
      got += static_cast<std::size_t>(r);
    }
    return m;
  }
  // update() then getResistingForce(): the force (NaN when the reply is missing).
  double Trial(std::initializer_list<double> v) {
    std::vector<double> m(v);
    m.insert(m.begin(), 3.0);
    std::vector<double> msg(n, 0.0);
    std::copy(m.begin(), m.end(), msg.begin());
    if (send(fd, msg.data(), msg.size() * sizeof(double), MSG_NOSIGNAL) != static_cast<ssize_t>(msg.size() * sizeof(double)))
      return NAN;
    if (!Message({10})) return NAN;
    auto r = Reply();
    return r.empty() ? NAN : r[0];
  }
};

// The last line of a file.
std::string LastLine(const fs::path& p) {
  std::string s = Slurp(p);
  while (!s.empty() && s.back() == '\n') s.pop_back();
  return s.substr(s.rfind('\n') + 1);
}

const std::string kSimAppSets = " --set excitation.source=synthetic --set setup=sim";

// `rths lab --simapp` serves a scenario's damper to an OpenSees GenericClient whose Newton
// iterations call update() twice per step: the force of the last trial is c·v, and the exit
// status is 0 because the session ended with action 99.
TEST(Modes, SimAppServesTheScenarioDamperToAGenericClient) {
  auto d = Dir("simapp");
  const std::string sets = kSimAppSets + " --set damper.model=linear_viscous --set damper.c_N_s_per_m=2e5";
  Background rig("lab --simapp 127.0.0.1:0 " + kScenario + sets + " --sessions 1", d, "rig");
  const int port = rig.Port();
  ASSERT_GT(port, 0) << Slurp(d / "rig.err");
  SimAppClient c;
  ASSERT_TRUE(c.Connect(port));
  ASSERT_TRUE(c.Handshake({1, 1, 1, 0, 1, 0, 0, 0, 1, 0, 256}));  // GenericClient, 1 DOF
  const double X = 0.005, w = 2 * M_PI * 1.5, dt = 1.0 / 1024;
  double worst = 0;
  for (int k = 1; k <= 200; ++k) {
    const double t = k * dt, x = X * std::sin(w * t), v = X * w * std::cos(w * t);
    const double f_first = c.Trial({x + 0.3 * X, 0.5 * v, -w * w * x, t});  // Newton iterate 1
    const double f = c.Trial({x, v, -w * w * x, t});                         // iterate 2: converged
    ASSERT_FALSE(std::isnan(f_first)) << k;
    worst = std::max(worst, std::fabs(f - 2e5 * v));
    ASSERT_TRUE(c.Message({5})) << k;
  }
  EXPECT_LE(worst, 1e-9);
  ASSERT_TRUE(c.Message({99}));
  c.Close();
  EXPECT_EQ(Exit(rig.Wait()), 0) << Slurp(d / "rig.err");
  EXPECT_NE(Slurp(d / "rig.err").find("ended with action 99: 400 trials in 200 commits (200 Newton iterations"),
            std::string::npos)
      << Slurp(d / "rig.err");
}

// The forces a rig serves for 200 steps of a 1.5 Hz, 10 mm sinusoid, then the logged command
// (NaN when none is logged). dof2_command >= 0: a 2-DOF client sending it as DOF 2.
std::vector<double> ServedForces(const std::string& name, const std::string& args, double dof2_command = -1) {
  auto d = Dir(name);
  Background rig("lab --simapp 127.0.0.1:0 " + kScenario + kSimAppSets + args + " --sessions 1", d, "rig");
  const int port = rig.Port();
  EXPECT_GT(port, 0) << Slurp(d / "rig.err");
  SimAppClient c;
  if (port <= 0 || !c.Connect(port)) return {};
  const bool dof2 = dof2_command >= 0;
  if (dof2)
    c.Handshake({2, 2, 2, 0, 1, 0, 0, 0, 2, 0, 256});
  else
    c.Handshake({1, 1, 1, 0, 1, 0, 0, 0, 1, 0, 256});
  std::vector<double> f;
  const double X = 0.01, w = 2 * M_PI * 1.5, dt = 1.0 / 1024;
  for (int k = 1; k <= 200; ++k) {
    const double t = k * dt, x = X * std::sin(w * t), v = X * w * std::cos(w * t);
    f.push_back(dof2 ? c.Trial({x, dof2_command, v, 0, -w * w * x, 0, t}) : c.Trial({x, v, -w * w * x, t}));
    c.Message({5});
  }
  c.Message({99});
  c.Close();
  EXPECT_EQ(Exit(rig.Wait()), 0) << Slurp(d / "rig.err");
  f.push_back(0);  // a marker: the log line follows as the command below
  const std::string err = Slurp(d / "rig.err");
  const auto at = err.find("at command ");
  f.back() = at == std::string::npos ? NAN : std::stod(err.substr(at + 11));
  return f;
}

// The MR damper is served at the scenario's control case: passive_on is 2.5 A (seed 002,
// control::kPassiveOnCurrent; docs/scenarios.md passive_on_current_A), the same forces as an
// explicit --command 2.5, and different from passive_off (0 A).
TEST(Modes, SimAppServesTheControlCaseCommand) {
  const std::vector<double> on = ServedForces("simapp_on", " --set control=passive_on");
  const std::vector<double> cmd = ServedForces("simapp_cmd", " --set control=passive_off --command 2.5");
  const std::vector<double> off = ServedForces("simapp_off", " --set control=passive_off");
  // A feedback control case with the command sent by the client as DOF 2.
  const std::vector<double> dof2 =
      ServedForces("simapp_dof2", " --set control=clipped_optimal_bang_bang --command-dof", 2.5);
  ASSERT_EQ(dof2.size(), 201u);
  ASSERT_EQ(on.size(), 201u);
  ASSERT_EQ(cmd.size(), 201u);
  ASSERT_EQ(off.size(), 201u);
  EXPECT_EQ(on.back(), 2.5);   // the logged command
  EXPECT_EQ(cmd.back(), 2.5);
  EXPECT_EQ(off.back(), 0.0);
  double gap = 0;
  for (int k = 0; k < 200; ++k) {
    ASSERT_EQ(on[k], cmd[k]) << k;
    ASSERT_EQ(on[k], dof2[k]) << k;
    gap = std::max(gap, std::fabs(on[k] - off[k]));
  }
  EXPECT_GT(gap, 1e4);  // 2.5 A against 0 A on the 200 kN damper: tens of kN
}

// The exit status says whether every session ended with action 99; the reason is on one line.
TEST(Modes, SimAppExitStatusSaysWhetherAllSessionsEndedWell) {
  const std::string lin = kSimAppSets + " --set damper.model=linear_viscous --set damper.c_N_s_per_m=2e5";
  {  // A client that sends no time, without --dt: rejected, exit 3, the reason names --dt.
    auto d = Dir("simapp_nodt");
    Background rig("lab --simapp 127.0.0.1:0 " + kScenario + lin + " --sessions 1", d, "rig");
    const int port = rig.Port();
    ASSERT_GT(port, 0) << Slurp(d / "rig.err");
    SimAppClient c;
    ASSERT_TRUE(c.Connect(port));
    c.Handshake({1, 0, 0, 0, 0, 0, 0, 0, 1, 0, 256});
    EXPECT_TRUE(c.Reply().empty());  // closed
    EXPECT_EQ(Exit(rig.Wait()), 3) << Slurp(d / "rig.err");
    const std::string last = LastLine(d / "rig.err");
    EXPECT_NE(last.find("did not end with action 99"), std::string::npos) << last;
    EXPECT_NE(last.find("handshake rejected"), std::string::npos) << last;
    EXPECT_NE(last.find("--dt"), std::string::npos) << last;
  }
  {  // With --dt: session 1 (no time, an unsupported action, 99) is right; session 2 vanishes.
    auto d = Dir("simapp_two");
    Background rig("lab --simapp 127.0.0.1:0 " + kScenario + lin + " --dt 0.01 --sessions 2", d, "rig");
    const int port = rig.Port();
    ASSERT_GT(port, 0) << Slurp(d / "rig.err");
    {
      SimAppClient c;
      ASSERT_TRUE(c.Connect(port));
      c.Handshake({1, 0, 0, 0, 0, 0, 0, 0, 1, 0, 256});
      c.Message({4});  // execute: unsupported, answered with NaN
      const auto r = c.Reply();
      ASSERT_EQ(r.size(), 256u);
      EXPECT_TRUE(std::isnan(r[0]));
      double x_prev = 0, worst = 0;
      for (int k = 1; k <= 50; ++k) {
        const double x = 0.01 * std::sin(2 * M_PI * 2.0 * k * 0.01);
        c.Trial({x + 0.001});
        worst = std::max(worst, std::fabs(c.Trial({x}) - 2e5 * (x - x_prev) / 0.01));
        c.Message({5});
        x_prev = x;
      }
      EXPECT_LE(worst, 1e-9);
      c.Message({99});
    }
    {
      SimAppClient c;
      ASSERT_TRUE(c.Connect(port));
      c.Handshake({1, 0, 0, 0, 0, 0, 0, 0, 1, 0, 256});
      c.Trial({0.001});
    }  // closed without 99
    EXPECT_EQ(Exit(rig.Wait()), 3) << Slurp(d / "rig.err");
    const std::string err = Slurp(d / "rig.err");
    EXPECT_NE(err.find("client 1 ended with action 99: 100 trials in 50 commits"), std::string::npos) << err;
    EXPECT_NE(err.find("warning: message 1: action 4 is not supported"), std::string::npos) << err;
    const std::string last = LastLine(d / "rig.err");
    EXPECT_NE(last.find("1 of 2 sessions did not end with action 99; the first: client 2:"), std::string::npos) << last;
    EXPECT_NE(last.find("without action 99"), std::string::npos) << last;
  }
  {  // Nobody connects.
    auto d = Dir("simapp_nobody");
    EXPECT_EQ(Exit(std::system((kRths + " lab --simapp 127.0.0.1:0 " + kScenario + lin +
                                " --sessions 1 --idle-timeout 0.2 > " + (d / "out").string() + " 2> " +
                                (d / "err").string())
                                   .c_str())),
              3);
    EXPECT_NE(LastLine(d / "err").find("no client connected"), std::string::npos) << Slurp(d / "err");
  }
  {  // A feedback control case and no command: refused before listening (exit 2), naming --command.
    auto d = Dir("simapp_feedback");
    EXPECT_EQ(Exit(std::system((kRths + " lab --simapp 127.0.0.1:0 " + kScenario + kSimAppSets +
                                " --set control=clipped_optimal_bang_bang --sessions 1 > " + (d / "out").string() +
                                " 2> " + (d / "err").string())
                                   .c_str())),
              2);
    EXPECT_NE(Slurp(d / "err").find("give --command A"), std::string::npos) << Slurp(d / "err");
    EXPECT_EQ(Slurp(d / "out").find("listening"), std::string::npos);
  }
  {  // --dt belongs to --simapp.
    auto d = Dir("simapp_dt_listen");
    EXPECT_EQ(Exit(std::system((kRths + " lab --listen 127.0.0.1:0 " + kScenario + lin + " --dt 0.01 > " +
                                (d / "out").string() + " 2> " + (d / "err").string())
                                   .c_str())),
              2);
    EXPECT_NE(Slurp(d / "err").find("--dt applies to --simapp only"), std::string::npos) << Slurp(d / "err");
  }
}

TEST(Modes, BadModeInputIsRejectedWithAClearError) {
  auto d = Dir("bad");
  EXPECT_EQ(RunCli("run " + kScenario + kSets + " --mode warp", d), 2);
  EXPECT_NE(Slurp(d / "stderr").find("warp"), std::string::npos);
  EXPECT_EQ(RunCli("run " + kScenario + kSets + " --mode lab", d), 2);
  EXPECT_NE(Slurp(d / "stderr").find("--lab HOST:PORT"), std::string::npos) << Slurp(d / "stderr");
  // No rig there: the handshake times out with a message naming the address.
  EXPECT_NE(RunCli("run " + kScenario + kSets + " --mode lab --lab 127.0.0.1:9", d), 0);
  EXPECT_NE(Slurp(d / "stderr").find("127.0.0.1:9"), std::string::npos) << Slurp(d / "stderr");
  // A non-loopback rig address needs --allow-remote.
  EXPECT_NE(RunCli("run " + kScenario + kSets + " --mode lab --lab 192.0.2.1:5000", d), 0);
  EXPECT_NE(Slurp(d / "stderr").find("allow-remote"), std::string::npos) << Slurp(d / "stderr");
  // --link-busy-poll is a part of the period, in [0, 1], on both commands.
  for (const char* bad : {"1.5", "-0.2", "nan"}) {
    EXPECT_EQ(RunCli("run " + kScenario + kSets + " --mode lab --lab 127.0.0.1:9 --link-busy-poll " + bad, d), 2) << bad;
    EXPECT_NE(Slurp(d / "stderr").find(std::string("--link-busy-poll = ") + bad), std::string::npos) << Slurp(d / "stderr");
    const std::string lab = kRths + " lab --listen 127.0.0.1:0 " + kScenario + kSets + " --sessions 1 --link-busy-poll " +
                            bad + " > " + (d / "lab.out").string() + " 2> " + (d / "lab.err").string();
    EXPECT_EQ(Exit(std::system(lab.c_str())), 2) << bad;
    EXPECT_NE(Slurp(d / "lab.err").find(std::string("--link-busy-poll = ") + bad), std::string::npos) << Slurp(d / "lab.err");
  }
}

}  // namespace
