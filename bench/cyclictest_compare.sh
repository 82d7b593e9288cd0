#!/usr/bin/env bash
# cyclictest_compare.sh [BUILD_DIR]: the rths real-time executive's wake-up latency beside
# cyclictest's (Debian package rt-tests) at the same intervals (1000, 250, 100 µs = 1, 4, 10 kHz),
# priority and duration, on this machine.
#
#   RTHS_RT_BENCH_SECONDS  seconds per rate and per program (default 10)
#   RTHS_RT_PRIORITY       SCHED_FIFO priority of both (default 80)
#   RTHS_RT_CPU            pin both to this CPU (default: not pinned)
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

echo "== rths executive: ${seconds} s at 1000, 4000, 10000 Hz, SCHED_FIFO ${prio}${cpu:+, CPU $cpu}"
"$build/bench/realtime_latency_bench" --benchmark_filter='^BM_RealtimeLatency/' \
  --benchmark_out=runs/bench/realtime_latency.json --benchmark_out_format=json > /dev/null

for interval in 1000 250 100; do
  echo "== cyclictest: ${seconds} s at ${interval} µs"
  cyclictest -q -m -p "$prio" -t1 -i "$interval" -D "$seconds" -h 20000 ${cpu:+-a "$cpu"} \
    > "runs/bench/cyclictest_${interval}us.hist"
done

/usr/bin/python3 - "$seconds" <<'PY'
import json, math, sys

def nearest_rank(hist, total, p):
    rank = max(1, math.ceil(p / 100 * total))
    seen = 0
    for us, n in hist:
        seen += n
        if seen >= rank:
            return us
    return None  # in the overflow bucket

rths = {}
for b in json.load(open("runs/bench/realtime_latency.json"))["benchmarks"]:
    rate = int(b["name"].split("/")[1])
    rths[rate] = b

rows = []
for interval in (1000, 250, 100):
    rate = 1_000_000 // interval
    hist, total, mx, overflows = [], 0, None, 0
    for line in open(f"runs/bench/cyclictest_{interval}us.hist"):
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
    cyc = [nearest_rank(hist, total, p) for p in (50, 99, 99.9)] + [mx]
    b = rths[rate]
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
PY
