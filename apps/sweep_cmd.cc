#include "sweep_cmd.h"

#include "cli_util.h"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <thread>
#include <type_traits>
#include <vector>

#include "rths/core/error.h"
#include "rths/scenario/sweep.h"

#ifdef RTHS_HAVE_MPI
#include <dlfcn.h>
#endif

namespace rths::apps {

namespace {

// An `mpirun`/`srun` launch: the launcher's environment names the world size.
int LaunchedRanks() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* e = std::getenv(v)) return std::max(1, std::atoi(e));
  return 1;
}

#ifdef RTHS_HAVE_MPI
// The MPI calls, from librths_mpi.so beside this executable (apps/mpi_plugin.cc), loaded only
// here: a process that does not run an MPI sweep never maps OpenMPI.
struct MpiApi {
  int (*init)(int*, int*) = nullptr;
  int (*gather_int)(int, int*) = nullptr;
  int (*gatherv_chars)(const char*, int, char*, const int*, const int*) = nullptr;
  int (*abort)(int) = nullptr;
  int (*finalize)() = nullptr;
};

MpiApi LoadMpi() {
  const std::string module = rths::apps::BesideExecutable("librths_mpi.so");
  // RTLD_GLOBAL: OpenMPI's own components (dlopened by libmpi) resolve MPI symbols globally.
  void* h = dlopen(module.c_str(), RTLD_NOW | RTLD_GLOBAL);
  if (!h) throw std::runtime_error(fmt::format("rths sweep under an MPI launcher: cannot load {}: {}", module, dlerror()));
  MpiApi api;
  auto sym = [&](auto& fn, const char* name) {
    fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(dlsym(h, name));
    if (!fn) throw std::runtime_error(fmt::format("{}: no symbol {}", module, name));
  };
  sym(api.init, "rths_mpi_init");
  sym(api.gather_int, "rths_mpi_gather_int");
  sym(api.gatherv_chars, "rths_mpi_gatherv_chars");
  sym(api.abort, "rths_mpi_abort");
  sym(api.finalize, "rths_mpi_finalize");
  return api;
}

struct MpiSession {
  MpiSession() : api(LoadMpi()) {
    if (api.init(&rank, &size) != 0) throw std::runtime_error("rths sweep: MPI_Init_thread failed");
  }
  ~MpiSession() { api.finalize(); }
  MpiApi api;
  int rank = 0, size = 1;
};

// Every rank's points on rank 0 (the others get their own back).
std::vector<scenario::SweepResult> Gather(const scenario::SweepResult& mine, const MpiSession& mpi) {
  const std::string text = scenario::SweepPointsToJson(mine).dump();
  int len = static_cast<int>(text.size());
  std::vector<int> lens(mpi.size), offsets(mpi.size);
  mpi.api.gather_int(len, lens.data());
  std::string all;
  if (mpi.rank == 0) {
    std::size_t total = 0;
    for (int r = 0; r < mpi.size; ++r) {
      offsets[r] = static_cast<int>(total);
      total += lens[r];
    }
    all.resize(total);
  }
  mpi.api.gatherv_chars(text.data(), len, all.data(), lens.data(), offsets.data());
  std::vector<scenario::SweepResult> parts;
  if (mpi.rank != 0) return parts;
  for (int r = 0; r < mpi.size; ++r) {
    scenario::SweepResult p;
    scenario::SweepPointsFromJson(nlohmann::json::parse(all.substr(offsets[r], lens[r])), p);
    parts.push_back(std::move(p));
  }
  return parts;
}
#endif

}  // namespace

