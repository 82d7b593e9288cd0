#!/usr/bin/python3
"""Does the live dashboard slow the step loop? Overruns and timing of one realtime run, three ways.

  1. no dashboard;
  2. --dashboard, nobody connected;
  3. --dashboard with a plain HTTP client making the page's requests (/api/poll every 25 ms, the
     page's default channels) from this script: the server's share of the cost, without a browser;
  4. --dashboard with headless Chromium showing the page for the whole run (25 polls/s).

Each is the building benchmark (synthetic ground motion) in realtime mode at --rate Hz for
--duration s with --overrun-abort 0; the figures are summary.json's `realtime` block.

With --pin, the step thread is pinned to the last CPU (--rt-cpu) and everything else (the rest
of rths: recorder, journal writer, dashboard server; chromedriver and Chromium) to the other CPUs
(taskset), the way a lab would isolate the loop. The configurations are interleaved (one round
of the four, --repeat rounds) so that slow drifts of the machine fall on all of them alike; the
last lines give each configuration's median and range.

usage: bench/dashboard_overhead.py --rths build/apps/rths [--rate 1024] [--duration 20] [--repeat 1]
                                   [--pin]
(docs/dashboard.md gives the numbers measured on the development machine.)
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "apps", "test"))
import dashboard_browser_test as bt  # noqa: E402  (the WebDriver client of the browser test)


def poll_loop(url, stop, counter):
    """The page's requests without the page: /api/info once, then /api/poll every 25 ms."""
    base = url.split("?")[0].rstrip("/")
    info = json.loads(bt.http("GET", base + "/api/info")[1])
    channels = ",".join(info.get("default_channels", [])[:4])
    since = 0
    while not stop.is_set():
        t = time.time()
        try:
            code, body = bt.http("GET", f"{base}/api/poll?since={since}&channels={channels}", timeout=2)
            if code == 200:
                since = json.loads(body)["telemetry"].get("next", since)
                counter[0] += 1
        except Exception:
            pass
        stop.wait(max(0.0, 0.025 - (time.time() - t)))


