#include "rths/dashboard/page.h"

namespace rths::dashboard {

// Element ids the end-to-end browser test relies on: samples, last-t, updates, phase, reason,
// failsafe, overruns, latency, token, stop, control-result, and per parameter param-<name>,
// set-<name>.
const char kPage[] = R"RTHSPAGE(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>rths dashboard</title>
<meta name="viewport" content="width=device-width, initial-scale=1">
<style>
body{font-family:system-ui,sans-serif;margin:0;background:#f4f5f7;color:#222}
header{background:#1f3a5f;color:#fff;padding:8px 16px;display:flex;gap:24px;align-items:baseline;flex-wrap:wrap}
header h1{font-size:18px;margin:0}
main{display:grid;grid-template-columns:1fr 320px;gap:12px;padding:12px}
section{background:#fff;border-radius:6px;padding:10px 12px;box-shadow:0 1px 2px #0002}
h2{font-size:14px;margin:0 0 8px 0;color:#1f3a5f}
table{border-collapse:collapse;width:100%;font-size:13px}td{padding:2px 4px}td.v{text-align:right;font-family:monospace}
canvas{width:100%;height:480px;display:block}
.state-running{color:#0a7d27;font-weight:bold}.state-safe_ramp{color:#c77700;font-weight:bold}
.state-stopped{color:#b00020;font-weight:bold}.state-waiting{color:#666}
#channels label{display:inline-block;margin-right:10px;font-size:13px}
input[type=text],input[type=password]{width:140px}
button{margin:2px}#stop{background:#b00020;color:#fff;border:0;padding:6px 14px;border-radius:4px;font-weight:bold}
#control-result{font-size:12px;min-height:1.2em;font-family:monospace}
</style></head><body>
<header><h1>rths</h1><span id="run">waiting for a run…</span>
<span>t = <b id="last-t">0</b> s</span><span>samples <b id="samples">0</b></span>
<span>updates <b id="updates">0</b></span></header>
<main>
<div>
<section><h2>Channels</h2><div id="channels"></div><canvas id="plot" width="1000" height="480"></canvas>
<div style="font-size:12px;color:#666">last <span id="window">10</span> s, each channel autoscaled</div></section>
</div>
<div>
<section><h2>Test</h2><table>
<tr><td>state</td><td class="v"><span id="phase">waiting</span></td></tr>
<tr><td>reason</td><td class="v" id="reason">–</td></tr>
<tr><td>failsafe</td><td class="v" id="failsafe">–</td></tr>
<tr><td>telemetry dropped</td><td class="v" id="dropped">0</td></tr></table></section>
<section><h2>Real time</h2><table>
<tr><td>steps</td><td class="v" id="steps">–</td></tr>
<tr><td>overruns</td><td class="v" id="overruns">–</td></tr>
<tr><td>wake-up latency [µs]</td><td class="v" id="latency">–</td></tr>
<tr><td>max latency [µs]</td><td class="v" id="max-latency">–</td></tr>
<tr><td>compute [µs]</td><td class="v" id="compute">–</td></tr></table></section>
<section><h2>Control</h2>
<div>token <input id="token" type="text" autocomplete="off" placeholder="printed at start"></div>
<div><button id="stop">STOP TEST</button></div>
<div id="params"></div>
<div id="control-result"></div></section>
</div></main>
<script>
"use strict";
const WINDOW_S = 10, PERIOD_MS = 25;
let runId = -1, next = 0, updates = 0, chosen = [], info = null;
const buf = {t: [], data: {}};
const $ = id => document.getElementById(id);
function fmt(v, d) { return (v === null || v === undefined) ? "–" : (typeof v === "number" ? v.toFixed(d) : String(v)); }
async function loadInfo() {
  info = await (await fetch("/api/info", {cache: "no-store"})).json();
  runId = info.run_id; next = 0; buf.t = []; buf.data = {};
  $("run").textContent = info.run ? `${info.run.scenario} · ${info.run.mode} · ${info.run.rate_hz} Hz` : "waiting for a run…";
  const box = $("channels"); box.innerHTML = "";
  if (chosen.length === 0 || !chosen.every(c => info.channels.some(k => k.name === c))) chosen = info.default_channels.slice();
  for (const c of info.channels) {
    if (c.name === "t") continue;
    const l = document.createElement("label"), cb = document.createElement("input");
    cb.type = "checkbox"; cb.checked = chosen.includes(c.name); cb.id = "ch-" + c.name; cb.title = c.description;
    cb.onchange = () => { chosen = info.channels.map(k => k.name).filter(n => { const e = $("ch-" + n); return e && e.checked; });
                          next = 0; buf.t = []; buf.data = {}; };
    l.appendChild(cb); l.appendChild(document.createTextNode(` ${c.name} [${c.unit}]`)); box.appendChild(l);
  }
  const p = $("params"); p.innerHTML = "";
  for (const q of info.parameters) {
    const d = document.createElement("div");
    d.innerHTML = `<span title="${q.description}">${q.name}</span>${q.unit && q.unit !== "1" ? " (" + q.unit + ")" : ""} [${q.min}, ${q.max}${q.allow_nan ? ", null" : ""}] ` +
      `<input type="text" id="param-${q.name}" value="${q.value === null ? "null" : q.value}" style="width:60px">` +
      `<button id="set-${q.name}">set</button> <span id="value-${q.name}"></span>`;
    p.appendChild(d);
    $("set-" + q.name).onclick = () => control("/api/parameter", {name: q.name, value: $("param-" + q.name).value.trim()});
  }
}
async function control(path, fields) {
  const body = new URLSearchParams(fields);
  try {
    const r = await fetch(path, {method: "POST", headers: {"X-RTHS-Token": $("token").value.trim()}, body});
    const j = await r.json();
    $("control-result").textContent = `HTTP ${r.status}: ` + (r.ok ? JSON.stringify(j) : j.error);
  } catch (e) { $("control-result").textContent = "request failed: " + e; }
}
$("stop").onclick = () => control("/api/stop", {});
async function poll() {
  try {
    const q = new URLSearchParams({since: next, channels: chosen.join(",")});
    const r = await fetch("/api/poll?" + q, {cache: "no-store"});
    if (r.status === 400) { chosen = []; await loadInfo(); return; }  // a new run with other channels
    const both = await r.json(), st = both.status, tl = both.telemetry;
    if (st.run_id !== runId) { await loadInfo(); return; }
    const s = st.status, ph = s.phase || "waiting";
    $("phase").textContent = ph; $("phase").className = "state-" + ph;
    $("reason").textContent = s.reason || "–";
    $("failsafe").textContent = s.failsafe ? (s.failsafe.state + (s.failsafe.reason ? " (" + s.failsafe.reason + ")" : "")) : "–";
    $("dropped").textContent = s.telemetry_dropped ?? 0;
    const rt = s.realtime;
    $("steps").textContent = rt ? rt.steps : (s.phase === "stopped" ? "–" : "virtual");
    $("overruns").textContent = rt ? `${rt.overruns} (abort after ${rt.overrun_abort_after || "never"})` : "–";
    $("latency").textContent = rt ? fmt(rt.wakeup_latency_us, 1) : "–";
    $("max-latency").textContent = rt ? fmt(rt.max_wakeup_latency_us, 1) : "–";
    $("compute").textContent = rt ? fmt(rt.compute_us, 1) : "–";
    $("samples").textContent = st.samples; $("last-t").textContent = fmt(st.time_s, 3);
    if (tl.run_id === runId && tl.t) {
      next = tl.next;
      buf.t.push(...tl.t);
      for (const c of chosen) { (buf.data[c] = buf.data[c] || []).push(...(tl.data[c] || [])); }
      const tmax = buf.t.length ? buf.t[buf.t.length - 1] : 0;
      let cut = 0; while (cut < buf.t.length && buf.t[cut] < tmax - WINDOW_S) ++cut;
      if (cut) { buf.t.splice(0, cut); for (const c in buf.data) buf.data[c].splice(0, cut); }
    }
    updates += 1; $("updates").textContent = updates;
    dirty = true;
  } catch (e) { $("run").textContent = "dashboard not reachable (" + e + ")"; }
}
function draw() {
  const cv = $("plot"), g = cv.getContext("2d"), W = cv.width, H = cv.height;
  g.clearRect(0, 0, W, H);
  const n = chosen.length; if (!n || !buf.t.length) return;
  const t1 = buf.t[buf.t.length - 1], t0 = t1 - WINDOW_S, h = H / n, colors = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"];
  chosen.forEach((c, i) => {
    const y = buf.data[c] || []; let lo = Infinity, hi = -Infinity;
    for (const v of y) if (Number.isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    if (!(hi > lo)) { lo -= 1; hi += 1; }
    const top = i * h + 14, bot = (i + 1) * h - 4;
    g.strokeStyle = "#ddd"; g.beginPath(); g.moveTo(0, bot + 2); g.lineTo(W, bot + 2); g.stroke();
    g.fillStyle = "#333"; g.font = "12px sans-serif";
    const unit = (info.channels.find(k => k.name === c) || {}).unit || "";
    g.fillText(`${c} [${unit}]  ${fmt(y[y.length - 1], 4)}   (${lo.toPrecision(3)} … ${hi.toPrecision(3)})`, 6, i * h + 12);
    g.strokeStyle = colors[i % colors.length]; g.beginPath();
    for (let k = 0; k < y.length; ++k) {
      const px = (buf.t[k] - t0) / WINDOW_S * W, py = bot - (y[k] - lo) / (hi - lo) * (bot - top);
      if (k === 0) g.moveTo(px, py); else g.lineTo(px, py);
    }
    g.stroke();
  });
}
// A poll every PERIOD_MS (one request in flight at a time); drawing on animation frames.
let busy = false, dirty = false;
setInterval(async () => { if (busy) return; busy = true; try { await poll(); } finally { busy = false; } }, PERIOD_MS);
function frame() { if (dirty) { dirty = false; draw(); } requestAnimationFrame(frame); }
requestAnimationFrame(frame);
</script></body></html>
)RTHSPAGE";

}  // namespace rths::dashboard
