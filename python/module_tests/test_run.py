"""rths.run against the CLI (`rths run` writes summary.json and signals.h5) and against what the
signals themselves say (peaks, lengths, units), the override conversion, errors, modes and the GIL."""

import json
import math
import os
import threading
import time

import h5py
import numpy as np
import pytest

import rths
from conftest import BUILDING, SHORT, cli, sets, without_timing


def test_summary_equals_the_cli_summary_json_for_the_same_overrides(tmp_path):
    overrides = dict(SHORT, control="passive_off", setup="lehigh")
    r = rths.run(BUILDING, set=overrides, mode="virtual")
    cli("run", BUILDING, *sets(rths.overrides(overrides)), "--out", str(tmp_path / "cli"), "--quiet")
    with open(tmp_path / "cli" / "summary.json", encoding="utf-8") as f:
        expected = json.load(f)
    assert without_timing(r.summary) == without_timing(expected)
    assert r.summary["overrides"] == ['excitation.source="synthetic"', "excitation.synthetic.duration_s=1.0",
                                      "duration_s=1.0", 'control="passive_off"', 'setup="lehigh"']
    assert r.exit_code == 0 and r.files == []


def test_summary_is_what_its_own_summary_json_holds(tmp_path):
    r = rths.run(BUILDING, set=SHORT, out=tmp_path / "run", csv=True)
    assert r.files[0] == os.path.join(str(tmp_path / "run"), "summary.json")
    assert {os.path.basename(f) for f in r.files} == {"summary.json", "signals.h5", "signals.csv"}
    with open(r.files[0], encoding="utf-8") as f:
        assert r.summary == json.load(f)
    assert r.out == str(tmp_path / "run")


def test_signals_are_numpy_arrays_of_the_run_with_their_units(tmp_path):
    r = rths.run(BUILDING, set=dict(SHORT, rate_hz=2048), out=tmp_path)
    n = r.summary["recording"]["samples"]
    assert n == r.summary["steps"] + 1  # t = 0 and one sample per step
    assert r.summary["steps"] == 2048  # 1 s at 2048 Hz
    for name, v in r.signals.items():
        assert isinstance(v, np.ndarray) and v.dtype == np.float64 and v.shape == (n,), name
    assert np.allclose(np.diff(r.signals["t"]), 1 / 2048, rtol=0, atol=1e-12)
    assert (r.units["t"], r.units["x1"], r.units["fm"], r.units["aabs1"]) == ("s", "m", "N", "m/s^2")
    s = r.signal("drift1")
    assert (s.name, s.unit, len(s)) == ("drift1", "m", n) and s.description and s.data is r.signals["drift1"]
    with pytest.raises(KeyError, match="no channel 'nope'"):
        r.signal("nope")
    # The peaks of the summary are the peaks of the signals (mm, g, kN).
    p = r.peaks
    for i in (1, 2, 3):
        assert p["drift_mm"][i - 1] == pytest.approx(np.max(np.abs(r.signals[f"drift{i}"])) * 1e3, rel=1e-12)
        assert p["abs_accel_g"][i - 1] == pytest.approx(np.max(np.abs(r.signals[f"aabs{i}"])) / 9.80665, rel=1e-12)
    assert p["damper_force_kN"] == pytest.approx(np.max(np.abs(r.signals["fm"])) / 1e3, rel=1e-12)
    # The same samples and units as the signals.h5 the run wrote (read with h5py).
    with h5py.File(tmp_path / "signals.h5") as f:
        assert set(f["signals"]) == set(r.signals)
        for name, ds in f["signals"].items():
            np.testing.assert_array_equal(ds[()], r.signals[name])
            unit = ds.attrs["unit"]
            assert (unit.decode() if isinstance(unit, bytes) else str(unit)) == r.units[name]


@pytest.mark.parametrize("value, text", [
    (True, "true"), (False, "false"), (4096, "4096"), (np.int64(7), "7"), (0.25, "0.25"), (4096.0, "4096.0"),
    (1e-05, "1e-05"), (float("inf"), "inf"), ("passive_on", '"passive_on"'), ('a "q"', '"a \\"q\\""'),
    ([1, 2.5, "x"], '[1, 2.5, "x"]'), (np.array([0.5, 1.0]), "[0.5, 1.0]"), ({"a": 1, "b c": True}, '{ a = 1, "b c" = true }'),
])
def test_set_values_become_the_toml_text_of_the_cli_set(value, text):
    assert rths.toml_value(value) == text
    assert rths.override_text("k.x", value) == f"k.x={text}"