def run_once(rths, source, rate, duration, dashboard, browser, tmp, pin, poller=False):
    out = tempfile.mkdtemp(dir=tmp)
    others = []
    cmd = [rths, "run", os.path.join(source, "scenarios", "building_mr_benchmark.toml"),
           "--set", "excitation.source=synthetic", "--set", f"duration_s={duration}", "--set", f"rate_hz={rate}",
           "--mode", "realtime", "--overrun-abort", "0", "--quiet", "--out", out]
    if dashboard:
        cmd += ["--dashboard", "127.0.0.1:0"]
    if pin:
        ncpu = os.cpu_count()
        others = ["taskset", "-c", f"0-{ncpu - 2}" if ncpu > 2 else "0"]
        cmd = others + cmd + ["--rt-cpu", str(ncpu - 1)]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wd, drv = None, None
    updates = None
    poll_stop, poll_thread, polls = threading.Event(), None, [0]
    try:
        if dashboard:
            m = re.match(r"dashboard: (\S+) token (\S+)", p.stdout.readline())
            url = m.group(1)
            if poller:
                poll_thread = threading.Thread(target=poll_loop, args=(url, poll_stop, polls), daemon=True)
                t0 = time.time()
                poll_thread.start()
            if browser:
                port = bt.free_port()
                drv = subprocess.Popen(others + ["/usr/bin/chromedriver", f"--port={port}"], stdout=subprocess.DEVNULL,
                                       stderr=subprocess.DEVNULL)
                wd = bt.WebDriver(f"http://127.0.0.1:{port}")
                bt.wait_for("chromedriver", lambda: bt.http("GET", wd.base + "/status")[0] == 200, 10)
                profile = tempfile.mkdtemp(dir=tmp)
                wd.start(profile)
                wd.go(url)
                t0 = time.time()
                u0 = int(wd.text("#updates"))
        p.wait(timeout=duration + 120)
        if poll_thread:
            poll_stop.set()
            poll_thread.join()
            updates = polls[0] / (time.time() - t0)
        if wd:
            try:
                updates = (int(wd.text("#updates")) - u0) / (time.time() - t0)
            except Exception:
                pass
    finally:
        if wd:
            wd.quit()
        if drv:
            drv.terminate()
            drv.wait()
        if p.poll() is None:
            p.kill()
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    rt = s["realtime"]
    return {"overruns": rt["overruns"], "steps": rt["steps"],
            "lat_p99": rt["wakeup_latency_us"]["p99"], "lat_max": rt["wakeup_latency_us"]["max"],
            "cmp_p99": rt["compute_us"]["p99"], "cmp_max": rt["compute_us"]["max"],
            "dropped": s["recording"].get("journal_ring_overflows", 0), "page_updates_per_s": updates,
            "sched_fifo": rt["sched_fifo"]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rths", required=True)
    ap.add_argument("--source", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    ap.add_argument("--rate", type=float, default=1024)
    ap.add_argument("--duration", type=float, default=20)
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--pin", action="store_true",
                    help="step thread on the last CPU, everything else (rths's other threads, the browser) on the rest")
    a = ap.parse_args()
    if a.pin and (os.cpu_count() or 1) < 2:
        sys.exit("--pin needs at least 2 CPUs")
    tmp = tempfile.mkdtemp(prefix="rths-dashboard-bench-")
    print(f"building benchmark, realtime {a.rate:g} Hz, {a.duration:g} s, --overrun-abort 0"
          f"{', step thread pinned to CPU %d, the rest to the others' % (os.cpu_count() - 1) if a.pin else ''}")
    print(f"{'configuration':34s} {'steps':>7s} {'overruns':>8s} {'lat p99':>8s} {'lat max':>8s} "
          f"{'cmp p99':>8s} {'cmp max':>8s} {'dropped':>7s} {'page/s':>6s}")
    configs = (("no dashboard", False, False, False), ("dashboard, no client", True, False, False),
               ("dashboard + HTTP poller (40/s)", True, False, True),
               ("dashboard + headless Chromium", True, True, False))
    if a.pin:  # this script's poller thread keeps off the step thread's CPU too
        os.sched_setaffinity(0, set(range(max(1, os.cpu_count() - 1))))
    results = {c[0]: [] for c in configs}
    for _ in range(a.repeat):
        for name, dash, browser, poller in configs:
            r = run_once(a.rths, a.source, a.rate, a.duration, dash, browser, tmp, a.pin, poller)
            results[name].append(r)
            ups = f"{r['page_updates_per_s']:.1f}" if r["page_updates_per_s"] else "--"
            print(f"{name:34s} {r['steps']:7d} {r['overruns']:8d} {r['lat_p99']:8.1f} {r['lat_max']:8.1f} "
                  f"{r['cmp_p99']:8.1f} {r['cmp_max']:8.1f} {r['dropped']:7d} {ups:>6s}"
                  f"{'' if r['sched_fifo'] else '  (SCHED_OTHER)'}", flush=True)
    if a.repeat > 1:
        print(f"\nmedian [min, max] over {a.repeat} interleaved rounds")
        print(f"{'configuration':34s} {'overruns':>18s} {'lat p99':>22s} {'cmp p99':>18s}")
        for name, *_ in configs:
            rs = results[name]
            cell = lambda k, f: (f"{statistics.median(r[k] for r in rs):{f}} "
                                 f"[{min(r[k] for r in rs):{f}}, {max(r[k] for r in rs):{f}}]")
            print(f"{name:34s} {cell('overruns', 'g'):>18s} {cell('lat_p99', '.1f'):>22s} {cell('cmp_p99', '.1f'):>18s}")

if __name__ == "__main__":
    main()
