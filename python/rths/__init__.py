"""rths: real-time hybrid simulation of dampers, from Python.

The same engine as the ``rths`` command-line tool, with the same numbers::

    import rths
    r = rths.run("scenarios/building_mr_benchmark.toml", set={"control": "passive_on"})
    r.summary["peaks"]["drift_mm"]      # the dict summary.json holds
    r.signals["drift1"], r.units["drift1"]   # numpy float64 arrays and their units
    t = rths.table("scenarios/building_mr_benchmark.toml",
                   vary={"control": ["passive_off", "passive_on"], "setup": ["sim", "lehigh"]})
    print(t.text)                        # the Table 1 layout `rths table` prints

Functions: :func:`run` (``rths run``), :func:`table` (``rths table``), :func:`sweep`
(``rths sweep``), :func:`stability` (``rths stability --json``); submodules :mod:`rths.inverse`
(inverse damper models: load, evaluate, train) and :mod:`rths.plot` (the figures of ``rths plot``
for a run directory or a :class:`Result`, the Table-1/Table-5 layouts, the sweep maps).

The compiled part is the extension ``rths._core`` (pybind11, ``src/rths/python/module.cc``),
built by the CMake target ``rths_python`` into ``build/python/rths/`` beside copies of these
files: ``PYTHONPATH=build/python /usr/bin/python3``. Without it the plotting still works (``rths
plot`` runs ``python -m rths.plot`` from the source tree); the engine functions then raise
ImportError saying how to build it.

Long calls release the GIL, so other Python threads run meanwhile. Bad input raises
:class:`ConfigError` (a ValueError) with the CLI's one-line message, naming the file, the key and
the value; other failures raise RuntimeError. Ctrl-C stops a run as it stops the CLI (stop reason
``signal``) and then raises KeyboardInterrupt.
"""

from __future__ import annotations

import csv as _csv
import importlib
import json
import math
import numbers
import os
import tempfile
from dataclasses import dataclass
from collections.abc import Iterable, Mapping
from typing import Any, Callable

import numpy as np

__all__ = [
    "ConfigError", "Result", "Signal", "TableResult", "SweepResult", "run", "table", "sweep",
    "stability", "toml_value", "override_text", "overrides", "inverse", "plot", "version",
]


class ConfigError(ValueError):
    """Bad input: a scenario, sweep, model or specimen file, a key or a value. The message is the
    one line the CLI prints after ``rths: error:`` (it names the file, the key and the value)."""


try:
    _core = importlib.import_module(f"{__name__}._core")
except ImportError as _e:  # the plotting works without the compiled part
    _core = None
    _core_error: ImportError | None = _e
else:
    _core_error = None

version = _core.version if _core is not None else None


def _engine():
    if _core is None:
        raise ImportError(
            "rths._core (the compiled engine) is not importable: build the CMake target "
            "rths_python (cmake --build build --target rths_python) and put build/python on "
            f"PYTHONPATH, or install the package ({_core_error})") from _core_error
    return _core


def __getattr__(name: str):
    # Submodules imported on first use (rths.plot pulls in matplotlib and h5py).
    if name in ("plot", "sweep_plot", "inverse"):
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'rths' has no attribute '{name}'")


# --- overrides ------------------------------------------------------------------------------

def toml_value(value: Any) -> str:
    """The TOML text of a Python value, as ``--set key=VALUE`` takes it: bool → ``true``/``false``,
    int → ``4096``, float → ``0.25`` (shortest round trip; ``inf``, ``nan``), str → a quoted TOML
    string, list/tuple/numpy array → ``[a, b]``, dict → an inline table ``{ k = v }``."""
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        v = float(value)
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        text = repr(v)
        return text if any(c in text for c in ".eE") else text + ".0"
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, Mapping):
        return "{ " + ", ".join(f"{_toml_key(k)} = {toml_value(v)}" for k, v in value.items()) + " }"
    raise TypeError(f"cannot write {type(value).__name__} {value!r} as a TOML value "
                    "(bool, int, float, str, list, dict)")


def _toml_key(k: str) -> str:
    k = str(k)
    return k if k and all(c.isalnum() or c in "_-" for c in k) else json.dumps(k)


