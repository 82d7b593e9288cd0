// rths bench: framework overhead against a plain hand-written C loop (peer_c_loop.h).
//
// Target (issue): one whole passive-on El Centro run (parse, compute, write) with rths should
// take at most about 1.5x the plain C loop of the same model and step count.
//
// At start-up (and alone with --check) the program runs both once and prints the peaks of
// summary.json next to the peer's, and the largest difference over the whole time history of
// every channel, so that the timing compares two programs that compute the same thing.
//
// --once=<run> runs one of the runs below once and exits (to time whole processes).
//
// Benchmarks (real time, one whole run per iteration):
//   BM_Peer/<out>       the peer end to end: fscanf the record, spline + resample, loop, peaks,
//                       write (<out> = none | binary | csv).
//   BM_Rths/<variant>   LoadScenario + RunScenario end to end:
//                         no_files      out_dir = "" (parse and compute only)
//                         summary_only  out_dir, write_signals = false (summary.json)
//                         h5            out_dir, the default: summary.json + signals.h5 (deflate)
//                         csv           out_dir, write_signals = false, csv = true
//   BM_Ratio/<variant>  the two interleaved in one benchmark (alternating order), counters
//                       peer_ms, rths_ms and ratio = rths / peer:
//                         h5 vs peer binary, csv vs peer csv, summary_only vs peer none,
//                         no_files vs peer none.
//   BM_RthsPhases       rths's run split into its phases with the public API (the steps
//                       RunScenario takes), counters in ms: load (toml), record (read the
//                       record), resample, build (BuildTest total, includes record+resample),
//                       construct (HybridTest), run, peaks, h5, csv, json.
//   BM_PeerPhases       the peer's phases (ms): parse, resample, setup, loop, peaks, write
//                       (binary).
//   BM_WholeJob         the whole job as a user runs it, interleaved (alternating order): the
//                       `rths run` process (scenario, passive_on, sim, the same record; writes
//                       summary.json and signals.h5) against the peer_c_run process (reads the
//                       record, integrates, prints the peaks). Counters: rths_ms, peer_ms and
//                       ratio (wall, process start to exit; means), rths_median_ms,
//                       peer_median_ms and median_ratio (the same from the medians),
//                       rths_cpu_ms, peer_cpu_ms and cpu_ratio (user + system CPU of the
//                       child). Target: ratio <= 1.5.
//   BM_Hdf5Layout/<l>   what signals.h5 costs by dataset layout, writing the same recording
//                       (23 channels x 55031 float64) with the HDF5 C API the way
//                       runtime::WriteSignalsHdf5 does, in each layout: deflate4_chunk16k
//                       (rths's layout before it went contiguous), deflate1_chunk16k,
//                       shuffle_deflate1_chunk16k, contiguous (no filter; rths's now).
//                       Counters: file_MB.
#include <benchmark/benchmark.h>
#include <hdf5.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bench_support.h"
#include "peer_c_loop.h"
#include "rths/excitation/ground_acceleration.h"
#include "rths/excitation/record_reader.h"
#include "rths/hybrid/hybrid_test.h"
#include "rths/runtime/signal_files.h"
#include "rths/scenario/build.h"
#include "rths/scenario/run.h"
#include "rths/scenario/scenario.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using rths::bench::Inputs;
using rths::bench::PeerOutput;
using rths::bench::PeerResult;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Where the runs write (removed at exit) and the record both sides read.
struct Setup {
  std::string tmp;
  std::string record;                  // the two-column file the peer reads
  std::vector<std::string> overrides;  // rths: passive_on, sim, and the same record
};

Setup& TheSetup() {
  static Setup s;
  return s;
}

