"""Shared set-up of the rths module tests: the package from the build tree (PYTHONPATH=build/python,
set by ctest), the CLI they compare against (RTHS_CLI), the source tree (RTHS_SOURCE_DIR)."""

import os
import subprocess

import pytest

SOURCE_DIR = os.environ.get("RTHS_SOURCE_DIR") or os.path.dirname(
    os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CLI = os.environ.get("RTHS_CLI") or os.path.join(SOURCE_DIR, "build", "apps", "rths")
BUILDING = os.path.join(SOURCE_DIR, "scenarios", "building_mr_benchmark.toml")

# A short building benchmark on the seeded synthetic ground motion (no data files needed).
SHORT = {"excitation.source": "synthetic", "excitation.synthetic.duration_s": 1.0, "duration_s": 1.0}


def cli(*args, check=True):
    """Runs the rths CLI; returns the CompletedProcess (text)."""
    if not os.path.isfile(CLI):
        pytest.fail(f"{CLI}: the rths CLI is not built (set RTHS_CLI or build the target rths)")
    p = subprocess.run([CLI, *args], capture_output=True, text=True, timeout=300)
    if check and p.returncode != 0:
        pytest.fail(f"rths {' '.join(args)} exited {p.returncode}: {p.stderr}")
    return p


def sets(overrides):
    out = []
    for o in overrides:
        out += ["--set", o]
    return out


def without_timing(summary):
    """A summary without its wall-clock figures (the only part two runs do not share)."""
    s = dict(summary)
    s.pop("timing", None)
    return s
