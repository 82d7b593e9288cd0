#!/usr/bin/env bash
# Scaling of `rths sweep` from 1 to 2 MPI ranks (one thread per rank), against the threaded run
# on 1 and 2 threads: wall time of each, the speed-up, and a byte-for-byte comparison of the
# sweep.csv files. The sweep is the lag-damper tolerance Monte Carlo
# (scenarios/lag_damper_tolerance_sweep.toml) with SAMPLES samples.
#
#   bench/mpi_sweep_scaling.sh [build/apps/rths] [SAMPLES=64]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
rths="${1:-$here/build/apps/rths}"
samples="${2:-64}"
command -v mpirun >/dev/null || { echo "mpirun not found (Debian openmpi-bin)"; exit 1; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl=self,tcp OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_oob_tcp_if_include=lo
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
sed -e "s|^scenario = .*|scenario = \"$here/scenarios/lag_damper_id_3p5hz_450mm_s.toml\"|" \
    -e "s|^samples = .*|samples = $samples|" "$here/scenarios/lag_damper_tolerance_sweep.toml" > "$work/sweep.toml"

time_it() {  # label, command...
  local label="$1"; shift
  local t0 t1
  t0=$(date +%s.%N)
  "$@" > "$work/$label.log" 2>&1
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc -l
}

printf "%-22s %10s %8s  %s\n" "run ($samples points)" "wall [s]" "speed-up" "sweep.csv"
base=""
for spec in "threads1:1:0" "threads2:2:0" "mpi1:1:1" "mpi2:1:2"; do
  IFS=: read -r label threads ranks <<< "$spec"
  if [ "$ranks" = 0 ]; then
    t=$(time_it "$label" "$rths" sweep "$work/sweep.toml" --out "$work/$label" --threads "$threads" --quiet)
  else
    t=$(time_it "$label" mpirun -n "$ranks" --oversubscribe "$rths" sweep "$work/sweep.toml" --out "$work/$label" --threads 1 --quiet)
  fi
  [ -z "$base" ] && base="$t"
  same="reference"
  [ "$label" != threads1 ] && { cmp -s "$work/threads1/sweep.csv" "$work/$label/sweep.csv" && same="identical" || same="DIFFERENT"; }
  printf "%-22s %10.2f %8.2f  %s\n" "$label" "$t" "$(echo "$base / $t" | bc -l)" "$same"
done
echo "cores: $(nproc); load average: $(cut -d' ' -f1-3 /proc/loadavg)"