void PrepareSetup() {
  Setup& st = TheSetup();
  char tmpl[] = "/tmp/rths_peer_bench_XXXXXX";
  if (!mkdtemp(tmpl)) {
    std::perror("mkdtemp");
    std::exit(1);
  }
  st.tmp = tmpl;
  st.overrides = rths::bench::WithOverrides({"control=passive_on", "setup=sim"});
  if (!Inputs().record.empty()) {
    st.record = Inputs().record;
    return;
  }
  // RTHS_BENCH_EXCITATION=synthetic: the scenario's synthetic motion, sampled at the loop rate,
  // written as a two-column file in g that both the peer and rths (excitation.source=record) read.
  auto s = rths::scenario::LoadScenario(Inputs().scenario, st.overrides);
  auto b = rths::scenario::BuildTest(s);
  st.record = st.tmp + "/synthetic_motion.txt";
  FILE* f = std::fopen(st.record.c_str(), "w");
  std::fprintf(f, "# synthetic motion of %s (RTHS_BENCH_EXCITATION=synthetic): t [s], a [g]\n",
               Inputs().scenario.c_str());
  for (std::size_t k = 0; k < b.building->ground_accel().size(); ++k)
    std::fprintf(f, "%.17g %.17g\n", b.parts.time.TimeOf(static_cast<rths::Tick>(k)),
                 b.building->ground_accel()[k] / 9.80665);
  std::fclose(f);
  st.overrides = rths::bench::WithOverrides(
      {"control=passive_on", "setup=sim", "excitation.source=record",
       "excitation.record=\"" + st.record + "\"", "excitation.format=two_column"});
  std::fprintf(stderr, "bench: peer and rths both read the synthetic motion from %s\n", st.record.c_str());
}

int RunPeer(PeerOutput out, PeerResult* r) {
  const std::string path = TheSetup().tmp + (out == PeerOutput::kCsv ? "/peer.csv" : "/peer.bin");
  int rc = rths::bench::PeerRun(TheSetup().record.c_str(), Inputs().damper_params.c_str(), 1024.0, out,
                                path.c_str(), r);
  if (rc != 0) std::fprintf(stderr, "peer: %s\n", r->error);
  return rc;
}

enum class RthsVariant { kNoFiles, kSummaryOnly, kH5, kCsv };

nlohmann::json RunRths(RthsVariant v) {
  const auto s = rths::scenario::LoadScenario(Inputs().scenario, TheSetup().overrides);
  rths::scenario::RunOptions o;
  if (v != RthsVariant::kNoFiles) o.out_dir = TheSetup().tmp + "/rths";
  o.write_signals = v == RthsVariant::kH5;
  o.csv = v == RthsVariant::kCsv;
  return rths::scenario::RunScenario(s, o).summary;
}

// --- the agreement check -----------------------------------------------------------------------

double RelDiff(double a, double b) {
  const double s = std::max(std::abs(a), std::abs(b));
  return s > 0 ? std::abs(a - b) / s : 0.0;
}

int Check() {
  PeerResult peer;
  if (RunPeer(PeerOutput::kNone, &peer) != 0) return 1;
  const nlohmann::json sum = RunRths(RthsVariant::kNoFiles);
  const auto& p = sum["peaks"];
  std::printf("check: passive_on, setup=sim, %s\n", TheSetup().record.c_str());
  std::printf("check: steps rths %lld, peer %ld; rths stop: %s\n", sum["steps"].get<long long>(), peer.steps,
              sum["stop"]["reason"].get<std::string>().c_str());
  std::printf("check: %-24s %22s %22s %10s\n", "peak", "rths (summary.json)", "peer C loop", "rel diff");
  double worst = 0.0;
  auto row = [&](const char* name, double r, double q) {
    const double d = RelDiff(r, q);
    worst = std::max(worst, d);
    std::printf("check: %-24s %22.15g %22.15g %10.2e\n", name, r, q, d);
  };
  const char* floors[3] = {"1", "2", "3"};
  for (int i = 0; i < 3; ++i) row((std::string("drift") + floors[i] + " [mm]").c_str(), p["drift_mm"][i].get<double>(), peer.peaks.drift_mm[i]);
  for (int i = 0; i < 3; ++i) row((std::string("abs accel") + floors[i] + " [g]").c_str(), p["abs_accel_g"][i].get<double>(), peer.peaks.abs_accel_g[i]);
  for (int i = 0; i < 3; ++i) row((std::string("floor disp") + floors[i] + " [mm]").c_str(), p["floor_disp_mm"][i].get<double>(), peer.peaks.floor_disp_mm[i]);
  row("damper force [kN]", p["damper_force_kN"].get<double>(), peer.peaks.damper_force_kN);
  row("damper stroke [mm]", p["damper_stroke_mm"].get<double>(), peer.peaks.damper_stroke_mm);
  row("damper velocity [mm/s]", p["damper_velocity_mm_s"].get<double>(), peer.peaks.damper_velocity_mm_s);
  row("coil current [A]", p["current_A"].get<double>(), peer.peaks.current_A);

  // Whole time histories: max_k |rths - peer| / max_k |rths| per channel.
  const auto s = rths::scenario::LoadScenario(Inputs().scenario, TheSetup().overrides);
  auto built = rths::scenario::BuildTest(s);
  rths::hybrid::HybridTest test(std::move(built.parts));
  test.Run();
  const rths::Recording& rec = test.recording();
  double worst_history = 0.0;
  std::string worst_channel;
  bool sizes_ok = rec.size() == peer.samples;
  for (int j = 0; j < rths::bench::kPeerChannels && sizes_ok; ++j) {
    const int c = rec.Find(rths::bench::kPeerChannelNames[j]);
    if (c < 0) {
      std::printf("check: rths has no channel %s\n", rths::bench::kPeerChannelNames[j]);
      sizes_ok = false;
      break;
    }
    auto d = rec.data(c);
    const double* q = peer.data + static_cast<std::size_t>(j) * peer.samples;
    double scale = 0.0, diff = 0.0;
    for (std::size_t k = 0; k < d.size(); ++k) {
      if (std::isnan(d[k]) && std::isnan(q[k])) continue;
      scale = std::max(scale, std::abs(d[k]));
      diff = std::max(diff, std::isnan(d[k]) != std::isnan(q[k]) ? INFINITY : std::abs(d[k] - q[k]));
    }
    const double rel = scale > 0 ? diff / scale : diff;
    if (rel > worst_history) {
      worst_history = rel;
      worst_channel = rths::bench::kPeerChannelNames[j];
    }
  }
  rths::bench::PeerFree(&peer);
  if (!sizes_ok) {
    std::printf("check: FAILED: the recordings differ in size or channels (rths %zu samples, peer %zu)\n",
                rec.size(), peer.samples);
    return 1;
  }
  std::printf("check: largest peak difference %.2e (relative); largest time-history difference %.2e of the "
              "channel's peak (%s), over all %d channels and %zu samples\n",
              worst, worst_history, worst_channel.c_str(), rths::bench::kPeerChannels, rec.size());
  const bool ok = worst <= 1e-9 && worst_history <= 1e-9;
  std::printf("check: %s (tolerance 1e-9 relative)\n", ok ? "AGREE" : "DISAGREE");
  return ok ? 0 : 2;
}