int CmdSweep(const std::string& path, std::string out, int threads, bool quiet, bool plots,
             const std::atomic<const char*>* stop_flag) {
  int rank = 0, ranks = 1;
#ifdef RTHS_HAVE_MPI
  std::unique_ptr<MpiSession> mpi;
  if (LaunchedRanks() > 1) {
    mpi = std::make_unique<MpiSession>();
    rank = mpi->rank;
    ranks = mpi->size;
  }
#else
  if (LaunchedRanks() > 1)
    throw ConfigError(fmt::format("rths sweep was started by an MPI launcher with {} processes, but this rths is built "
                                  "without MPI (configure with libopenmpi-dev installed and -DRTHS_MPI=ON)",
                                  LaunchedRanks()));
#endif
  const scenario::SweepSpec spec = scenario::ReadSweep(path);
  const std::string stem = std::filesystem::path(path).stem().string();
  if (out.empty()) out = !spec.out.empty() ? spec.out : fmt::format("runs/{}-{}", stem, Timestamp());
  scenario::SweepOptions o;
  o.threads = threads;
  o.rank = rank;
  o.ranks = ranks;
  if (ranks > 1 && threads == 0) {
    // The cores of a node shared among its ranks.
    const char* local = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE");
    const int per_node = local ? std::max(1, std::atoi(local)) : ranks;
    o.threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / per_node);
  }
  o.stop_flag = stop_flag;
  if (rank == 0) o.progress = MakeProgress(quiet, ranks > 1 ? fmt::format("{} (rank 0 of {})", stem, ranks) : stem);
  scenario::SweepResult r;
#ifdef RTHS_HAVE_MPI
  if (mpi) {
    try {
      r = scenario::RunSweep(spec, o);
    } catch (const std::exception& e) {
      // The other ranks wait in the gather: end the job.
      std::cerr << "rths: error: " << e.what() << "\n";
      mpi->api.abort(dynamic_cast<const ConfigError*>(&e) ? 2 : 1);
    }
    auto parts = Gather(r, *mpi);
    if (rank != 0) return 0;
    r = scenario::MergeSweepResults(spec, std::move(parts));
  } else {
    r = scenario::RunSweep(spec, o);
  }
#else
  r = scenario::RunSweep(spec, o);
#endif
  if (spec.generic) {
    const nlohmann::json j = scenario::WriteSweep(out, spec, r);
    const auto& c = j["counts"];
    std::cout << fmt::format("{}: {} points, {} rows, {} completed; {:.2f} s wall on {} threads{}{}\n", stem,
                             c["points"].get<int>(), c["rows"].get<int>(), c["completed"].get<int>(), r.wall_s,
                             r.threads, ranks > 1 ? fmt::format(" over {} ranks", ranks) : "",
                             r.stopped ? " (stopped)" : "");
    for (const auto& m : j["outputs_missing"])
      std::cerr << fmt::format("rths: warning: output '{}' is in no point's summary.json (empty column)\n",
                               m.get<std::string>());
    std::cout << "written: " << out << "/ (sweep.csv, sweep.json)\n";
    return r.stopped ? 3 : 0;
  }
  const nlohmann::json j = scenario::WriteSweep(out, spec, r);
  const auto& c = j["counts"];
  std::cout << fmt::format("{}: {} grid points, {} feasible, {} computed, {} converged; {:.2f} s wall on {} threads{}\n",
                           stem, c["grid"].get<int>(), c["feasible"].get<int>(), c["computed"].get<int>(),
                           c["converged"].get<int>(), r.wall_s, r.threads, r.stopped ? " (stopped)" : "");
  std::cout << fmt::format("reference: J_XY {:.1f} N, peak damper force {:.2f} kN\n", r.reference.jxy,
                           r.reference.peak_force / 1e3);
  for (const char* n : {"O", "S", "N", "R"}) {
    const auto& p = j["points"][n];
    if (p.is_null()) {
      std::cout << fmt::format("  {}: none\n", n);
      continue;
    }
    std::string v;
    for (const auto& [k, x] : p["values"].items()) v += fmt::format(" {}={:.3f}", k, x.get<double>());
    std::cout << fmt::format("  {}:{}  J_XY {:.3f}  F_peak {:.3f}  |M_Z| {:.3f}\n", n, v, p["J_XY"].get<double>(),
                             p["F_peak"].get<double>(), p["hub_5rev"]["M_Z"].get<double>());
  }
  std::cout << "written: " << out << "/ (sweep.csv, sweep.json, points.h5)\n";
  if (plots && !r.stopped) {
    std::string cmd = fmt::format("PYTHONPATH='{}'${{PYTHONPATH:+:$PYTHONPATH}} '{}' -m rths.sweep_plot '{}'",
                                  RTHS_PYTHON_DIR, RTHS_PYTHON, out);
    int rc = std::system(cmd.c_str());
    if (rc != 0) std::cerr << "rths: warning: plotting failed; sweep.csv and sweep.json are written\n";
  }
  return r.stopped ? 3 : 0;
}

}  // namespace rths::apps
