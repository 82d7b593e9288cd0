#!/usr/bin/python3
"""Interface scales and LQG weights for the composition: the seed-003 rail vehicle (Eq. 19) with
the seed-002 200 kN tanh MR damper through the Lehigh transfer system, under clipped-optimal
control (seed 002 Eq. 19-26).

Writes data/compositions/rail_mr200kn_lehigh.toml (every number with its source beside it).

  /usr/bin/python3 scripts/compositions/rail_mr200kn_scales.py            # rewrite the TOML
  /usr/bin/python3 scripts/compositions/rail_mr200kn_scales.py --check    # compare, exit 1 if stale

Derivation (all statistics are ensemble values of the shipped FRA class-5 track generator,
src/rths/excitation/track_irregularity.h, computed by quadrature of |H(f)|^2 S_f(f); no record,
no seed):

 1. Reference loop = seed 003's own: the Eq. (19) vehicle at 150 km/h with the ideal linear
    skyhook of Eq. (20), F_sd = -C_sky y_c', C_sky = 7e4 N s/m (vehicle side; seed 003 scales the
    measured damper force x6 "to match the damping coefficients of actual rail vehicles", so
    this is the force a real vehicle's secondary lateral damper gives), on the FRA class-5
    alignment with the 15 Hz low-pass (seed 003 Sec. 4.3). "Peak" = 3 sigma (Gaussian record:
    a sum of cosines with independent uniform phases; 0.27 % exceedance).
 2. Stroke scale s_d (damper stroke per vehicle stroke y_c - y_f): the largest the transfer
    system and the specimen admit (seed 002: the displacement scale "is governed by the testing
    equipment"), i.e. the smallest of
      (a) Lehigh stroke 292 mm / peak vehicle stroke,
      (b) Lehigh velocity 1.0 m/s / peak vehicle stroke rate,
      (c) v_rated / peak vehicle stroke rate, v_rated the stroke rate at which the tanh damper's
          steady force at i_max = 2.5 A reaches its rated ~225 kN (seed 002).
 3. Force scale s (vehicle force per damper force, hybrid/rail_substructure.h: F_sd = -s F_rod):
    the peak force the vehicle's secondary lateral damper must give (3 sigma of the skyhook
    force of step 1) over the damper's steady force at 2.5 A and the peak damper stroke rate
    s_d * 3 sigma(d'). Seed 002 matched its damper to its structure the same way ("scaled down
    by 1:2 to achieve 100 kN for the maximum nominal damper force").
 4. LQR (seed 002 Eq. 26): J = int q a_c^2 + r F_sd^2 dt, a_c the carbody lateral (absolute)
    acceleration (the ride-comfort quantity), F_sd the vehicle-side force; q = 1 (m/s^2)^-2.
    r is the weight for which the full-state LQR spends the same rms force as the seed's skyhook
    of step 1 on the same track (equal control effort: the command then stays within the
    damper's range as the skyhook's does, the force-tracking regime of seed 002 controller 2).
    The design model is Eq. (19) augmented with the track shaping filter of step 5.
 5. Kalman filter: process noise = the track, modelled as white noise w through
    y_r = w / ((s + w_min)(s + w_c)), w_c = v Omega_c (the FRA corner), w_min = 2 pi v / 304.8 m
    (the FRA band's longest wavelength); its intensity W = pi k A_a w_c^2 v makes the shaping
    filter's one-sided PSD equal the FRA PSD above w_min. Measurement noises (per sample, the
    intensity is sigma^2 dt at the loop period): accelerometer 0.005 m/s^2 (scenarios/
    rail_mr_hil.toml [sensors]); stroke: 16-bit A/D quantization (seed 003 Sec. 4.2: "16-bit AD
    sampling precision") of the Lehigh +-292 mm stroke range, LSB/sqrt(12), referred to the
    vehicle side by 1/s_d; the force is a known input of the observer (as in the building
    design, control/lqg.h), so its noise does not enter the gain.
"""
import argparse
import math
import os
import sys
import tomllib