// --- benchmarks --------------------------------------------------------------------------------

void BM_Peer(benchmark::State& state, PeerOutput out) {
  for (auto _ : state) {
    PeerResult r;
    if (RunPeer(out, &r) != 0) {
      state.SkipWithError("peer run failed");
      break;
    }
    benchmark::DoNotOptimize(r.peaks);
    rths::bench::PeerFree(&r);
  }
}

void BM_Rths(benchmark::State& state, RthsVariant v) {
  for (auto _ : state) {
    auto j = RunRths(v);
    benchmark::DoNotOptimize(j);
  }
}

void BM_Ratio(benchmark::State& state, RthsVariant v, PeerOutput out) {
  double peer_s = 0.0, rths_s = 0.0;
  bool peer_first = true;
  for (auto _ : state) {
    for (int half = 0; half < 2; ++half) {
      const bool peer_now = (half == 0) == peer_first;
      const auto t0 = Clock::now();
      if (peer_now) {
        PeerResult r;
        if (RunPeer(out, &r) != 0) {
          state.SkipWithError("peer run failed");
          return;
        }
        benchmark::DoNotOptimize(r.peaks);
        rths::bench::PeerFree(&r);
        peer_s += Seconds(t0, Clock::now());
      } else {
        auto j = RunRths(v);
        benchmark::DoNotOptimize(j);
        rths_s += Seconds(t0, Clock::now());
      }
    }
    peer_first = !peer_first;
  }
  const double it = static_cast<double>(state.iterations());
  state.counters["peer_ms"] = 1e3 * peer_s / it;
  state.counters["rths_ms"] = 1e3 * rths_s / it;
  state.counters["ratio"] = rths_s / peer_s;
}