def override_text(key: str, value: Any) -> str:
    """The ``--set`` assignment for one key: ``override_text("rate_hz", 4096)`` → ``rate_hz=4096``,
    ``override_text("control", "passive_on")`` → ``control="passive_on"``."""
    if not isinstance(key, str) or not key:
        raise TypeError(f"override key must be a non-empty str, got {key!r}")
    return f"{key}={toml_value(value)}"


def overrides(set: Mapping[str, Any] | Iterable[str] | None) -> list[str]:  # noqa: A002
    """The ``--set`` texts of ``set``: a dict key → Python value (see :func:`toml_value`), or
    already-written ``"key=value"`` strings (passed as they are), or None (no overrides)."""
    if set is None:
        return []
    if isinstance(set, Mapping):
        return [override_text(k, v) for k, v in set.items()]
    if isinstance(set, str):
        return [set]
    out = []
    for item in set:
        if not isinstance(item, str):
            raise TypeError(f"set: expected a dict or 'key=value' strings, got {item!r}")
        out.append(item)
    return out


# --- run ------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Signal:
    """One recorded channel: its name, SI unit, description and samples (numpy float64)."""

    name: str
    unit: str
    description: str
    data: np.ndarray

    def __len__(self) -> int:
        return len(self.data)


class Result:
    """What one run gives (``rths run``).

    * ``summary``: the dict summary.json holds (``json.load`` of the file gives the same);
    * ``signals``: channel name → numpy float64 array (``t`` is the time in s), every channel
      the run recorded, all of one length (``summary["recording"]["samples"]`` for hybrid tests);
    * ``units``, ``descriptions``: channel name → str;
    * ``signal(name)``: a :class:`Signal`;
    * ``exit_code``: 0 completed, 3 the test stopped abnormally (``summary["stop"]["reason"]``);
    * ``files``: what was written (summary.json first) when ``out`` was given, else empty;
    * ``messages``: notes the run printed (e.g. real-time privileges it could not get);
    * ``scenario``, ``rate_hz``: the scenario's name and the recording's sample rate;
    * ``groups``: further recordings, group → channel name → :class:`Signal` (realtime and lab
      runs: ``groups["realtime"]``, the executive's per-step wake-up latency, compute time and
      period jitter in µs, as signals.h5 ``/realtime``).

    ``rths.plot.plot(result, out_dir)`` and the other functions of :mod:`rths.plot` draw it
    without files (``result.to_run()`` is the adapter they use).
    """

    def __init__(self, raw: dict):
        self.summary: dict = raw["summary"]
        self.exit_code: int = int(raw["exit_code"])
        self.files: list[str] = list(raw["files"])
        self.messages: list[str] = list(raw["messages"])
        self.scenario: str = raw["scenario"]
        self.rate_hz: float = float(raw["rate_hz"])
        self.attributes: dict = dict(raw["attributes"])
        self.signals: dict[str, np.ndarray] = {}
        self.units: dict[str, str] = {}
        self.descriptions: dict[str, str] = {}
        for name, unit, desc, data in raw["channels"]:
            self.signals[name] = data
            self.units[name] = unit
            self.descriptions[name] = desc
        self.groups: dict[str, dict[str, Signal]] = {
            g: {name: Signal(name, unit, desc, data) for name, unit, desc, data in chans}
            for g, chans in raw.get("groups", {}).items()}

    @property
    def out(self) -> str | None:
        """The run directory when files were written."""
        return os.path.dirname(self.files[0]) if self.files else None

    @property
    def stop_reason(self) -> str:
        return self.summary.get("stop", {}).get("reason", "")

    @property
    def peaks(self) -> dict:
        """``summary["peaks"]``."""
        return self.summary.get("peaks", {})

    def signal(self, name: str) -> Signal:
        """The channel ``name`` with its unit and description; KeyError lists the channels."""
        if name not in self.signals:
            raise KeyError(f"no channel '{name}' in this run (channels: {', '.join(self.signals)})")
        return Signal(name, self.units[name], self.descriptions[name], self.signals[name])

    def to_run(self):
        """The :class:`rths.plot.Run` of this result (for the figure functions of rths.plot)."""
        from . import plot as _plot
        return _plot.run_from_result(self)

    def __repr__(self) -> str:
        return (f"<rths.Result {self.scenario}: {self.stop_reason or '?'}, {len(self.signals)} channels"
                f" x {len(next(iter(self.signals.values()))) if self.signals else 0} samples>")