def test_set_values_reach_the_scenario_with_their_types():
    r = rths.run(BUILDING, set=dict(SHORT, control="passive_on", rate_hz=512, **{"damper.substeps": 2}))
    assert r.summary["rate_hz"] == 512 and r.summary["control"] == "passive_on"
    assert r.summary["test"]["damper_substeps"] == 2
    assert r.summary["steps"] == 512
    # "key=value" strings are passed as written (the CLI's bare-word rule applies).
    r2 = rths.run(BUILDING, set=rths.overrides(SHORT) + ["control=passive_off"])
    assert r2.summary["control"] == "passive_off" and r2.summary["overrides"][-1] == "control=passive_off"
    with pytest.raises(TypeError, match="TOML value"):
        rths.toml_value(object())


def test_a_bad_key_is_a_config_error_naming_the_file_and_key_like_the_cli(tmp_path):
    with pytest.raises(rths.ConfigError) as e:
        rths.run(BUILDING, set=dict(SHORT, no_such_key=1))
    assert isinstance(e.value, ValueError)
    msg = str(e.value)
    assert BUILDING in msg and "no_such_key" in msg and "\n" not in msg
    p = cli("run", BUILDING, *sets(rths.overrides(dict(SHORT, no_such_key=1))), "--quiet", "--out",
            str(tmp_path / "never"), check=False)
    assert p.returncode == 2
    assert p.stderr.strip() == f"rths: error: {msg}"


def test_a_bad_value_and_a_missing_file_are_config_errors():
    with pytest.raises(rths.ConfigError, match="control"):
        rths.run(BUILDING, set=dict(SHORT, control="no_such_controller"))
    with pytest.raises(rths.ConfigError, match="nope.toml"):
        rths.run("nope.toml")
    with pytest.raises(rths.ConfigError, match="unknown mode"):
        rths.run(BUILDING, set=SHORT, mode="turbo")


def test_realtime_mode_paces_the_run_and_reports_its_timing():
    t0 = time.monotonic()
    r = rths.run(BUILDING, set=dict(SHORT, duration_s=0.25), mode="realtime", rt_priority=0)
    wall = time.monotonic() - t0
    assert r.summary["mode"] == "realtime" and "realtime" in r.summary
    # The executive's per-step figures, one sample per step (signals.h5 /realtime).
    rt = r.groups["realtime"]
    assert rt["rt_compute_us"].unit == "us" and len(rt["rt_compute_us"]) == r.summary["realtime"]["compute_us"]["count"] > 0
    assert rt["rt_compute_us"].data.max() == pytest.approx(r.summary["realtime"]["compute_us"]["max"], rel=1e-9)
    assert r.summary["stop"]["reason"] == "completed"
    assert wall >= 0.24  # paced by the clock: 0.25 s of test take at least 0.25 s
    # The same numbers as the virtual run (docs/realtime.md: results equal the virtual run's).
    v = rths.run(BUILDING, set=dict(SHORT, duration_s=0.25))
    assert r.summary["peaks"] == v.summary["peaks"]


def test_progress_is_reported_from_zero_to_one():
    seen = []
    rths.run(BUILDING, set=SHORT, progress=seen.append)
    assert seen and seen[-1] == 1.0 and all(0 <= a <= b <= 1 for a, b in zip(seen, seen[1:]))
    assert len(seen) >= 50


def test_an_exception_in_progress_stops_the_run_and_is_raised():
    def boom(_):
        raise RuntimeError("stop here")
    with pytest.raises(RuntimeError, match="stop here"):
        rths.run(BUILDING, set=SHORT, progress=boom)