void BM_RthsPhases(benchmark::State& state) {
  double t_load = 0, t_record = 0, t_resample = 0, t_build = 0, t_construct = 0, t_run = 0, t_peaks = 0,
         t_h5 = 0, t_csv = 0, t_json = 0;
  const std::string dir = TheSetup().tmp + "/phases";
  fs::create_directories(dir);
  for (auto _ : state) {
    auto c0 = Clock::now();
    const auto s = rths::scenario::LoadScenario(Inputs().scenario, TheSetup().overrides);
    auto c1 = Clock::now();
    // What BuildTest does first: read the record and resample it (timed separately here).
    rths::excitation::RecordSpec rs;
    rs.path = TheSetup().record;
    rs.format = rths::excitation::RecordFormat::kTwoColumn;
    auto gm = rths::excitation::ReadGroundMotion(rs);
    auto c2 = Clock::now();
    const rths::TimeBase tb(1024.0);
    auto table = rths::excitation::MakeGroundAccelerationTable(gm, tb, rths::excitation::ResampleMethod::kCubic,
                                                               gm.times.back() - gm.times.front());
    benchmark::DoNotOptimize(table.samples().data());
    auto c3 = Clock::now();
    auto built = rths::scenario::BuildTest(s);
    auto c4 = Clock::now();
    rths::hybrid::HybridTest test(std::move(built.parts));
    auto c5 = Clock::now();
    test.Run();
    auto c6 = Clock::now();
    auto peaks = rths::scenario::Peaks(test.recording(), 3, true);
    auto c7 = Clock::now();
    rths::runtime::WriteSignalsHdf5(dir + "/signals.h5", test.recording(), {s.name, 1024.0, {{"control", "passive_on"}}});
    auto c8 = Clock::now();
    rths::runtime::WriteSignalsCsv(dir + "/signals.csv", test.recording());
    auto c9 = Clock::now();
    nlohmann::json j;
    j["peaks"] = peaks;
    std::ofstream(dir + "/summary.json") << j.dump(2) << "\n";
    auto c10 = Clock::now();
    t_load += Seconds(c0, c1);
    t_record += Seconds(c1, c2);
    t_resample += Seconds(c2, c3);
    t_build += Seconds(c3, c4);
    t_construct += Seconds(c4, c5);
    t_run += Seconds(c5, c6);
    t_peaks += Seconds(c6, c7);
    t_h5 += Seconds(c7, c8);
    t_csv += Seconds(c8, c9);
    t_json += Seconds(c9, c10);
  }
  const double k = 1e3 / static_cast<double>(state.iterations());
  state.counters["load_ms"] = t_load * k;
  state.counters["record_ms"] = t_record * k;
  state.counters["resample_ms"] = t_resample * k;
  state.counters["build_ms"] = t_build * k;
  state.counters["construct_ms"] = t_construct * k;
  state.counters["run_ms"] = t_run * k;
  state.counters["peaks_ms"] = t_peaks * k;
  state.counters["h5_ms"] = t_h5 * k;
  state.counters["csv_ms"] = t_csv * k;
  state.counters["json_ms"] = t_json * k;
}

void BM_PeerPhases(benchmark::State& state) {
  double t[6] = {0, 0, 0, 0, 0, 0};
  for (auto _ : state) {
    PeerResult r;
    if (RunPeer(PeerOutput::kBinary, &r) != 0) {
      state.SkipWithError("peer run failed");
      return;
    }
    t[0] += r.parse_s;
    t[1] += r.resample_s;
    t[2] += r.setup_s;
    t[3] += r.loop_s;
    t[4] += r.peaks_s;
    t[5] += r.write_s;
    rths::bench::PeerFree(&r);
  }
  const double k = 1e3 / static_cast<double>(state.iterations());
  const char* names[6] = {"parse_ms", "resample_ms", "setup_ms", "loop_ms", "peaks_ms", "write_ms"};
  for (int i = 0; i < 6; ++i) state.counters[names[i]] = t[i] * k;
}

