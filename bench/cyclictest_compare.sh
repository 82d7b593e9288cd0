#!/usr/bin/env bash
# cyclictest_compare.sh [BUILD_DIR]: the rths real-time executive's wake-up latency beside
# cyclictest's (Debian package rt-tests) at the same intervals (1000, 250, 100 µs = 1, 4, 10 kHz),
# priority and duration, on this machine.
#
#   RTHS_RT_BENCH_SECONDS  seconds per rate and per program (default 10)
#   RTHS_RT_PRIORITY       SCHED_FIFO priority of both (default 80)
#   RTHS_RT_CPU            pin both to this CPU (default: not pinned)
#   RTHS_RT_ROUNDS         interleaved rounds (default 1): each round runs, at each rate, rths then
#                          cyclictest for RTHS_RT_BENCH_SECONDS each, so both see the same machine
#                          state; with more than one round the table gives each round's p99 pair
#                          and the median of the per-round p99 ratios
#
# Both lock memory (mlockall), sleep with clock_nanosleep(TIMER_ABSTIME) on CLOCK_MONOTONIC and
# hold /dev/cpu_dma_latency at 0. Wake-up latency = actual wake − deadline in both programs.
# Percentiles are nearest-rank; cyclictest's come from its 1 µs histogram (-h). Results are
# also written under runs/bench/ (realtime_latency.json, cyclictest_<interval>us.hist).
set -euo pipefail
build=${1:-build}
cd "$(dirname "$0")/.."
seconds=${RTHS_RT_BENCH_SECONDS:-10}
prio=${RTHS_RT_PRIORITY:-80}
cpu=${RTHS_RT_CPU:-}
export RTHS_RT_BENCH_SECONDS=$seconds RTHS_RT_PRIORITY=$prio
[ -n "$cpu" ] && export RTHS_RT_CPU=$cpu

if ! command -v cyclictest > /dev/null; then
  echo "cyclictest_compare: cyclictest not found: install the Debian package rt-tests" >&2
  echo "  (apt-get install rt-tests)" >&2
  exit 2
fi
mkdir -p runs/bench
cmake --build "$build" -j2 --target realtime_latency_bench > /dev/null

rounds=${RTHS_RT_ROUNDS:-1}
for round in $(seq 1 "$rounds"); do
  for interval in 1000 250 100; do
    rate=$((1000000 / interval))
    echo "== round ${round}/${rounds}: rths executive then cyclictest, ${seconds} s each at ${rate} Hz, SCHED_FIFO ${prio}${cpu:+, CPU $cpu}"
    "$build/bench/realtime_latency_bench" --benchmark_filter="^BM_RealtimeLatency/${rate}/" \
      --benchmark_out="runs/bench/realtime_latency_${rate}hz_r${round}.json" --benchmark_out_format=json > /dev/null
    cyclictest -q -m -p "$prio" -t1 -i "$interval" -D "$seconds" -h 20000 ${cpu:+-a "$cpu"} \
      > "runs/bench/cyclictest_${interval}us_r${round}.hist"
  done
done

/usr/bin/python3 - "$seconds" "$rounds" <<'PY'
import json, math, statistics, sys
rounds = int(sys.argv[2])

def nearest_rank(hist, total, p):
    rank = max(1, math.ceil(p / 100 * total))
    seen = 0
    for us, n in hist:
        seen += n
        if seen >= rank:
            return us
    return None  # in the overflow bucket

def cyclictest(path):
    hist, total, mx, overflows = [], 0, None, 0
    for line in open(path):
        if line.startswith("#"):
            if "Max Latencies" in line:
                mx = int(line.split(":")[1].split()[0])
            elif "Histogram Overflows" in line:
                overflows = int(line.split(":")[1].split()[0])
            continue
        parts = line.split()
        if len(parts) == 2:
            us, n = int(parts[0]), int(parts[1])
            hist.append((us, n))
            total += n
    total += overflows
    return [nearest_rank(hist, total, p) for p in (50, 99, 99.9)] + [mx], total


def rths_run(rate, r):
    return json.load(open(f"runs/bench/realtime_latency_{rate}hz_r{r}.json"))["benchmarks"][0]


rows, ratios = [], {}
for interval in (1000, 250, 100):
    rate = 1_000_000 // interval
    pairs = []
    for r in range(1, rounds + 1):
        c, _ = cyclictest(f"runs/bench/cyclictest_{interval}us_r{r}.hist")
        pairs.append((rths_run(rate, r)["slept_wake_p99"], c[1]))
    ratios[rate] = pairs
    cyc, total = cyclictest(f"runs/bench/cyclictest_{interval}us_r{rounds}.hist")
    b = rths_run(rate, rounds)
    every = [b["wake_p50"], b["wake_p99"], b["wake_p999"], b["wake_max"]]
    slept = [b["slept_wake_p50"], b["slept_wake_p99"], b["slept_wake_p999"], b["slept_wake_max"]]
    rows.append(dict(rate=rate, interval=interval, steps=int(b["steps"]), slept_n=int(b["slept_steps"]),
                     every=every, slept=slept, total=total, cyc=cyc, overruns=int(b["overruns"]),
                     jp99=b["jitter_p99"], jmax=b["jitter_max"], fifo=int(b["sched_fifo"])))

f = lambda v: "    ovf" if v is None else f"{v:7.1f}"
print()
print("wake-up latency [µs], nearest-rank p50 / p99 / p99.9 / max")
print(f"{'rate':>8} {'':>10} {'samples':>8} {'p50':>7} {'p99':>7} {'p99.9':>7} {'max':>7}")
for r in rows:
    head = f"{r['rate']:5d} Hz"
    print(f"{head:>8} {'rths':>10} {r['steps']:8d} " + " ".join(f(v) for v in r["every"]) +
          "   every step (catch-up lag included)")
    print(f"{'':>8} {'rths':>10} {r['slept_n']:8d} " + " ".join(f(v) for v in r["slept"]) +
          "   steps that slept (OS wake-up latency)")
    print(f"{'':>8} {'cyclictest':>10} {r['total']:8d} " + " ".join(f(v) for v in r["cyc"]) +
          f"   -i {r['interval']}")
    print(f"{'':>8} {'':>10} rths: {r['overruns']} overruns, period jitter p99 {r['jp99']:.1f} max "
          f"{r['jmax']:.1f}" + ("" if r["fifo"] else "  (SCHED_FIFO refused)"))
if rounds > 1:
    print()
    print(f"interleaved rounds (the table above is the last round): p99 of steps that slept, rths / cyclictest [µs]")
    for rate, pairs in ratios.items():
        rs = [a / c for a, c in pairs if c]
        cells = "  ".join(f"{a:.1f}/{c}" for a, c in pairs)
        print(f"{rate:5d} Hz  {cells}   median ratio {statistics.median(rs):.2f}" if rs else f"{rate:5d} Hz  {cells}")
PY
