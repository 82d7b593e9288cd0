"""docs/tutorial.py runs end to end on its short settings and writes what it says."""

import os
import subprocess
import sys

from conftest import SOURCE_DIR


def test_tutorial_runs_on_short_settings(tmp_path):
    script = os.path.join(SOURCE_DIR, "docs", "tutorial.py")
    p = subprocess.run([sys.executable, script, str(tmp_path), "--quick"], capture_output=True, text=True,
                       timeout=300, env=dict(os.environ, MPLBACKEND="Agg"))
    assert p.returncode == 0, p.stderr
    for step in range(1, 6):
        assert f"step {step}:" in p.stdout, p.stdout
    assert "drift 1 [mm]" in p.stdout  # the Table 1 layout
    for name in ("drift1.png", "time_histories.png", "table1.png", "sweep/sweep.csv", "sweep/sweep_jxy.png"):
        assert os.path.getsize(tmp_path / name) > 0, name
