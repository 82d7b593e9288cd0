"""rths.inverse: the inverse damper models of seed 003 (look-up table and TF-BPNN).

::

    import rths.inverse
    m = rths.inverse.load("data/inverse/tf_bpnn.json", dt=1e-3)
    i_cmd = m.current(f_desired=800.0, i_measured=0.4, f_measured=700.0, velocity=0.05)

:func:`load` reads a model file (``rths.inverse.tf_bpnn`` or ``rths.inverse.lookup_table``,
src/rths/inverse/model_file.h) for a loop step ``dt``; the model keeps its state (the TF-BPNN's
transfer-function filter) between calls, one call per loop step, as in a test. A bad file raises
:class:`rths.ConfigError` naming the file and the key.

:func:`train_tf_bpnn` and :func:`build_lookup_table` build the models from a specimen file (a
``rate_hz`` and a [damper] table, e.g. ``data/inverse/specimen_seed003_tanh.toml``), as the
``train_tf_bpnn`` program does; the seed's budget is 200 epochs on 2000 rows, a few minutes, and
small budgets (``epochs=2, rows=200``) take about a second.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping
from typing import Any, Callable

import numpy as np

from . import _engine, overrides

__all__ = ["InverseModel", "load", "train_tf_bpnn", "build_lookup_table"]


def load(path: str | os.PathLike, dt: float = 1e-3):
    """The inverse model in ``path`` configured for loop step ``dt`` (s), an :class:`InverseModel`
    with ``current(f_desired, i_measured, f_measured, velocity)`` → A, ``currents(...)`` over
    arrays, ``reset()``, ``name`` (``"lookup"`` or ``"tf_bpnn"``), ``i_min``, ``i_max``."""
    return _engine().InverseModel(os.fspath(path), float(dt))


def __getattr__(name: str):
    if name == "InverseModel":
        return _engine().InverseModel
    raise AttributeError(f"module 'rths.inverse' has no attribute '{name}'")


def train_tf_bpnn(specimen: str | os.PathLike, out: str | os.PathLike,
                  set: Mapping[str, Any] | Iterable[str] | None = None,  # noqa: A002
                  epochs: int = 200, rows: int = 2000, seed: int = 1, primary_hidden: int = 60,
                  secondary_hidden: int = 120, h_time_constant: float = 0.00956, h_delay: float = 0.005,
                  progress: Callable[[str, int, float, float], Any] | None = None) -> dict:
    """Generates the seed-003 dataset on the specimen and trains the TF-BPNN (primary network and
    the F_max/F_min networks, LM with Bayesian regularization), writing the model file ``out``.
    Options as ``train_tf_bpnn --epochs --rows --seed --primary-hidden --secondary-hidden
    --h-time-constant --h-delay --set``. ``progress(network, epoch, train_mse, gamma)`` after each
    epoch. Returns ``{"path", "description", "metrics"}`` (metrics: train/test rows and MSEs,
    effective parameters γ, as in seed 003 Table 4). Deterministic for given options. Releases
    the GIL."""
    return _engine().train_tf_bpnn(os.fspath(specimen), os.fspath(out), overrides(set), int(epochs), int(rows),
                                   int(seed), int(primary_hidden), int(secondary_hidden), float(h_time_constant),
                                   float(h_delay), progress)


def build_lookup_table(specimen: str | os.PathLike, out: str | os.PathLike,
                       set: Mapping[str, Any] | Iterable[str] | None = None,  # noqa: A002
                       speeds: Iterable[float] | None = None, currents: Iterable[float] | None = None,
                       min_amplitude: float = 0.0, frequency_hz: float = 1.0, cycles: int = 3) -> dict:
    """Characterizes the specimen's steady force at the velocity magnitudes ``speeds`` (m/s)
    and currents ``currents`` (A) with triangular runs (defaults as ``train_tf_bpnn``: 8 speeds
    0.002–0.12 m/s, 11 currents 0–1 A), writing the look-up table file ``out``.
    ``min_amplitude`` (m): smallest characterization amplitude (slower speeds run at a lower
    frequency). Returns ``{"path", "velocity_m_s", "current_A", "force_N"}`` (force rows =
    velocity, numpy arrays). Releases the GIL."""
    sp = None if speeds is None else [float(v) for v in np.asarray(list(speeds), dtype=float)]
    cu = None if currents is None else [float(v) for v in np.asarray(list(currents), dtype=float)]
    return _engine().build_lookup_table(os.fspath(specimen), os.fspath(out), overrides(set), sp, cu,
                                        float(min_amplitude), float(frequency_hz), int(cycles))