// Runs argv[0] with argv (stdout and stderr to /dev/null); returns false unless it exits 0.
// *wall_s: start to exit; *cpu_s: the child's user + system CPU.
bool RunProcess(const std::vector<std::string>& argv, double* wall_s, double* cpu_s) {
  std::vector<char*> a;
  for (const std::string& s : argv) a.push_back(const_cast<char*>(s.c_str()));
  a.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  const auto t0 = Clock::now();
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, a[0], &fa, nullptr, a.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return false;
  int status = 0;
  rusage ru{};
  if (wait4(pid, &status, 0, &ru) != pid) return false;
  *wall_s = Seconds(t0, Clock::now());
  auto sec = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  *cpu_s = sec(ru.ru_utime) + sec(ru.ru_stime);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

void BM_WholeJob(benchmark::State& state) {
  std::vector<std::string> rths{RTHS_EXE, "run", Inputs().scenario};
  for (const std::string& o : TheSetup().overrides) {
    rths.push_back("--set");
    rths.push_back(o);
  }
  for (const char* a : {"--quiet", "--out"}) rths.push_back(a);
  rths.push_back(TheSetup().tmp + "/whole_job");
  const std::vector<std::string> peer{RTHS_PEER_EXE, TheSetup().record, Inputs().damper_params};
  double wall[2] = {0, 0}, cpu[2] = {0, 0};  // [0] rths, [1] peer
  std::vector<double> walls[2];
  bool peer_first = true;
  for (auto _ : state) {
    for (int half = 0; half < 2; ++half) {
      const int which = (half == 0) == peer_first ? 1 : 0;
      double w = 0, c = 0;
      if (!RunProcess(which ? peer : rths, &w, &c)) {
        state.SkipWithError(which ? "peer_c_run failed" : "rths run failed");
        return;
      }
      wall[which] += w;
      cpu[which] += c;
      walls[which].push_back(w);
    }
    peer_first = !peer_first;
  }
  const double k = 1e3 / static_cast<double>(state.iterations());
  state.counters["rths_ms"] = wall[0] * k;
  state.counters["peer_ms"] = wall[1] * k;
  state.counters["ratio"] = wall[0] / wall[1];
  // The medians too: on a shared VM a few slow processes (another tenant, writeback) move the
  // means; the medians are the typical run.
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  };
  state.counters["rths_median_ms"] = 1e3 * median(walls[0]);
  state.counters["peer_median_ms"] = 1e3 * median(walls[1]);
  state.counters["median_ratio"] = median(walls[0]) / median(walls[1]);
  state.counters["rths_cpu_ms"] = cpu[0] * k;
  state.counters["peer_cpu_ms"] = cpu[1] * k;
  state.counters["cpu_ratio"] = cpu[0] / cpu[1];
}

enum class H5Layout { kDeflate4, kDeflate1, kShuffleDeflate1, kContiguous };

// One file like runtime::WriteSignalsHdf5 (group /signals, one 1-D float64 dataset per channel
// with unit and description attributes) with the given dataset layout. Returns false on error.
bool WriteH5(const std::string& path, const rths::Recording& rec, H5Layout layout) {
  auto attr = [](hid_t obj, const char* name, const std::string& value) {
    hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, value.empty() ? 1 : value.size());
    H5Tset_strpad(type, H5T_STR_NULLTERM);
    hid_t space = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    herr_t st = H5Awrite(a, type, value.c_str());
    H5Aclose(a);
    H5Sclose(space);
    H5Tclose(type);
    return st >= 0;
  };
  hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0) return false;
  bool ok = attr(file, "scenario", "building_mr_benchmark");
  hid_t group = H5Gcreate2(file, "signals", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t n = rec.size();
  for (std::size_t c = 0; c < rec.channel_count() && ok; ++c) {
    const int ch = static_cast<int>(c);
    hid_t space = H5Screate_simple(1, &n, nullptr);
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    if (layout != H5Layout::kContiguous) {
      hsize_t chunk = std::min<hsize_t>(n, 16384);
      H5Pset_chunk(dcpl, 1, &chunk);
      if (layout == H5Layout::kShuffleDeflate1) H5Pset_shuffle(dcpl);
      H5Pset_deflate(dcpl, layout == H5Layout::kDeflate4 ? 4 : 1);
    }
    hid_t ds = H5Dcreate2(group, rec.name(ch).c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    ok = ds >= 0 && H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, rec.data(ch).data()) >= 0;
    if (ds >= 0) {
      ok = attr(ds, "unit", rec.unit(ch)) && attr(ds, "description", rec.description(ch)) && ok;
      H5Dclose(ds);
    }
    H5Pclose(dcpl);
    H5Sclose(space);
  }
  H5Gclose(group);
  return H5Fclose(file) >= 0 && ok;
}

void BM_Hdf5Layout(benchmark::State& state, H5Layout layout) {
  const auto s = rths::scenario::LoadScenario(Inputs().scenario, TheSetup().overrides);
  auto built = rths::scenario::BuildTest(s);
  rths::hybrid::HybridTest test(std::move(built.parts));
  test.Run();
  const std::string path = TheSetup().tmp + "/layout.h5";
  for (auto _ : state) {
    if (!WriteH5(path, test.recording(), layout)) {
      state.SkipWithError("HDF5 write failed");
      return;
    }
  }
  std::error_code ec;
  state.counters["file_MB"] = static_cast<double>(fs::file_size(path, ec)) / 1e6;
  state.counters["raw_MB"] = static_cast<double>(test.recording().size() * test.recording().channel_count() * 8) / 1e6;
}