def run(path: str | os.PathLike, set: Mapping[str, Any] | Iterable[str] | None = None,  # noqa: A002
        mode: str = "virtual", out: str | os.PathLike | None = None, csv: bool = False,
        lab: str | None = None, progress: Callable[[float], Any] | None = None, *,
        rt_priority: int = 80, rt_cpu: int = -1, overrun_abort: int = 10) -> Result:
    """Runs one scenario, as ``rths run PATH --set ... --mode MODE [--out OUT] [--csv]``.

    ``set``: overrides, a dict key → value (bool/int/float/str/list/dict, written as TOML by
    :func:`toml_value`; strings quoted) or ``"key=value"`` strings. ``mode``: ``"virtual"`` (as
    fast as possible), ``"realtime"`` (paced by the clock; ``summary["realtime"]`` holds the
    timing figures) or ``"lab"`` (against an ``rths lab --listen`` rig at ``lab="HOST:PORT"``).
    ``out``: the run directory to write summary.json, signals.h5 (and signals.csv with ``csv``)
    into; None writes nothing. ``progress``: called with the fraction done (0..1) about 100 times.
    ``rt_priority``, ``rt_cpu``, ``overrun_abort``: as ``--rt-priority``, ``--rt-cpu``,
    ``--overrun-abort``. Releases the GIL while the test runs.

    Raises :class:`ConfigError` for bad input (the message names the file, key and value); a
    test that stops abnormally is not an error: see ``exit_code`` and ``summary["stop"]``."""
    if out is None and csv:
        raise ValueError("csv=True needs out= (the directory signals.csv is written to)")
    raw = _engine().run(os.fspath(path), overrides(set), str(mode), os.fspath(out) if out is not None else "",
                        bool(csv), lab or "", progress, int(rt_priority), int(rt_cpu), int(overrun_abort))
    return Result(raw)


# --- table ----------------------------------------------------------------------------------

class TableResult:
    """What ``rths table`` gives: ``rows`` (the list of dicts of table.json ``rows``: variant,
    label, control, line, peaks, stop, tracking, pct_vs_passive_on; for a rail_hil scenario:
    inverse, temperature_C, tracking, carbody), ``columns`` and ``lines`` (the Table 1 layout's
    control columns and setup lines), ``text`` (the printed table), ``csv`` (table.csv), ``json``
    (all of table.json), ``exit_code`` (3 when a variant stopped abnormally), ``out``."""

    def __init__(self, raw: dict, out: str | None):
        self.json: dict = raw["json"]
        self.rows: list[dict] = self.json.get("rows", [])
        self.columns: list[str] = self.json.get("columns", [])
        self.lines: list[str] = self.json.get("lines", [])
        self.kind: str = self.json.get("kind", "hybrid")
        self.text: str = raw["text"]
        self.csv: str = raw["csv"]
        self.exit_code: int = int(raw["exit_code"])
        self.out = out

    def row(self, **variant) -> dict:
        """The row whose variant has these values: ``t.row(control="passive_on", setup="sim")``."""
        want = {k: v if isinstance(v, str) else toml_value(v) for k, v in variant.items()}
        for r in self.rows:
            if all(r.get("variant", {}).get(k) == v for k, v in want.items()):
                return r
        raise KeyError(f"no row with {variant} (rows: {[r.get('label') for r in self.rows]})")

    def __str__(self) -> str:
        return self.text

    def __repr__(self) -> str:
        return f"<rths.TableResult {len(self.rows)} rows>"


def _vary_values(key: str, values) -> list[str]:
    if isinstance(values, (str, bytes)) or not isinstance(values, Iterable):
        values = [values]
    texts = [toml_value(v) for v in values]
    if not texts:
        raise ConfigError(f"vary: key '{key}' = []: needs at least one value")
    return texts


