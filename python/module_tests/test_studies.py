"""rths.table, rths.sweep and rths.stability against the CLI and against analytic values."""

import json
import math
import os

import numpy as np
import pytest

import rths
from conftest import BUILDING, SHORT, SOURCE_DIR, cli, sets


def test_table_equals_the_cli_table_json(tmp_path):
    vary = {"control": ["passive_off", "passive_on", "clipped_optimal_bang_bang"], "setup": ["sim", "lehigh"]}
    t = rths.table(BUILDING, vary=vary, set=SHORT)
    cli("table", BUILDING, "--vary", "control=passive_off,passive_on,clipped_optimal_bang_bang",
        "--vary", "setup=sim,lehigh", *sets(rths.overrides(SHORT)), "--out", str(tmp_path), "--quiet")
    with open(tmp_path / "table.json", encoding="utf-8") as f:
        expected = json.load(f)
    assert t.rows == expected["rows"]
    assert t.columns == expected["columns"] == ["passive_off", "passive_on", "clipped_optimal_bang_bang"]
    assert t.lines == ["sim", "lehigh"]
    with open(tmp_path / "table.txt", encoding="utf-8") as f:
        assert t.text == f.read()
    with open(tmp_path / "table.csv", encoding="utf-8") as f:
        assert t.csv == f.read()
    # The % against passive_on is the ratio of the two rows' peaks (seed 002 Table 1).
    co, po = t.row(control="clipped_optimal_bang_bang", setup="lehigh"), t.row(control="passive_on", setup="lehigh")
    assert co["pct_vs_passive_on"]["drift 1 [mm]"] == pytest.approx(
        100 * (co["peaks"]["drift_mm"][0] - po["peaks"]["drift_mm"][0]) / po["peaks"]["drift_mm"][0], rel=1e-12)
    assert t.exit_code == 0 and str(t) == t.text


def test_table_rows_equal_single_runs_and_plot_as_table1(tmp_path):
    import matplotlib.image as mpimg
    import rths.plot

    t = rths.table(BUILDING, vary={"control": ["passive_off", "passive_on"]}, set=dict(SHORT, setup="lehigh"),
                   out=tmp_path / "t")
    r = rths.run(BUILDING, set=dict(SHORT, setup="lehigh", control="passive_off"))
    assert t.row(control="passive_off")["peaks"] == r.summary["peaks"]
    assert os.path.isfile(tmp_path / "t" / "control-passive_off" / "summary.json")
    for src in (t, tmp_path / "t"):
        p = rths.plot.table1(src, tmp_path / "table1.png")
        assert mpimg.imread(p).shape[0] > 100
    with pytest.raises(rths.ConfigError, match="no_such"):
        rths.table(BUILDING, vary={"control": ["passive_on"]}, set=dict(SHORT, no_such=1))


def write_sweep(d):
    rotor = d / "rotor.toml"
    rotor.write_text(
        'kind = "rotor_steady_state"\n[blade]\nfile = "' + os.path.join(SOURCE_DIR, "data/rotor/blade_5b_3p5hz.toml")
        + '"\n[coupling]\nrotor_steps_per_rev = 60\ndamper_substeps = 10\nperiodicity_threshold = 1e-3\n'
        '[damper]\nmodel = "hydraulic_semi_active"\n')
    sweep = d / "sweep.toml"
    sweep.write_text('scenario = "rotor.toml"\n[grid]\n'
                     '"semi_active.p1" = { from = -0.7, to = 0.7, points = 3 }\n'
                     '"semi_active.p2" = { from = -0.7, to = 0.7, points = 3 }\n'
                     '[reference]\n"semi_active.p1" = 0.0\n"semi_active.p2" = 0.0\n')
    return str(sweep)


