// peer_c_run: the plain C-style peer (peer_c_loop.h) as its own small process, the floor that
// BM_WholeJob (peer_c_loop_bench) times a whole `rths run` against:
//
//   peer_c_run RECORD DAMPER_PARAMS     reads the two-column El Centro record (t [s], a [g]),
//                                       the damper parameter file, integrates the seed-002
//                                       3-storey building with the passive-on damper at
//                                       1024 Hz (Chen-Ricles, the rths loop order) and prints
//                                       the peaks; writes nothing.
//
// Linked with --as-needed: it maps libc, libm, libstdc++ and what the damper parameter reader
// needs (toml++), not the libraries of the rths CLI (HDF5, matio, the dashboard's HTTP stack).
#include <cstdio>

#include "peer_c_loop.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s RECORD DAMPER_PARAMS\n", argv[0]);
    return 2;
  }
  rths::bench::PeerResult r;
  if (rths::bench::PeerRun(argv[1], argv[2], 1024.0, rths::bench::PeerOutput::kNone, "", &r) != 0) {
    std::fprintf(stderr, "peer_c_run: %s\n", r.error);
    return 1;
  }
  const rths::bench::PeerPeaks& p = r.peaks;
  std::printf("steps %ld\n", r.steps);
  std::printf("peak drift [mm]          %9.1f %9.1f %9.1f\n", p.drift_mm[0], p.drift_mm[1], p.drift_mm[2]);
  std::printf("peak abs accel [g]       %9.3f %9.3f %9.3f\n", p.abs_accel_g[0], p.abs_accel_g[1], p.abs_accel_g[2]);
  std::printf("peak damper force [kN]   %9.1f\n", p.damper_force_kN);
  // The phases, to set beside the `compute:` line of `rths run` (its step loop).
  std::printf("time [ms]: parse %.2f, resample %.2f, setup %.2f, loop %.2f, peaks %.2f\n", 1e3 * r.parse_s,
              1e3 * r.resample_s, 1e3 * r.setup_s, 1e3 * r.loop_s, 1e3 * r.peaks_s);
  rths::bench::PeerFree(&r);
  return 0;
}
