"""`rths export --mat` and .mat ground motions end to end, checked with scipy.io and h5py.

The rths binary comes from the RTHS environment variable (set by ctest). The ground motion is
generated here, written as text and as .mat; the two runs must give the same summary, and the
exported .mat must hold exactly what signals.h5 holds.
"""
import json
import os
import subprocess

import h5py
import numpy as np
import pytest
import scipy.io

RTHS = os.environ.get("RTHS", "")
SRC = os.environ.get("RTHS_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", "..", ".."))
SCENARIO = os.path.join(SRC, "scenarios", "building_mr_benchmark.toml")
COMMON = ["--set", "control=passive_off", "--set", "duration_s=3", "--set", "rate_hz=512", "--quiet"]


def rths(*args):
    assert RTHS and os.path.exists(RTHS), "set RTHS to the rths binary (ctest does)"
    return subprocess.run([RTHS, *args], capture_output=True, text=True, timeout=60)


@pytest.fixture(scope="module")
def records(tmp_path_factory):
    d = tmp_path_factory.mktemp("records")
    dt = 0.01
    t = dt * np.arange(400)
    ag = 0.2 * np.sin(2 * np.pi * 1.2 * t) * np.exp(-0.2 * t)  # g
    np.savetxt(d / "gm.txt", np.column_stack([t, ag]), fmt="%.17g")
    scipy.io.savemat(d / "gm.mat", {"ag": ag.reshape(-1, 1), "t": t.reshape(-1, 1), "tab": np.column_stack([t, ag]),
                                    "three": np.zeros((4, 3)), "label": "synthetic"})
    (d / "not_a_mat.mat").write_text("0 0.1\n0.01 0.2\n")
    return d


def run(tmp_path, name, *sets):
    out = tmp_path / name
    r = rths("run", SCENARIO, *COMMON, *sets, "--out", str(out))
    assert r.returncode == 0, r.stderr
    return out, json.loads((out / "summary.json").read_text())


def test_mat_ground_motion_runs_like_the_text_record(tmp_path, records):
    _, text = run(tmp_path, "text", "--set", f"excitation.record={records / 'gm.txt'}",
                  "--set", "excitation.format=two_column")
    variants = [
        ["--set", "excitation.variable=ag", "--set", "excitation.dt_s=0.01"],
        ["--set", "excitation.variable=ag", "--set", "excitation.time_variable=t"],
        ["--set", "excitation.variable=tab"],
    ]
    for i, v in enumerate(variants):
        _, mat = run(tmp_path, f"mat{i}", "--set", f"excitation.record={records / 'gm.mat'}",
                     "--set", "excitation.format=mat", *v)
        assert mat["peaks"] == text["peaks"], v
        assert mat["peaks"]["damper_force_kN"] > 0


def test_export_mat_matches_signals_h5(tmp_path, records):
    out, summary = run(tmp_path, "run", "--set", f"excitation.record={records / 'gm.txt'}")
    r = rths("export", "--mat", str(out), "--out", str(tmp_path / "run.mat"))
    assert r.returncode == 0, r.stderr
    m = scipy.io.loadmat(tmp_path / "run.mat", struct_as_record=False, squeeze_me=False)
    with h5py.File(out / "signals.h5") as f:
        rate = float(f.attrs["rate_hz"])
        names = list(f["signals"].keys())
        n = None
        for c in names:
            data = f["signals"][c][()]
            n = len(data)
            assert m[c].shape == (n, 1), c  # rths channel names are valid MATLAB names
            assert np.array_equal(m[c][:, 0], data, equal_nan=True), c
            unit = f["signals"][c].attrs["unit"]
            unit = unit.decode() if isinstance(unit, bytes) else str(unit)
            got = m["units"][0, 0].__dict__[c]
            assert (str(got[0]) if got.size else "") == unit, c
    assert m["t"].shape == (n, 1)
    assert np.allclose(m["t"][:, 0], np.arange(n) / rate, rtol=0, atol=1e-12)
    peaks = m["summary"][0, 0].peaks[0, 0]
    drift = summary["peaks"]["drift_mm"]
    assert peaks.drift_mm.shape == (1, len(drift)) and np.array_equal(peaks.drift_mm[0], drift)
    assert str(m["summary"][0, 0].scenario[0]) == summary["scenario"]
    # Default name: DIR/<dir name>.mat
    r = rths("export", "--mat", str(out))
    assert r.returncode == 0 and (out / "run.mat").exists(), r.stderr