void Register() {
  using benchmark::RegisterBenchmark;
  const std::pair<const char*, PeerOutput> peers[] = {
      {"none", PeerOutput::kNone}, {"binary", PeerOutput::kBinary}, {"csv", PeerOutput::kCsv}};
  for (const auto& [name, out] : peers)
    RegisterBenchmark((std::string("BM_Peer/") + name).c_str(), BM_Peer, out)->UseRealTime()->Unit(benchmark::kMillisecond);
  const std::pair<const char*, RthsVariant> rths[] = {{"no_files", RthsVariant::kNoFiles},
                                                      {"summary_only", RthsVariant::kSummaryOnly},
                                                      {"h5", RthsVariant::kH5},
                                                      {"csv", RthsVariant::kCsv}};
  for (const auto& [name, v] : rths)
    RegisterBenchmark((std::string("BM_Rths/") + name).c_str(), BM_Rths, v)->UseRealTime()->Unit(benchmark::kMillisecond);
  struct Pair {
    const char* name;
    RthsVariant v;
    PeerOutput out;
  };
  const Pair pairs[] = {{"h5_vs_peer_binary", RthsVariant::kH5, PeerOutput::kBinary},
                        {"csv_vs_peer_csv", RthsVariant::kCsv, PeerOutput::kCsv},
                        {"summary_only_vs_peer_none", RthsVariant::kSummaryOnly, PeerOutput::kNone},
                        {"no_files_vs_peer_none", RthsVariant::kNoFiles, PeerOutput::kNone}};
  for (const Pair& p : pairs)
    RegisterBenchmark((std::string("BM_Ratio/") + p.name).c_str(), BM_Ratio, p.v, p.out)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
  RegisterBenchmark("BM_RthsPhases", BM_RthsPhases)->UseRealTime()->Unit(benchmark::kMillisecond);
  RegisterBenchmark("BM_PeerPhases", BM_PeerPhases)->UseRealTime()->Unit(benchmark::kMillisecond);
  RegisterBenchmark("BM_WholeJob", BM_WholeJob)->UseRealTime()->MinTime(2.0)->Unit(benchmark::kMillisecond);
  const std::pair<const char*, H5Layout> layouts[] = {{"deflate4_chunk16k", H5Layout::kDeflate4},
                                                      {"deflate1_chunk16k", H5Layout::kDeflate1},
                                                      {"shuffle_deflate1_chunk16k", H5Layout::kShuffleDeflate1},
                                                      {"contiguous", H5Layout::kContiguous}};
  for (const auto& [name, l] : layouts)
    RegisterBenchmark((std::string("BM_Hdf5Layout/") + name).c_str(), BM_Hdf5Layout, l)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
}

}  // namespace

// --once=<which>: one run in a fresh process and exit (for timing whole processes from the
// shell, page faults of the fresh recording memory included): peer_none, peer_binary, peer_csv,
// rths_no_files, rths_summary_only, rths_h5, rths_csv.
int Once(const std::string& which) {
  const std::pair<const char*, PeerOutput> peers[] = {
      {"peer_none", PeerOutput::kNone}, {"peer_binary", PeerOutput::kBinary}, {"peer_csv", PeerOutput::kCsv}};
  for (const auto& [name, out] : peers) {
    if (which == name) {
      PeerResult r;
      const int rc = RunPeer(out, &r);
      rths::bench::PeerFree(&r);
      return rc;
    }
  }
  const std::pair<const char*, RthsVariant> rths[] = {{"rths_no_files", RthsVariant::kNoFiles},
                                                      {"rths_summary_only", RthsVariant::kSummaryOnly},
                                                      {"rths_h5", RthsVariant::kH5},
                                                      {"rths_csv", RthsVariant::kCsv}};
  for (const auto& [name, v] : rths) {
    if (which == name) {
      auto j = RunRths(v);
      return j["stop"]["reason"] == "completed" ? 0 : 3;
    }
  }
  std::fprintf(stderr, "--once=%s: unknown run\n", which.c_str());
  return 1;
}

int main(int argc, char** argv) {
  bool check_only = false;
  std::string once;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--check") == 0) {
      check_only = true;
    } else if (std::strncmp(argv[i], "--once=", 7) == 0) {
      once = argv[i] + 7;
    } else {
      args.push_back(argv[i]);
    }
  }
  if (!once.empty()) {
    PrepareSetup();
    const int rc = Once(once);
    std::error_code ec;
    fs::remove_all(TheSetup().tmp, ec);
    return rc;
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  PrepareSetup();
  int rc = Check();
  if (!check_only) {
    Register();
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
  }
  std::error_code ec;
  fs::remove_all(TheSetup().tmp, ec);
  return check_only ? rc : 0;
}