def test_sweep_on_a_tiny_grid_equals_the_cli_sweep_csv(tmp_path):
    path = write_sweep(tmp_path)
    s = rths.sweep(path, threads=2)
    cli("sweep", path, "--out", str(tmp_path / "cli"), "--threads", "1", "--quiet", "--no-plots")
    with open(tmp_path / "cli" / "sweep.csv", encoding="utf-8") as f:
        header = f.readline().strip().split(",")
        rows = [[float(x) for x in line.strip().split(",")] for line in f]
    assert list(s.columns) == header and s.axes == ["p1", "p2"]
    for i, name in enumerate(header):
        np.testing.assert_array_equal(s.columns[name], np.array([r[i] for r in rows]), err_msg=name)
    # Grid order: the first axis slowest; the reference N = (0, 0) normalizes to 1.
    assert list(s.columns["p1"]) == [-0.7] * 3 + [0.0] * 3 + [0.7] * 3
    centre = (s.columns["p1"] == 0) & (s.columns["p2"] == 0)
    assert s.columns["J_XY"][centre][0] == pytest.approx(1.0, abs=1e-9)
    assert s.grid("J_XY").shape == (3, 3)
    assert s.analysis["counts"]["grid"] == 9 and s.analysis["points"]["N"] is not None
    (tmp_path / "bad.toml").write_text('scenario = "rotor.toml"\n[grid]\n'
                                       '"semi_active.p1" = { from = 1.0, to = -1.0, points = 3 }\n')
    with pytest.raises(rths.ConfigError, match=r"bad\.toml: key 'grid\.\"semi_active\.p1\"\.to' = -1"):
        rths.sweep(str(tmp_path / "bad.toml"))


def test_sweep_maps_of_a_sweep_result(tmp_path):
    import matplotlib.image as mpimg
    import rths.plot

    s = rths.sweep(write_sweep(tmp_path), threads=2)
    written = rths.plot.sweep_maps(s, tmp_path / "maps")
    assert {os.path.basename(p) for p in written} >= {"sweep_jxy.png", "sweep_fpeak.png", "sweep_hub_loads.png"}
    for p in written:
        assert mpimg.imread(p).shape[0] > 100


def test_stability_of_a_one_dof_delay_system_is_the_analytic_critical_delay(tmp_path):
    # x'' + w0^2 x + c x'(t - tau) = 0: at s = i w, cos(w tau) = 0 and w^2 - c w - w0^2 = 0, so the
    # first crossing is w = (c + sqrt(c^2 + 4 w0^2)) / 2 at tau_c = pi / (2 w).
    w0, c = 10.0, 2.0
    f = tmp_path / "dde.toml"
    f.write_text(f"[dde]\nM = [[1.0]]\nK = [[{w0 * w0}]]\nCd = [[{c}]]\n")
    j = rths.stability(f)
    w = (c + math.sqrt(c * c + 4 * w0 * w0)) / 2
    assert j["crossing_frequency_rad_s"] == pytest.approx(w, rel=1e-6)
    assert j["critical_delay_s"] == pytest.approx(math.pi / (2 * w), rel=1e-6)
    assert j == json.loads(cli("stability", str(f), "--json").stdout)
    f.write_text("[dde]\nM = [[1.0]]\n")
    with pytest.raises(rths.ConfigError, match="K"):
        rths.stability(f)


def test_stability_of_a_rotor_scenario_equals_the_cli(tmp_path):
    # The rotor blade with the specimen damper linearized as two slopes (docs/stability.md); the
    # spectral verification is left out to keep the test short.
    path = tmp_path / "rotor.toml"
    path.write_text('kind = "rotor_rtds"\n[blade]\nfile = "' + os.path.join(SOURCE_DIR, "data/rotor/blade_5b_3p5hz.toml")
                    + '"\n[damper]\nmodel = "hydraulic_semi_active"\n[stability]\nverify = false\n')
    j = rths.stability(path)
    assert j == json.loads(cli("stability", str(path), "--json").stdout)
    assert j["critical_delay_s"] > 0 and j["limiting_slope"] in ("c1", "c2")
