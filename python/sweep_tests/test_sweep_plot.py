"""Tests of rths.sweep_plot on a synthetic sweep directory in the layout `rths sweep` writes."""

import json
import os
import subprocess
import sys

import h5py
import matplotlib

matplotlib.use("Agg")

import matplotlib.image as mpimg  # noqa: E402
import numpy as np  # noqa: E402

PYTHON_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, PYTHON_DIR)

from rths import sweep_plot  # noqa: E402

COLS = ["p1", "p2", "feasible", "J_XY", "F_peak", "F_X", "F_Y", "F_Z", "M_X", "M_Y", "M_Z",
        "converged", "revolutions", "residual", "min_opening", "J_XY_abs_N", "F_peak_abs_N"]


def write_sweep(d, n=9):
    v = np.linspace(-1, 1, n)
    rows = []
    for a in v:
        for b in v:
            feas = 1 - np.hypot(a, b) >= 0.12
            j = 1 + 2 * a + 0.5 * b + (a * a + b * b)  # a known function of (p1, p2)
            f = 1 + a * a + 3 * b * b
            vals = [j, f, 1, 1, 1, 1, 1, 1 + a] if feas else [np.nan] * 8
            rows.append([a, b, int(feas)] + vals + [int(feas), 9, 1e-5, 0.5, 1000 * j, 5e4 * f])
    with open(os.path.join(d, "sweep.csv"), "w") as fh:
        fh.write(",".join(COLS) + "\n")
        for r in rows:
            fh.write(",".join("nan" if (isinstance(x, float) and np.isnan(x)) else repr(x) for x in r) + "\n")
    meta = {"grid": [{"key": "semi_active.p1"}, {"key": "semi_active.p2"}], "peak_force_bound": 1.14,
            "points": {"N": {"values": {"semi_active.p1": 0.0, "semi_active.p2": 0.0}},
                       "O": {"values": {"semi_active.p1": -0.5, "semi_active.p2": -0.25}}, "S": None, "R": None},
            "sensitivity": {"tangent_plane_normalized": {"at": [0, 0], "value": 1, "slope": [2.0, 0.5]}}}
    with open(os.path.join(d, "sweep.json"), "w") as fh:
        json.dump(meta, fh)
    psi = np.arange(360.0)
    with h5py.File(os.path.join(d, "points.h5"), "w") as f:
        g = f.create_group("signals")
        g["psi_deg"] = psi
        for p in ("O", "N"):
            for q in ("F_D", "v_P", "x_V"):
                g[f"{p}_{q}"] = np.sin(np.radians(psi))
    return v


def test_grid_of_places_each_row_at_its_axes(tmp_path):
    v = write_sweep(str(tmp_path))
    data, _ = sweep_plot.read_sweep(str(tmp_path))
    x, y, z = sweep_plot.grid_of(data, "J_XY")
    assert np.allclose(x, v) and np.allclose(y, v)
    X, Y = np.meshgrid(x, y)
    expected = 1 + 2 * X + 0.5 * Y + X * X + Y * Y
    feas = 1 - np.hypot(X, Y) >= 0.12
    assert np.allclose(z[feas], expected[feas])
    assert np.all(np.isnan(z[~feas]))


def test_writes_the_four_figures(tmp_path):
    write_sweep(str(tmp_path))
    out = tmp_path / "png"
    written = sweep_plot.plot_all(str(tmp_path), str(out))
    names = sorted(os.path.basename(p) for p in written)
    assert names == ["sweep_fpeak.png", "sweep_hub_loads.png", "sweep_jxy.png", "sweep_points.png"]
    for p in written:
        img = mpimg.imread(p)
        assert img.shape[0] > 200 and img.shape[1] > 200
        assert img.std() > 0.01  # not blank


def test_missing_table_is_exit_2(tmp_path):
    env = dict(os.environ, PYTHONPATH=PYTHON_DIR)
    r = subprocess.run([sys.executable, "-m", "rths.sweep_plot", str(tmp_path)], env=env,
                       capture_output=True, text=True)
    assert r.returncode == 2
    assert "sweep.csv" in r.stderr