import numpy as np
import scipy.linalg as sl
from scipy.optimize import brentq

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
OUT = os.path.join(ROOT, "data", "compositions", "rail_mr200kn_lehigh.toml")
DAMPER = os.path.join(ROOT, "data", "dampers", "mr200kn_tanh.toml")
BUILDING = os.path.join(ROOT, "scenarios", "building_mr_benchmark.toml")
RAIL = os.path.join(ROOT, "scenarios", "rail_mr_hil.toml")

# Seed 003 Sec. 4.1 (structures/rail_vehicle.h Seed003RailVehicle()).
MC, MF, MW = 21582.0, 3905.0, 1517.0
KS, KP, KGY, F22 = 3.5e5, 9e6, 20e6, 9.98e6
# FRA class-5 alignment (excitation/track_irregularity.h defaults).
FRA_K, FRA_A, FRA_OC = 0.25, 0.0762e-4, 0.8245  # -, m^2 rad/m, rad/m
LAM_MIN, LAM_MAX = 1.524, 304.8                  # m
LP_HZ, LP_ORDER = 15.0, 4                        # seed 003 15 Hz; order 4 (track_irregularity.h)
PEAK = 3.0                                       # peak factor (3 sigma)
I_MAX = 2.5                                      # A, seed 002 clipped-optimal i_max
F_RATED = 225e3                                  # N, seed 002 "can generate forces of about 225 kN"
ADC_BITS = 16                                    # seed 003 Sec. 4.2


def vehicle(v):
    m = np.diag([MC, MF, MW])
    k = np.array([[KS, -KS, 0], [-KS, KS + KP, -KP], [0, -KP, KP + KGY]])
    c = np.diag([0.0, 0.0, 2 * F22 / v])
    mi = np.linalg.inv(m)
    a = np.zeros((6, 6))
    a[:3, 3:] = np.eye(3)
    a[3:, :3] = -mi @ k
    a[3:, 3:] = -mi @ c
    b_r = np.zeros(6)
    b_r[5] = KGY / MW
    b_f = np.zeros(6)
    b_f[3], b_f[4] = 1 / MC, -1 / MF
    return a, b_r, b_f, mi, k, c


def fra_psd_hz(f, v):
    """One-sided PSD of y_r in m^2/Hz at f (Hz), with the 15 Hz low-pass; 0 outside the band."""
    om = 2 * math.pi * f / v
    s = FRA_K * FRA_A * FRA_OC**2 / (om**2 * (om**2 + FRA_OC**2))
    s = np.where((om >= 2 * math.pi / LAM_MAX) & (om <= 2 * math.pi / LAM_MIN), s, 0.0)
    return s * 2 * math.pi / v / (1 + (f / LP_HZ) ** (2 * LP_ORDER))


def grid(v, n):
    f = np.geomspace(v / LAM_MAX, v / LAM_MIN, n)
    return f, fra_psd_hz(f, v)


def sigma(h, f, s):
    return math.sqrt(np.trapz(np.abs(h) ** 2 * s, f))


def skyhook_response(v, c_sky, f):
    """Transfer functions y_r -> (y_c', d, d', F_sd) of the ideal skyhook loop."""
    a, b_r, b_f, *_ = vehicle(v)
    acl = a.copy()
    acl[:, 3] -= b_f * c_sky  # F = -c_sky y_c'
    s = 2j * math.pi * f
    z = np.linalg.solve(s[:, None, None] * np.eye(6) - acl, np.broadcast_to(b_r, (len(f), 6))[..., None])[..., 0]
    return {"vc": z[:, 3], "d": z[:, 0] - z[:, 1], "dd": z[:, 3] - z[:, 4], "F": -c_sky * z[:, 3],
            "ac": s * z[:, 3]}


def tanh_params(i):
    with open(DAMPER, "rb") as fh:
        d = tomllib.load(fh)
    p = {}
    for name in ("k1", "c1", "k2", "c2", "m", "f0", "v0"):
        a = d["polynomials"][name]["a"]
        p[name] = sum(a[j] * i**j for j in range(5))
    return p


def tanh_steady_force(vel, i):
    """Steady force of dampers/hyperbolic_tangent.h at constant rod velocity (k2 y term left out):
    beta = k1 v / (k1 + k2), F = c2 beta + f0 tanh(beta / v0)."""
    p = tanh_params(i)
    beta = p["k1"] * vel / (p["k1"] + p["k2"])
    return p["c2"] * beta + p["f0"] * math.tanh(beta / p["v0"])


