"""Plots of one ``rths sweep`` directory: the maps of seed 001 Figs. 8-10 and the azimuth
histories of Fig. 12.

Usage::

    PYTHONPATH=<repo>/python /usr/bin/python3 -m rths.sweep_plot DIR [--out OUTDIR]

Reads ``DIR/sweep.csv`` (one row per grid point; the first two columns are the two grid axes,
then ``feasible``, ``J_XY``, ``F_peak``, ``F_X`` ... ``M_Z``: values normalized to the reference
point N, ``nan`` where not computed), ``DIR/sweep.json`` (reference, points O/S/N/R, sensitivity,
``peak_force_bound``) and, when present, ``DIR/points.h5`` (group ``/signals``: ``psi_deg`` and
``<P>_F_D``, ``<P>_v_P``, ``<P>_x_V`` for P in O, S, N, R, normalized to N). Writes to OUTDIR
(default DIR), printing each path:

* ``sweep_jxy.png``: J_XY contours on the (p1, p2) plane with the blocked-flow circle
  (x_V,min = 0, radius 1), the feasible-domain circle (radius 1 - x_v_min), the J_XY = 1 contour,
  the computed points and O, S, N, R (Fig. 8 seen from above, with the tangent-plane gradient);
* ``sweep_fpeak.png``: J_XY contours (solid) with the normalized peak damper force (dotted) and
  the constraint contour F_peak = peak_force_bound (Fig. 9);
* ``sweep_hub_loads.png``: normalized 5/rev |F_Z|, |M_Y|, |M_X|, |M_Z| (dotted) over the J_XY
  contours (Fig. 10);
* ``sweep_points.png``: F_D, v_P and x_V against the azimuth for O, S, N, R (Fig. 12).

A missing or malformed sweep.csv/sweep.json prints one line naming the file on stderr and exits
with status 2.
"""

from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np


class InputError(Exception):
    pass


def read_sweep(directory):
    csv = os.path.join(directory, "sweep.csv")
    js = os.path.join(directory, "sweep.json")
    if not os.path.isfile(csv):
        raise InputError(f"{csv}: no sweep table (run `rths sweep` first)")
    try:
        data = np.genfromtxt(csv, delimiter=",", names=True)
    except Exception as e:  # noqa: BLE001
        raise InputError(f"{csv}: cannot read the sweep table: {e}") from e
    if data.dtype.names is None or len(data.dtype.names) < 5 or "J_XY" not in data.dtype.names:
        raise InputError(f"{csv}: not an rths sweep table (columns {data.dtype.names})")
    data = np.atleast_1d(data)
    meta = {}
    if os.path.isfile(js):
        try:
            with open(js, encoding="utf-8") as f:
                meta = json.load(f)
        except (OSError, json.JSONDecodeError) as e:
            raise InputError(f"{js}: cannot read the sweep analysis: {e}") from e
    return data, meta


def grid_of(data, name):
    """The column `name` as a 2-D array over the two axes (first axis slowest)."""
    ax0, ax1 = data.dtype.names[0], data.dtype.names[1]
    u0, u1 = np.unique(data[ax0]), np.unique(data[ax1])
    z = np.full((len(u1), len(u0)), np.nan)
    i0 = np.searchsorted(u0, data[ax0])
    i1 = np.searchsorted(u1, data[ax1])
    z[i1, i0] = data[name]
    return u0, u1, z


def _frame(ax, meta, data):
    x_v_min = 0.12
    t = np.linspace(0, 2 * np.pi, 361)
    ax.plot(np.cos(t), np.sin(t), "k-", lw=1.2, label="blocked flow (x_V,min = 0)")
    ax.plot((1 - x_v_min) * np.cos(t), (1 - x_v_min) * np.sin(t), "k--", lw=1.0,
            label=f"feasible domain (x_V,min = {x_v_min})")
    feas = data["feasible"] == 1
    ax.plot(data[data.dtype.names[0]][feas], data[data.dtype.names[1]][feas], ".", color="0.6", ms=3)
    pts = meta.get("points", {})
    cols = meta.get("grid", [])
    keys = [c.get("key") for c in cols]
    for name, mark in (("O", "o"), ("S", "s"), ("N", "^"), ("R", "D")):
        p = pts.get(name)
        if not p:
            continue
        v = p.get("values", {})
        x = v.get(keys[0], 0.0) if keys else 0.0
        y = v.get(keys[1], 0.0) if len(keys) > 1 else 0.0
        ax.plot([x], [y], mark, color="k", mfc="w", ms=7)
        ax.annotate(name, (x, y), textcoords="offset points", xytext=(6, 6), fontsize=10, weight="bold")
    ax.set_aspect("equal")
    ax.set_xlim(-1.05, 1.05)
    ax.set_ylim(-1.05, 1.05)
    ax.set_xlabel(data.dtype.names[0])
    ax.set_ylabel(data.dtype.names[1])


def _levels(z, top=3.5):
    finite = z[np.isfinite(z)]
    if finite.size == 0:
        return None
    hi = min(max(finite.max(), 1.05), max(top, 1.05))
    return np.linspace(max(finite.min(), 0.0), hi, 15)