def test_a_python_thread_runs_while_a_run_computes():
    ticks = []
    stop = threading.Event()

    def counter():
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.002)

    # About a second of compute: the benchmark at 8192 Hz with the Lehigh transfer system.
    th = threading.Thread(target=counter)
    th.start()
    time.sleep(0.02)
    t0 = time.monotonic()
    r = rths.run(BUILDING, set=dict(SHORT, duration_s=20.0, **{"excitation.synthetic.duration_s": 20.0},
                                    rate_hz=8192, setup="lehigh"))
    t1 = time.monotonic()
    stop.set()
    th.join()
    during = [t for t in ticks if t0 < t < t1]
    assert r.exit_code == 0
    assert t1 - t0 > 0.2, "the run was too short to tell"
    # With the GIL held the thread would not tick at all while the run computes; how often it
    # ticks depends on the machine's load, so only that it ran is asserted (no rate).
    assert len(during) >= 3, (len(during), t1 - t0)


def test_plot_functions_write_pngs_from_a_result_without_files(tmp_path):
    import matplotlib.image as mpimg
    import rths.plot

    r = rths.run(BUILDING, set=dict(SHORT, setup="lehigh"))
    assert r.files == []
    written = rths.plot.plot(r, tmp_path / "all")
    names = {os.path.basename(p) for p in written}
    assert {"time_histories.png", "damper_loops.png", "synchronization.png"} <= names
    more = [rths.plot.time_histories(r, tmp_path / "th.png"), rths.plot.hysteresis_loops(r, tmp_path / "hl.png"),
            rths.plot.synchronization(r, tmp_path / "sy.png"),
            rths.plot.spectra(r, ["drift1", "x1"], tmp_path / "sp.png")]
    for p in written + more:
        img = mpimg.imread(p)
        assert img.ndim == 3 and img.shape[0] > 100 and img.shape[1] > 100, p
    run = r.to_run()
    assert "t" not in run.signals and len(run.t) == r.summary["recording"]["samples"]
    assert run.rate_hz == r.summary["rate_hz"]
    with pytest.raises(ValueError, match="out_dir"):
        rths.plot.plot(r)
    fig = rths.plot.spectra(r)
    assert fig is not None and math.isclose(fig.axes[0].get_xlim()[1], 60.0)


def test_ctrl_c_stops_a_run_and_raises_keyboard_interrupt():
    import signal

    # SIGINT from another thread while the main thread is in the engine (GIL released): the next
    # progress report sees it, the run stops (reason "signal") and KeyboardInterrupt is raised.
    long = dict(SHORT, duration_s=60.0, **{"excitation.synthetic.duration_s": 60.0}, rate_hz=8192)
    timer = threading.Timer(0.05, lambda: os.kill(os.getpid(), signal.SIGINT))
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        t0 = time.monotonic()
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            rths.run(BUILDING, set=long)
        interrupted = time.monotonic() - t0
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, old)
    t0 = time.monotonic()
    rths.run(BUILDING, set=dict(long, duration_s=6.0, **{"excitation.synthetic.duration_s": 6.0}))
    tenth = time.monotonic() - t0
    assert interrupted < 5 * tenth, (interrupted, tenth)  # far less than the 60 s test's ~10 x tenth


# Every looped kind runs through rths.run like the building: seed 000's rotor RTDS test and
# seed 003's rail HIL test (short runs), with the CLI's summary and the kind's own channels.
@pytest.mark.parametrize("scenario,overrides,channels", [
    ("rotor_lag_damper_rtds.toml", {"duration_s": 1.5, "identification.duration_s": 5}, ("z", "x", "F_meas", "gamma")),
    ("rail_mr_hil.toml", {"duration_s": 2, "settle_s": 1}, ("d_target", "d", "f_measured", "f_desired")),
])
def test_rotor_and_rail_kinds_run_through_the_module_as_on_the_cli(tmp_path, scenario, overrides, channels):
    path = os.path.join(os.path.dirname(BUILDING), scenario)
    r = rths.run(path, set=overrides)
    cli("run", path, *sets(rths.overrides(overrides)), "--out", str(tmp_path / "cli"), "--quiet")
    with open(tmp_path / "cli" / "summary.json", encoding="utf-8") as f:
        expected = json.load(f)
    drop = ("timing", "overrides")
    assert {k: v for k, v in r.summary.items() if k not in drop} == {k: v for k, v in expected.items() if k not in drop}
    n = len(r.signals["t"])
    assert n == round(r.summary["stop"]["time_s"] * r.summary["rate_hz"]) + 1  # t = 0 and one per step
    for c in channels:
        assert r.signals[c].shape == (n,), c