def augmented(v):
    """Eq. (19) with the track shaping filter: states [z (6); y_r; eta], eta = y_r' + w_min y_r."""
    a, b_r, b_f, *_ = vehicle(v)
    wmin, wc = 2 * math.pi * v / LAM_MAX, v * FRA_OC
    aa = np.zeros((8, 8))
    aa[:6, :6] = a
    aa[:6, 6] = b_r
    aa[6, 6], aa[6, 7] = -wmin, 1.0
    aa[7, 7] = -wc
    bf = np.concatenate([b_f, [0, 0]])
    bw = np.zeros(8)
    bw[7] = 1.0
    w = math.pi * FRA_K * FRA_A * wc**2 * v
    return aa, bf, bw, w, wmin, wc


def accel_row(v):
    _, _, _, mi, k, c = vehicle(v)
    cz = np.zeros(8)
    cz[:3] = -(mi @ k)[0]
    cz[3:6] = -(mi @ c)[0]
    return cz, 1.0 / MC


def lqr(v, r, q=1.0):
    aa, bf, *_ = augmented(v)
    cz, dz = accel_row(v)
    qq = q * np.outer(cz, cz)
    rr = np.array([[r + q * dz * dz]])
    nn = (q * dz * cz).reshape(8, 1)
    p = sl.solve_continuous_are(aa, bf.reshape(8, 1), qq, rr, s=nn)
    return ((bf @ p + nn.ravel()) / rr[0, 0]), p


def lqr_response(v, kgain, f):
    """Full-state LQR closed loop driven by y_r: rms of F_sd and a_c by the true FRA PSD."""
    a, b_r, b_f, *_ = vehicle(v)
    wmin = 2 * math.pi * v / LAM_MAX
    kv, kr, ke = kgain[:6], kgain[6], kgain[7]
    cz, dz = accel_row(v)
    acl = a - np.outer(b_f, kv)
    s = 2j * math.pi * f
    ff = kr + ke * (s + wmin)  # K on [y_r; eta] per unit y_r, eta = (s + w_min) y_r
    rhs = b_r[None, :] - ff[:, None] * b_f[None, :]
    z = np.linalg.solve(s[:, None, None] * np.eye(6) - acl, rhs[..., None])[..., 0]
    hf = -(z @ kv + ff)
    ha = z @ cz[:6] + dz * hf
    return hf, ha


