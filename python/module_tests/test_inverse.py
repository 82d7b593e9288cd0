"""rths.inverse: the committed model files evaluated against their equations (seed 003 Eq. 18, the
bilinear look-up inversion) computed here from the files' own numbers, bad files, and training."""

import json
import os

import numpy as np
import pytest

import rths
import rths.inverse
from conftest import SOURCE_DIR

INVERSE = os.path.join(SOURCE_DIR, "data", "inverse")


def test_lookup_table_inverts_its_grid_exactly():
    path = os.path.join(INVERSE, "lookup_table.json")
    with open(path, encoding="utf-8") as f:
        d = json.load(f)
    v, cur, force = np.array(d["velocity_m_s"]), np.array(d["current_A"]), np.array(d["force_N"])
    m = rths.inverse.load(path, dt=1e-3)
    assert m.name == "lookup" and (m.i_min, m.i_max) == (cur[0], cur[-1])
    j = int(np.argmax(v > 0)) + 1  # a positive grid velocity
    for k in range(len(cur) - 1):
        # Halfway between two nodal forces of the row: halfway between their currents.
        fd = 0.5 * (force[j, k] + force[j, k + 1])
        assert m.current(fd, 0.0, fd, v[j]) == pytest.approx(0.5 * (cur[k] + cur[k + 1]), abs=1e-12)
    # More than the damper gives at this velocity: I_max; the sign it cannot give: I_min.
    assert m.current(2 * force[j, -1], 0.0, 0.0, v[j]) == cur[-1]
    assert m.current(-abs(force[j, -1]), 0.0, 0.0, v[j]) == cur[0]
    out = m.currents(np.full(3, force[j, 0]), np.zeros(3), np.zeros(3), np.full(3, v[j]))
    assert out.dtype == np.float64 and np.allclose(out, cur[0])


def mlp(net, x):
    """seed 003 Table 4 network with mapminmax scaling (src/rths/inverse/mlp.h)."""
    lo, hi = np.array(net["input_min"]), np.array(net["input_max"])
    xs = -1 + 2 * (np.asarray(x, float) - lo) / (hi - lo)
    a = np.array(net["w1"]) @ xs + np.array(net["b1"])
    y = np.array(net["w2"]) @ (1 / (1 + np.exp(-a))) + net["b2"]
    return net["output_min"] + (y + 1) * (net["output_max"] - net["output_min"]) / 2


def test_tf_bpnn_held_inputs_give_equation_18_on_its_networks():
    path = os.path.join(INVERSE, "tf_bpnn.json")
    with open(path, encoding="utf-8") as f:
        d = json.load(f)
    i_min, i_max = d["current_range_A"]
    checked = set()
    for fd, im, fm in [(300.0, 0.4, 250.0), (600.0, 0.6, 500.0), (900.0, 0.2, 400.0), (50.0, 0.5, 600.0),
                       (-400.0, 0.5, -350.0), (400.0, 0.5, -350.0)]:
        m = rths.inverse.load(path, dt=1e-3)
        # H(s) has unit gain: after 0.3 s (> delay + 20 T) of a held current, i_H = i_m.
        for _ in range(300):
            i = m.current(fd, im, fm, 0.0)
        f_max, f_min = mlp(d["f_max"], [im, fm]), mlp(d["f_min"], [im, fm])
        hi, lo = max(abs(f_max), abs(f_min)), min(abs(f_max), abs(f_min))
        if fm * fd <= 0:
            expect, branch = i_min, "sign"
        elif abs(fd) > hi:
            expect, branch = i_max, "above"
        elif abs(fd) < lo:
            expect, branch = i_min, "below"
        else:
            expect, branch = float(np.clip(mlp(d["primary"], [fd, im, fm]), i_min, i_max)), "network"
        checked.add(branch)
        assert i == pytest.approx(expect, abs=1e-9), (fd, im, fm, branch)
    assert "network" in checked and "sign" in checked


def test_a_corrupt_or_foreign_model_file_is_a_config_error_naming_the_file(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{ not json")
    with pytest.raises(rths.ConfigError) as e:
        rths.inverse.load(bad)
    assert str(bad) in str(e.value)
    with open(os.path.join(INVERSE, "tf_bpnn.json"), encoding="utf-8") as f:
        d = json.load(f)
    d["primary"]["w1"][3][1] = None  # a NaN as written
    (tmp_path / "nan.json").write_text(json.dumps(d))
    with pytest.raises(rths.ConfigError, match=r"primary\.w1\[3\]\[1\]"):
        rths.inverse.load(tmp_path / "nan.json")
    with pytest.raises(rths.ConfigError, match="dt"):
        rths.inverse.load(os.path.join(INVERSE, "tf_bpnn.json"), dt=0.0)


def test_training_on_a_small_budget_writes_loadable_models(tmp_path):
    specimen = os.path.join(INVERSE, "specimen_seed003_tanh.toml")
    epochs = []
    r = rths.inverse.train_tf_bpnn(specimen, tmp_path / "tf.json", epochs=2, rows=200,
                                   progress=lambda name, e, mse, g: epochs.append((name, e)))
    assert r["metrics"]["train_rows"] == 160 and r["metrics"]["test_rows"] == 40  # 80 / 20 %
    assert epochs and {e for _, e in epochs} <= {1, 2}
    m = rths.inverse.load(r["path"])
    assert m.name == "tf_bpnn" and m.i_min <= m.current(500.0, 0.5, 400.0, 0.05) <= m.i_max
    t = rths.inverse.build_lookup_table(specimen, tmp_path / "lut.json", speeds=[0.01, 0.05], currents=[0, 0.5, 1])
    assert list(t["current_A"]) == [0, 0.5, 1]
    assert list(t["velocity_m_s"]) == pytest.approx([-0.05, -0.01, 0.01, 0.05])
    f = t["force_N"]
    assert f.shape == (4, 3) and np.all(np.diff(f[2:], axis=1) >= 0) and np.all(np.diff(f[:2], axis=1) <= 0)
    lut = rths.inverse.load(t["path"])
    assert lut.current(0.5 * (f[3, 0] + f[3, 1]), 0, 0, 0.05) == pytest.approx(0.25, abs=1e-12)
    with pytest.raises(rths.ConfigError, match="speeds|velocity"):
        rths.inverse.build_lookup_table(specimen, tmp_path / "x.json", speeds=[-1.0], currents=[0, 1])