@pytest.mark.parametrize("sets,expected", [
    (["excitation.variable=accel"], "variable 'accel' (excitation.variable): no such variable; the file holds: ag (double 400x1)"),
    (["excitation.variable=three"], "variable 'three' (excitation.variable): is 4x3; expected an N×2 [t a] or an N×1 with dt"),
    (["excitation.variable=ag"], "is a 400x1 vector without a time step; expected an N×2 [t a] or an N×1 with dt"),
    (["excitation.variable=label", "excitation.dt_s=0.01"], "variable 'label' (excitation.variable): is of class char"),
])
def test_bad_mat_input_exits_2_with_the_reason(tmp_path, records, sets, expected):
    args = ["--set", f"excitation.record={records / 'gm.mat'}", "--set", "excitation.format=mat"]
    for s in sets:
        args += ["--set", s]
    r = rths("run", SCENARIO, *COMMON, *args, "--out", str(tmp_path / "x"))
    assert r.returncode == 2, r.stderr
    assert str(records / "gm.mat") in r.stderr and expected in r.stderr, r.stderr


def test_not_a_mat_file_and_export_errors_exit_2(tmp_path, records):
    r = rths("run", SCENARIO, *COMMON, "--set", f"excitation.record={records / 'not_a_mat.mat'}",
             "--set", "excitation.format=mat", "--set", "excitation.dt_s=0.01", "--out", str(tmp_path / "x"))
    assert r.returncode == 2 and f"{records / 'not_a_mat.mat'}: not a MATLAB .mat file" in r.stderr, r.stderr
    r = rths("export", "--mat", str(tmp_path / "nothing"))
    assert r.returncode == 2 and "not a run directory" in r.stderr, r.stderr
    (tmp_path / "empty").mkdir()
    r = rths("export", "--mat", str(tmp_path / "empty"))
    assert r.returncode == 2 and "signals.h5: no such file" in r.stderr, r.stderr


def test_characterization_imposes_a_mat_displacement_record(tmp_path):
    dt, A, f, c = 1e-3, 0.01, 2.0, 1000.0
    t = dt * np.arange(1501)
    scipy.io.savemat(tmp_path / "motion.mat", {"x": A * np.sin(2 * np.pi * f * t), "t": t})
    scen = tmp_path / "rec.toml"
    scen.write_text(f'name = "rec"\nkind = "characterization"\nrate_hz = 1000.0\n[motion]\ntype = "record"\n'
                    f'record = "{tmp_path / "motion.mat"}"\nvariable = "x"\ntime_variable = "t"\n'
                    '[damper]\nmodel = "linear_viscous"\nc_N_s_per_m = 1000.0\n')
    r = rths("run", str(scen), "--quiet", "--out", str(tmp_path / "out"))
    assert r.returncode == 0, r.stderr
    s = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert s["motion"]["type"] == "record" and s["motion"]["samples"] == 1501
    assert abs(s["duration_s"] - 1.5) < 1e-9
    # F = c v with v the slope of each interval: c A ω to O((ω dt)²).
    assert abs(s["peaks"]["damper_force_N"] - c * A * 2 * np.pi * f) < 1e-3 * c * A * 2 * np.pi * f
    with h5py.File(tmp_path / "out" / "signals.h5") as h:
        assert np.allclose(h["signals"]["xm"][()], A * np.sin(2 * np.pi * f * t), atol=1e-12)
    scen.write_text(scen.read_text().replace('variable = "x"', 'variable = "disp"'))
    r = rths("run", str(scen), "--quiet", "--out", str(tmp_path / "bad"))
    assert r.returncode == 2 and "variable 'disp'" in r.stderr and "the file holds: x (double 1x1501)" in r.stderr, r.stderr