def derive():
    with open(RAIL, "rb") as fh:
        rail = tomllib.load(fh)
    with open(BUILDING, "rb") as fh:
        lehigh = tomllib.load(fh)["lab"]["lehigh"]
    v = rail["vehicle"]["speed_km_h"] / 3.6
    c_sky = rail["skyhook"]["c_sky_N_s_per_m"]
    acc_noise = rail["sensors"]["accelerometer_noise_m_s2"]
    stroke_lim = lehigh["stroke_mm"] * 1e-3
    vel_lim = lehigh["velocity_mm_s"] * 1e-3

    f, s = grid(v, 40001)
    f2, s2 = grid(v, 80001)
    sky = skyhook_response(v, c_sky, f)
    sig = {k: sigma(h, f, s) for k, h in sky.items()}
    sky2 = skyhook_response(v, c_sky, f2)
    conv = abs(sigma(sky2["F"], f2, s2) / sig["F"] - 1)
    assert conv < 1e-5, conv
    var_yr = np.trapz(s, f)

    d_pk, dd_pk, f_pk = PEAK * sig["d"], PEAK * sig["dd"], PEAK * sig["F"]
    v_rated = brentq(lambda x: tanh_steady_force(x, I_MAX) - F_RATED, 1e-6, 10.0)
    cand = {"stroke": stroke_lim / d_pk, "velocity": vel_lim / dd_pk, "rated_force": v_rated / dd_pk}
    binding = min(cand, key=cand.get)
    s_d = cand[binding]
    damper_rate_pk = s_d * dd_pk
    f_damper_on = tanh_steady_force(damper_rate_pk, I_MAX)
    f_damper_off = tanh_steady_force(damper_rate_pk, 0.0)
    s_f = f_pk / f_damper_on

    # LQR weight r: full-state LQR rms force = skyhook rms force.
    def effort(log_r):
        k, _ = lqr(v, 10.0**log_r)
        hf, _ = lqr_response(v, k, f)
        return sigma(hf, f, s) - sig["F"]

    log_r = brentq(effort, -14.0, -4.0, xtol=1e-10)
    r = 10.0**log_r
    k, p = lqr(v, r)
    hf, ha = lqr_response(v, k, f)
    aa, bf, bw, w, wmin, wc = augmented(v)

    lsb_damper = 2 * stroke_lim / 2**ADC_BITS
    stroke_noise = lsb_damper / math.sqrt(12) / s_d
    return dict(v=v, c_sky=c_sky, acc_noise=acc_noise, stroke_lim=stroke_lim, vel_lim=vel_lim,
                sig=sig, var_yr=var_yr, conv=conv, d_pk=d_pk, dd_pk=dd_pk, f_pk=f_pk,
                v_rated=v_rated, cand=cand, binding=binding, s_d=s_d, damper_rate_pk=damper_rate_pk,
                f_damper_on=f_damper_on, f_damper_off=f_damper_off, s_f=s_f, r=r, k=k,
                lqr_sigma_f=sigma(hf, f, s), lqr_sigma_a=sigma(ha, f, s),
                w=w, wmin=wmin, wc=wc, lsb_damper=lsb_damper, stroke_noise=stroke_noise,
                tanh_on=tanh_params(I_MAX), tanh_off=tanh_params(0.0))


def g(x):
    return f"{x:.6g}"