def plot_all(directory, out=None):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data, meta = read_sweep(directory)
    out = out or directory
    os.makedirs(out, exist_ok=True)
    written = []
    x, y, jxy = grid_of(data, "J_XY")
    X, Y = np.meshgrid(x, y)

    def contour_j(ax, solid=True):
        lv = _levels(jxy)
        if lv is None:
            return
        cs = ax.contour(X, Y, jxy, levels=lv, colors="k" if not solid else None,
                        linewidths=0.8, linestyles="solid")
        ax.clabel(cs, fontsize=7, fmt="%.2f")
        if np.nanmin(jxy) < 1 < np.nanmax(jxy):
            ax.contour(X, Y, jxy, levels=[1.0], colors="r", linewidths=1.8)

    # Fig. 8 (from above).
    fig, ax = plt.subplots(figsize=(7, 6.5))
    lv = _levels(jxy)
    if lv is not None:
        cf = ax.contourf(X, Y, jxy, levels=lv, cmap="viridis")
        fig.colorbar(cf, ax=ax, label="J_XY / J_XY(N)")
    contour_j(ax, solid=False)
    _frame(ax, meta, data)
    sens = meta.get("sensitivity", {})
    tp = sens.get("tangent_plane_normalized")
    if tp:
        g = np.array(tp["slope"], dtype=float)
        if np.linalg.norm(g) > 0:
            d = -g / np.linalg.norm(g) * 0.4
            ax.annotate("", xy=(d[0], d[1]), xytext=(0, 0),
                        arrowprops={"arrowstyle": "->", "color": "w", "lw": 2})
            ax.text(d[0], d[1], " -grad J_XY (tangent plane)", color="w", fontsize=8)
    ax.set_title("5/rev in-plane hub force cost J_XY (seed 001 Eq. 16), red: J_XY = 1")
    ax.legend(loc="lower left", fontsize=7)
    p = os.path.join(out, "sweep_jxy.png")
    fig.savefig(p, dpi=110, bbox_inches="tight")
    plt.close(fig)
    written.append(p)

    # Fig. 9.
    _, _, fpk = grid_of(data, "F_peak")
    bound = float(meta.get("peak_force_bound", 1.14))
    fig, ax = plt.subplots(figsize=(7, 6.5))
    contour_j(ax, solid=False)
    lvf = _levels(fpk, top=max(3.5, np.nanmax(fpk) if np.isfinite(fpk).any() else 3.5))
    if lvf is not None:
        cs = ax.contour(X, Y, fpk, levels=lvf, colors="b", linestyles="dotted", linewidths=1.0)
        ax.clabel(cs, fontsize=7, fmt="%.2f")
        if np.nanmin(fpk) <= bound <= np.nanmax(fpk):
            ax.contour(X, Y, fpk, levels=[bound], colors="m", linewidths=1.8)
    _frame(ax, meta, data)
    ax.set_title(f"J_XY (solid), F_D,peak / F_D,peak(N) (dotted), F_peak = {bound} (magenta)")
    p = os.path.join(out, "sweep_fpeak.png")
    fig.savefig(p, dpi=110, bbox_inches="tight")
    plt.close(fig)
    written.append(p)

    # Fig. 10.
    fig, axes = plt.subplots(2, 2, figsize=(11, 10))
    for ax, name, title in zip(axes.flat, ("F_Z", "M_Y", "M_X", "M_Z"),
                               ("a) vertical 5/rev hub force |F_Z|", "b) 5/rev |M_Y|",
                                "c) 5/rev |M_X|", "d) 5/rev |M_Z|")):
        if name not in data.dtype.names:
            continue
        _, _, z = grid_of(data, name)
        contour_j(ax, solid=False)
        lz = _levels(z)
        if lz is not None:
            cs = ax.contour(X, Y, z, levels=lz, colors="b", linestyles="dotted", linewidths=1.0)
            ax.clabel(cs, fontsize=7, fmt="%.2f")
        _frame(ax, meta, data)
        ax.set_title(title + " (normalized to N)")
    p = os.path.join(out, "sweep_hub_loads.png")
    fig.savefig(p, dpi=100, bbox_inches="tight")
    plt.close(fig)
    written.append(p)

    # Fig. 12.
    h5 = os.path.join(directory, "points.h5")
    if os.path.isfile(h5):
        import h5py

        with h5py.File(h5, "r") as f:
            sig = f.get("signals")
            if sig is not None and "psi_deg" in sig:
                psi = np.asarray(sig["psi_deg"])
                fig, axes = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
                styles = {"O": "k-", "S": "b--", "N": "g-.", "R": "r:"}
                for ax, q, label in zip(axes, ("F_D", "v_P", "x_V"),
                                        ("F_D / max|F_D(N)|", "v_P / max|v_P(N)|", "x_V / max|x_V(N)|")):
                    for name, st in styles.items():
                        key = f"{name}_{q}"
                        if key in sig:
                            ax.plot(psi, np.asarray(sig[key]), st, lw=1.2, label=name)
                    ax.set_ylabel(label)
                    ax.grid(True, alpha=0.3)
                axes[0].legend(loc="upper right", ncol=4)
                axes[-1].set_xlabel("azimuth psi [deg]")
                axes[-1].set_xlim(0, 360)
                axes[0].set_title("Damper response at O, S, N, R (seed 001 Fig. 12)")
                p = os.path.join(out, "sweep_points.png")
                fig.savefig(p, dpi=100, bbox_inches="tight")
                plt.close(fig)
                written.append(p)
    return written


def main(argv=None):
    ap = argparse.ArgumentParser(prog="rths.sweep_plot", description=__doc__.split("\n\n")[0])
    ap.add_argument("dir")
    ap.add_argument("--out", default=None)
    a = ap.parse_args(argv)
    try:
        for p in plot_all(a.dir, a.out):
            print(p)
    except InputError as e:
        print(f"rths.sweep_plot: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
