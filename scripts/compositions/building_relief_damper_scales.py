#!/usr/bin/python3
"""Interface scales and the gamma-ramp for the composition: the seed-002 three-storey benchmark
building (Eq. 2-6) under El Centro 1940 NS with the seed-000 hydraulic relief-valve lag damper
(the baseline hydraulic damper, dampers/hydraulic_damper.h) through the seed-000 Instron rig
(actuators/rig_actuator.h) with the first-order inverse compensator (Step 3) and the
gamma-compensator (Step 4; parallel model: the piecewise-linear relief damper of seed 000 Fig. 3).

Writes data/compositions/building_relief_damper_rig.toml (every number with its source beside it).

  /usr/bin/python3 scripts/compositions/building_relief_damper_scales.py [--rths build/apps/rths]
  /usr/bin/python3 scripts/compositions/building_relief_damper_scales.py --check   # exit 1 if stale

The nonlinear dampers are characterized by the project's own models through `rths run` (kind =
"characterization": a sine at the given amplitude and frequency, summary.json
equivalent_damping_N_s_per_m = energy per cycle / (pi w X^2)); the building's responses by `rths
run scenarios/building_mr_benchmark.toml` (direct coupling, El Centro, the full record).

Sides: 'building' = the numerical substructure's interface (first-floor displacement x1 = -G^T x,
force into the structure); 'damper' = the specimen's stroke and rod force. The loop applies
  damper stroke = displacement_scale x x1,   building force = force_scale x damper force
(hybrid/loop_parts.h InterfaceScaling).

Derivation:
 1. Reference responses (seed 002 benchmark, direct coupling): the uncontrolled building (no
    damper) and the passive-on MR damper (2.5 A, displacement scale 0.2, force scale 0.5: the
    shipped scenario's seed-002 values), peak x1 and peak x1' over the record.
 2. Displacement scale s_d: the largest the rig admits when the damper adds nothing at all, i.e.
    the uncontrolled building's peaks (a passive damper only lowers them; the margin to the
    expected controlled stroke is then the ratio uncontrolled/controlled peak, reported):
      s_d = min( rig stroke 70 mm / peak x1_unc,  rig velocity 500 mm/s / peak x1'_unc ),
    the rig's +-70 mm (the LVDT's 140 mm full-scale deflection) and 500 mm/s (two Moog valves),
    seed 000 Sec. 2.2 (scenarios/rotor_lag_damper_rtds.toml [actuator]).
 3. Force scale s_f: the relief damper adds the same equivalent viscous damping to the building's
    first mode as the benchmark's passive-on MR damper, at the passive-on peak x1 and the first
    natural frequency f1 (equivalent linearization at the design amplitude):
      c_MR  = 0.5 x 0.2 x c_eq,MR(0.2 x1_on, f1; 2.5 A)         (building side)
      c_rel = s_f x s_d x c_eq,relief(s_d x1_on, f1)             (building side)
      s_f   = c_MR / (s_d c_eq,relief)
    and the equal added damping ratio of mode 1, zeta_add = c phi_11^2 / (2 w1 phi_1^T M phi_1)
    (the damper acts on x1: G = [-1 0 0]), reported.
 4. gamma-ramp (seed 000 Step 4: start fully numerical, hand over to the specimen): from t = 0
    (the rig's start transient is carried by the numerical damper) linearly to 1 at the start of
    the record's significant duration, t_5 of the Arias intensity (Trifunac and Brady 1975,
    5 %), so that the strong motion is met by the specimen alone.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np
import scipy.linalg as sl

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
OUT = os.path.join(ROOT, "data", "compositions", "building_relief_damper_rig.toml")
BENCH = os.path.join(ROOT, "scenarios", "building_mr_benchmark.toml")
RECORD = os.path.join(ROOT, "data", "ground_motions", "elcentro_ns_1940.txt")
MR = os.path.join(ROOT, "data", "dampers", "mr200kn_tanh.toml")

# Seed 002 Eq. (2)-(6) (structures/linear_mdof.cc BenchmarkBuilding3Dof): kN s^2/mm -> kg, kN/mm -> N/m.
M = np.diag([20.25, 20.25, 20.25]) * 1e-3 * 1e6
K = np.array([[9.933, -5.662, 0], [-5.662, 11.34, -5.662], [0, -5.662, 5.662]]) * 1e6
RIG_STROKE_M, RIG_VELOCITY_M_S = 0.070, 0.500  # seed 000 Sec. 2.2
SEED002_DISPLACEMENT_SCALE, SEED002_FORCE_SCALE, PASSIVE_ON_A = 0.2, 0.5, 2.5  # seed 002
CHAR_RATE_HZ, CHAR_CYCLES, CHAR_RAMP = 10000.0, 6, 2


def run(rths, args, out):
    subprocess.run([rths, "run", *args, "--out", out], check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.json")) as fh:
        return json.load(fh)


def building_peaks(rths, tmp, control):
    import h5py
    out = os.path.join(tmp, control)
    run(rths, [BENCH, "--set", f"control={control}", "--set", "setup=sim"], out)
    with h5py.File(os.path.join(out, "signals.h5")) as f:
        x1, v1 = np.asarray(f["signals/x1"]), np.asarray(f["signals/v1"])
    return float(np.max(np.abs(x1))), float(np.max(np.abs(v1)))


def equivalent_damping(rths, tmp, tag, damper_lines, amplitude_m, f_hz, command):
    path = os.path.join(tmp, f"{tag}.toml")
    with open(path, "w") as fh:
        fh.write(f'name = "{tag}"\nkind = "characterization"\nrate_hz = {CHAR_RATE_HZ}\n[motion]\n'
                 f"frequency_hz = {f_hz!r}\namplitude_mm = {amplitude_m * 1e3!r}\ncycles = {CHAR_CYCLES}\n"
                 f"ramp_cycles = {CHAR_RAMP}\ncommand = {command!r}\n[damper]\n{damper_lines}\n")
    j = run(rths, [path], os.path.join(tmp, tag))
    return j["equivalent_damping_N_s_per_m"], j["peaks"]["damper_force_N"], j["peaks"]["damper_velocity_mm_s"]


def arias_t5():
    d = np.loadtxt(RECORD, comments="#")
    t, a = d[:, 0], d[:, 1]
    ia = np.concatenate([[0.0], np.cumsum(0.5 * (a[1:] ** 2 + a[:-1] ** 2) * np.diff(t))])
    return float(np.interp(0.05 * ia[-1], ia, t))


def derive(rths):
    w2, phi = sl.eigh(K, M)
    w1 = math.sqrt(w2[0])
    f1 = w1 / (2 * math.pi)
    p1 = phi[:, 0]
    m1 = float(p1 @ M @ p1)
    with tempfile.TemporaryDirectory() as tmp:
        x_unc, v_unc = building_peaks(rths, tmp, "uncontrolled")
        x_on, v_on = building_peaks(rths, tmp, "passive_on")
        sd_stroke, sd_vel = RIG_STROKE_M / x_unc, RIG_VELOCITY_M_S / v_unc
        s_d = min(sd_stroke, sd_vel)
        c_mr, f_mr, _ = equivalent_damping(rths, tmp, "mr_on",
                                           f'model = "mr_tanh"\nparameters = "{MR}"',
                                           SEED002_DISPLACEMENT_SCALE * x_on, f1, PASSIVE_ON_A)
        c_rel, f_rel, v_rel = equivalent_damping(rths, tmp, "relief", 'model = "hydraulic_baseline"',
                                                 s_d * x_on, f1, 0.0)
    c_mr_b = SEED002_FORCE_SCALE * SEED002_DISPLACEMENT_SCALE * c_mr
    s_f = c_mr_b / (s_d * c_rel)
    zeta = c_mr_b * p1[0] ** 2 / (2 * w1 * m1)
    return {
        "f1": f1, "zeta": zeta, "x_unc": x_unc, "v_unc": v_unc, "x_on": x_on, "v_on": v_on,
        "sd_stroke": sd_stroke, "sd_vel": sd_vel, "s_d": s_d, "binding": "stroke" if sd_stroke <= sd_vel else "velocity",
        "c_mr": c_mr, "f_mr": f_mr, "c_mr_b": c_mr_b, "c_rel": c_rel, "f_rel": f_rel, "v_rel": v_rel, "s_f": s_f,
        "t5": arias_t5(),
    }


def render(d):
    g = lambda v: f"{v:.6g}"
    return f"""# Interface scales and gamma-ramp: seed-002 benchmark building (Eq. 2-6, El Centro 1940 NS) +