def render(d):
    sg = d["sig"]
    cand = d["cand"]
    lines = [
        "# Interface scales and LQG weights: seed-003 rail vehicle (Eq. 19, 150 km/h) + seed-002 200 kN",
        "# tanh MR damper through the Lehigh transfer system, clipped-optimal control (seed 002 Eq. 19-26).",
        "# Written by scripts/compositions/rail_mr200kn_scales.py (its docstring derives every number);",
        "# do not edit by hand: rerun the script. Sides: 'vehicle' = Eq. (19) quantities (F_sd on the",
        "# carbody, stroke y_c - y_f); 'damper' = the specimen's rod force and stroke (hybrid/rail_substructure.h, hybrid/loop_parts.h InterfaceScaling).",
        "",
        "[interface]",
        f"force_scale = {g(d['s_f'])}            # s, vehicle force per damper force (F_sd = -s F_rod): "
        f"peak skyhook force {g(d['f_pk'])} N / damper force {g(d['f_damper_on'])} N at 2.5 A (derivation step 3)",
        f"stroke_scale = {g(d['s_d'])}            # s_d, damper stroke per vehicle stroke: min of the limits "
        f"below, binding: {d['binding']} (derivation step 2)",
        "",
        "[derivation]                              # inputs and intermediate results, for review",
        f"speed_m_s = {g(d['v'])}                 # scenarios/rail_mr_hil.toml [vehicle] speed_km_h = 150 (seed 003 Sec. 4.3)",
        f"c_sky_N_s_per_m = {g(d['c_sky'])}          # scenarios/rail_mr_hil.toml [skyhook] (seed 003 Eq. 20), vehicle side",
        f"track_sigma_mm = {g(1e3 * math.sqrt(d['var_yr']))}            # FRA class-5 alignment, 15 Hz order-4 low-pass (excitation/track_irregularity.h), ensemble",
        f"skyhook_carbody_velocity_rms_m_s = {g(sg['vc'])}   # step 1, quadrature of |H|^2 S_f (convergence {d['conv']:.1e} on doubling the grid)",
        f"skyhook_carbody_accel_rms_m_s2 = {g(sg['ac'])}     # step 1",
        f"skyhook_stroke_rms_mm = {g(1e3 * sg['d'])}             # step 1, vehicle side y_c - y_f",
        f"skyhook_stroke_rate_rms_m_s = {g(sg['dd'])}       # step 1, vehicle side",
        f"skyhook_force_rms_N = {g(sg['F'])}               # step 1, vehicle side, C_sky x velocity rms",
        f"peak_factor = {g(PEAK)}                       # 3 sigma of a Gaussian record (0.27 % exceedance)",
        f"lehigh_stroke_mm = {g(1e3 * d['stroke_lim'])}                # scenarios/building_mr_benchmark.toml [lab.lehigh] stroke_mm (seed 002)",
        f"lehigh_velocity_m_s = {g(d['vel_lim'])}               # [lab.lehigh] velocity_mm_s (seed 002: 500 kN at 1.0 m/s)",
        f"damper_rated_force_kN = {g(F_RATED / 1e3)}           # seed 002: 'can generate forces of about 225 kN'",
        f"damper_rated_rate_m_s = {g(d['v_rated'])}       # steady tanh force at 2.5 A = 225 kN (data/dampers/mr200kn_tanh.toml)",
        f"stroke_scale_by_stroke = {g(cand['stroke'])}           # (a) lehigh stroke / (3 x stroke rms)",
        f"stroke_scale_by_velocity = {g(cand['velocity'])}         # (b) lehigh velocity / (3 x stroke-rate rms)",
        f"stroke_scale_by_rated_force = {g(cand['rated_force'])}      # (c) rated rate / (3 x stroke-rate rms)",
        f"damper_peak_rate_m_s = {g(d['damper_rate_pk'])}         # s_d x 3 x stroke-rate rms, damper side",
        f"damper_peak_stroke_mm = {g(1e3 * d['s_d'] * d['d_pk'])}        # s_d x 3 x stroke rms, damper side",
        f"damper_force_on_kN = {g(d['f_damper_on'] / 1e3)}           # steady tanh force at 2.5 A and the peak rate, damper side",
        f"damper_force_off_kN = {g(d['f_damper_off'] / 1e3)}          # ... at 0 A (the passive-off floor of the clipped law)",
        "",
        "[lqg]                                     # control/rail_clipped_optimal.h defaults",
        "accel_weight = 1.0                        # q on a_c^2, 1/(m/s^2)^2 (only r/q matters)",
        f"force_weight = {d['r']:.6e}              # r on F_sd^2, 1/N^2 vehicle side: full-state LQR rms force = skyhook rms force (step 4)",
        f"lqr_force_rms_N = {g(d['lqr_sigma_f'])}              # full-state LQR on the FRA track at that r (= skyhook_force_rms_N)",
        f"lqr_carbody_accel_rms_m_s2 = {g(d['lqr_sigma_a'])}   # ... and its carbody acceleration rms (skyhook: above)",
        f"accelerometer_noise_m_s2 = {g(d['acc_noise'])}        # scenarios/rail_mr_hil.toml [sensors], per sample",
        f"stroke_noise_m = {d['stroke_noise']:.6e}          # 16-bit A/D (seed 003 Sec. 4.2) of +-292 mm: LSB {d['lsb_damper']:.4e} m / sqrt(12) / s_d, vehicle side",
        f"track_intensity_m2_s3 = {g(d['w'])}      # W = pi k A_a w_c^2 v (step 5), white noise into the shaping filter",
        f"track_corner_rad_s = {g(d['wc'])}         # w_c = v Omega_c, Omega_c = 0.8245 rad/m (FRA)",
        f"track_lowest_rad_s = {g(d['wmin'])}        # w_min = 2 pi v / 304.8 m (FRA band)",
        "lqr_gain = [" + ", ".join(f"{x:.6e}" for x in d["k"]) + "]  # K (N per state), F_sd = -K z, "
        "z = [y_c y_f y_w y_c' y_f' y_w' y_r eta]",
        "",
    ]
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--check", action="store_true", help="exit 1 when the committed TOML differs")
    args = ap.parse_args()
    text = render(derive())
    if args.check:
        old = open(OUT).read() if os.path.exists(OUT) else ""
        if old != text:
            print(f"{OUT} is stale: rerun {sys.argv[0]}", file=sys.stderr)
            return 1
        print("up to date")
        return 0
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    with open(OUT, "w") as fh:
        fh.write(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
