"""`cmake --install` puts a working package (extension and Python files) into the site directory."""

import os
import shutil
import subprocess
import sys

import pytest


def test_installed_package_imports_and_runs(tmp_path):
    build = os.environ.get("RTHS_BINARY_DIR")
    if not build:
        pytest.fail("RTHS_BINARY_DIR is not set (ctest sets it to the build directory)")
    cmake = shutil.which("cmake")
    assert cmake, "cmake not on PATH"
    p = subprocess.run([cmake, "--install", build, "--prefix", str(tmp_path)], capture_output=True, text=True,
                       timeout=120)
    assert p.returncode == 0, p.stderr
    site = tmp_path / "lib" / f"python{sys.version_info.major}.{sys.version_info.minor}" / "dist-packages"
    names = set(os.listdir(site / "rths"))
    assert {"__init__.py", "plot.py", "sweep_plot.py", "inverse.py"} <= names
    assert any(n.startswith("_core.") and n.endswith(".so") for n in names), names
    code = ("import rths, rths.inverse, rths.plot; assert rths.__file__.startswith(%r); "
            "print(rths.toml_value(4096), rths.version)" % str(site))
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    q = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, env=env, timeout=60)
    assert q.returncode == 0, q.stderr
    assert q.stdout.split()[0] == "4096"