def table(path: str | os.PathLike, vary: Mapping[str, Iterable[Any]],
          set: Mapping[str, Any] | Iterable[str] | None = None,  # noqa: A002
          out: str | os.PathLike | None = None, signals: bool = False,
          progress: Callable[[str, float], Any] | None = None) -> TableResult:
    """Runs the cross product of the varied values, as ``rths table PATH --vary k=a,b ... --set
    ...``, and returns its rows and the printed layout (seed 002 Table 1: one column per control,
    one line per setup, % against passive_on; a rail_hil scenario gives the seed 003 Table 5
    layout). ``vary``: key → list of values (written as TOML like ``set``); the first key varies
    slowest. ``out``: writes table.csv, table.json, table.txt and each variant's summary.json
    (and signals.h5 with ``signals``) there. ``progress(label, fraction)``. Releases the GIL."""
    if not isinstance(vary, Mapping) or not vary:
        raise ValueError("table: vary must be a non-empty dict key → list of values")
    varies = [(str(k), _vary_values(str(k), v)) for k, v in vary.items()]
    if signals and out is None:
        raise ValueError("signals=True needs out= (where each variant's signals.h5 goes)")
    o = os.fspath(out) if out is not None else ""
    raw = _engine().table(os.fspath(path), varies, overrides(set), o, bool(signals), progress)
    return TableResult(raw, o or None)


# --- sweep ----------------------------------------------------------------------------------

class SweepResult:
    """What ``rths sweep`` gives: ``columns`` (column name of sweep.csv → numpy float64 array,
    one entry per grid point in grid order; nan where not computed), ``analysis`` (the dict of
    sweep.json: reference, counts, points O/S/N/R, sensitivity), ``stopped``, and ``dir`` (the
    directory holding sweep.csv, sweep.json and points.h5: ``out``, or a temporary directory
    removed with the result). ``rths.plot.sweep_maps(result)`` draws its maps."""

    def __init__(self, directory: str, analysis: dict, stopped: bool, tmp=None):
        self.dir = directory
        self.analysis = analysis
        self.stopped = stopped
        self._tmp = tmp
        with open(os.path.join(directory, "sweep.csv"), newline="", encoding="utf-8") as f:
            rows = list(_csv.reader(f))
        header, body = rows[0], rows[1:]
        self.columns: dict[str, np.ndarray] = {
            name: np.array([float(r[i]) for r in body], dtype=np.float64) for i, name in enumerate(header)}

    @property
    def axes(self) -> list[str]:
        """The grid axes' column names (the first columns)."""
        return [g["column"] for g in self.analysis.get("grid", [])]

    def grid(self, name: str) -> np.ndarray:
        """Column ``name`` reshaped to the grid (first axis slowest), for a two-axis sweep."""
        shape = [g["points"] for g in self.analysis["grid"]]
        return self.columns[name].reshape(shape)

    def __repr__(self) -> str:
        c = self.analysis.get("counts", {})
        return f"<rths.SweepResult {c.get('grid', '?')} points, {c.get('computed', '?')} computed>"


def sweep(path: str | os.PathLike, threads: int | None = None, out: str | os.PathLike | None = None,
          progress: Callable[[float], Any] | None = None) -> SweepResult:
    """Runs a sweep file over its grid, as ``rths sweep PATH [--threads N] [--out OUT]``
    (``threads`` None: all cores), and returns the sweep.csv columns and the sweep.json analysis.
    Without ``out`` the files go to a temporary directory that lives as long as the result.
    Releases the GIL."""
    tmp = None
    if out is None:
        tmp = tempfile.TemporaryDirectory(prefix="rths-sweep-")
        directory = tmp.name
    else:
        directory = os.fspath(out)
    n = 0 if threads is None else int(threads)
    if n < 0:
        raise ValueError(f"threads = {threads}: must be >= 1 (None: all cores)")
    raw = _engine().sweep(os.fspath(path), n, directory, progress)
    return SweepResult(directory, raw["json"], bool(raw["stopped"]), tmp)


# --- stability ------------------------------------------------------------------------------

def stability(path: str | os.PathLike) -> dict:
    """The critical delay of a linear delay system, as ``rths stability PATH --json``: a TOML
    file with a [dde] table, or a rotor-blade scenario (docs/stability.md). Releases the GIL."""
    return _engine().stability(os.fspath(path))