# seed-000 hydraulic relief-valve lag damper (hydraulic_baseline) through the seed-000 Instron rig.
# Written by scripts/compositions/building_relief_damper_scales.py (its docstring derives every
# number); do not edit by hand: rerun the script. Sides: 'building' = the interface x1 = -G^T x and
# the force into the structure; 'damper' = the specimen's stroke and rod force
# (hybrid/loop_parts.h InterfaceScaling: stroke = displacement_scale x x1, building force =
# force_scale x damper force).

[interface]
displacement_scale = {g(d['s_d'])}        # damper stroke per building x1: min of the rig limits below, binding: {d['binding']} (derivation step 2)
force_scale = {g(d['s_f'])}               # building force per damper force: equal first-mode added damping to the passive-on MR damper (step 3)

[gamma]
start_s = 0.0                   # fully numerical from t = 0 (seed 000 Step 4: the start on the numerical damper)
ramp_s = {g(d['t5'])}                # to gamma = 1 at t_5, 5 % of the record's Arias intensity (step 4; data/ground_motions/elcentro_ns_1940.txt)

[derivation]                    # inputs and intermediate results, for review
f1_hz = {g(d['f1'])}                  # first natural frequency of seed 002 Eq. (2)-(6) (K, M eigenproblem)
uncontrolled_peak_x1_mm = {g(d['x_unc'] * 1e3)}    # rths run scenarios/building_mr_benchmark.toml control=uncontrolled setup=sim
uncontrolled_peak_v1_mm_s = {g(d['v_unc'] * 1e3)}  # ... its peak x1'
passive_on_peak_x1_mm = {g(d['x_on'] * 1e3)}       # control=passive_on setup=sim (seed-002 scales 0.2, 0.5, 2.5 A)
passive_on_peak_v1_mm_s = {g(d['v_on'] * 1e3)}     # ... its peak x1'
rig_stroke_mm = 70.0                 # seed 000 Sec. 2.2 (the LVDT's 140 mm full-scale deflection)
rig_velocity_mm_s = 500.0            # seed 000 Sec. 2.2 (two Moog valves)
displacement_scale_by_stroke = {g(d['sd_stroke'])}     # 70 mm / uncontrolled peak x1
displacement_scale_by_velocity = {g(d['sd_vel'])}   # 500 mm/s / uncontrolled peak x1'
expected_stroke_mm = {g(d['s_d'] * d['x_on'] * 1e3)}            # s_d x passive-on peak x1, damper side (margin {g(RIG_STROKE_M / (d['s_d'] * d['x_on']))} to the 70 mm)
expected_velocity_mm_s = {g(d['s_d'] * d['v_on'] * 1e3)}        # s_d x passive-on peak x1', damper side
mr_passive_on_c_eq_N_s_per_m = {g(d['c_mr'])}   # mr_tanh (data/dampers/mr200kn_tanh.toml) at 2.5 A, sine 0.2 x passive-on peak x1 at f1, damper side
mr_passive_on_peak_force_kN = {g(d['f_mr'] / 1e3)}     # ... its peak force, damper side
mr_passive_on_c_building_N_s_per_m = {g(d['c_mr_b'])}   # 0.5 x 0.2 x c_eq: building side
relief_c_eq_N_s_per_m = {g(d['c_rel'])}          # hydraulic_baseline, sine s_d x passive-on peak x1 at f1, damper side
relief_peak_force_kN = {g(d['f_rel'] / 1e3)}            # ... its peak force, damper side
relief_peak_velocity_mm_s = {g(d['v_rel'])}        # ... its peak velocity (relief valves crack at about 27 mm/s)
added_damping_ratio_mode1 = {g(d['zeta'])}      # c_building phi_11^2 / (2 w1 phi_1^T M phi_1), both dampers (equal by step 3)
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rths", default=os.path.join(ROOT, "build", "apps", "rths"))
    ap.add_argument("--check", action="store_true")
    a = ap.parse_args()
    text = render(derive(a.rths))
    if a.check:
        with open(OUT) as fh:
            same = fh.read() == text
        print("up to date" if same else f"{OUT} is stale: rerun the script")
        return 0 if same else 1
    with open(OUT, "w") as fh:
        fh.write(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
