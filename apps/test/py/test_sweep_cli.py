"""`rths sweep` generic path end to end: [set], [list], [random] on the building benchmark,
threads and MPI ranks giving the same sweep.csv byte for byte, a row equal to `rths run` with the
same keys, and the random samples equal to an independent xoshiro256** (Blackman & Vigna)."""
import csv
import json
import math
import os
import shutil
import subprocess

import pytest

RTHS = os.environ.get("RTHS", "")
SRC = os.environ.get("RTHS_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", "..", ".."))
SCENARIO = os.path.join(SRC, "scenarios", "building_mr_benchmark.toml")
MPIRUN = shutil.which("mpirun")

SWEEP = f'''
scenario = "{SCENARIO}"
outputs = ["peaks.drift_mm", "peaks.damper_force_kN", "stop.reason"]
[set]
"excitation.source" = "synthetic"
"excitation.synthetic.duration_s" = 2.0
rate_hz = 256.0
[list]
control = ["passive_off", "passive_on"]
[random]
samples = 3
seed = 7
"excitation.scale" = {{ uniform = [0.5, 1.5] }}
'''


def rths(*args, env=None):
    assert RTHS and os.path.exists(RTHS), "set RTHS to the rths binary (ctest does)"
    return subprocess.run([RTHS, *args], capture_output=True, text=True, timeout=120, env=env)


def uniforms(seed, n):
    """xoshiro256** 1.0 seeded by SplitMix64, u = ((x >> 11) + 1) * 2^-53 (core/random.h)."""
    M = (1 << 64) - 1
    state = seed

    def splitmix():
        nonlocal state
        state = (state + 0x9E3779B97F4A7C15) & M
        z = state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & M
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & M
        return z ^ (z >> 31)

    s = [splitmix() for _ in range(4)]
    rotl = lambda x, k: ((x << k) | (x >> (64 - k))) & M
    out = []
    for _ in range(n):
        result = (rotl((s[1] * 5) & M, 7) * 9) & M
        t = (s[1] << 17) & M
        s[2] ^= s[0]
        s[3] ^= s[1]
        s[1] ^= s[2]
        s[0] ^= s[3]
        s[2] ^= t
        s[3] = rotl(s[3], 45)
        out.append(((result >> 11) + 1) * 2.0 ** -53)
    return out


@pytest.fixture(scope="module")
def sweep_file(tmp_path_factory):
    d = tmp_path_factory.mktemp("sweep")
    (d / "building.toml").write_text(SWEEP)
    return d / "building.toml"


@pytest.fixture(scope="module")
def threaded(sweep_file, tmp_path_factory):
    out = tmp_path_factory.mktemp("threads2")
    r = rths("sweep", str(sweep_file), "--out", str(out), "--threads", "2", "--quiet")
    assert r.returncode == 0, r.stderr
    return out


def test_layout_points_and_random_samples(threaded):
    rows = list(csv.reader(open(threaded / "sweep.csv")))
    head = rows[0]
    assert head[:3] == ["point", "control", "scale"]
    assert head[3:6] == ["peaks.drift_mm[0]", "peaks.drift_mm[1]", "peaks.drift_mm[2]"]
    assert head[6:] == ["peaks.damper_force_kN", "stop.reason", "exit_code"]
    body = rows[1:]
    assert [r[0] for r in body] == [str(i) for i in range(6)]
    assert [r[1] for r in body] == ["passive_off"] * 3 + ["passive_on"] * 3  # lists slowest, samples fastest
    expected = [0.5 + u for u in uniforms(7, 3)]
    for i, r in enumerate(body):
        assert float(r[2]) == expected[i % 3], (r[2], expected[i % 3])
        assert r[-1] == "0" and r[-2] == "completed"
        assert float(r[3]) > 0
    meta = json.loads((threaded / "sweep.json").read_text())
    assert meta["counts"] == {"points": 6, "rows": 6, "completed": 6}


def test_a_row_equals_rths_run_with_the_same_keys(threaded, tmp_path):
    row = list(csv.reader(open(threaded / "sweep.csv")))[5]
    out = tmp_path / "run"
    r = rths("run", SCENARIO, "--set", "excitation.source=synthetic", "--set", "excitation.synthetic.duration_s=2.0",
             "--set", "rate_hz=256.0", "--set", f"control={row[1]}", "--set", f"excitation.scale={row[2]}",
             "--quiet", "--out", str(out))
    assert r.returncode == 0, r.stderr
    s = json.loads((out / "summary.json").read_text())
    assert [float(x) for x in row[3:6]] == s["peaks"]["drift_mm"]
    assert float(row[6]) == s["peaks"]["damper_force_kN"]


def test_one_thread_gives_the_same_table(sweep_file, threaded, tmp_path):
    r = rths("sweep", str(sweep_file), "--out", str(tmp_path), "--threads", "1", "--quiet")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "sweep.csv").read_bytes() == (threaded / "sweep.csv").read_bytes()


@pytest.mark.skipif(MPIRUN is None, reason="mpirun (openmpi-bin) is not installed")
def test_two_mpi_ranks_give_the_same_table(sweep_file, threaded, tmp_path):
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_btl="self,tcp", OMPI_MCA_btl_tcp_if_include="lo", OMPI_MCA_oob_tcp_if_include="lo")
    r = subprocess.run([MPIRUN, "-n", "2", "--oversubscribe", RTHS, "sweep", str(sweep_file), "--out", str(tmp_path),
                        "--threads", "1", "--quiet"], capture_output=True, text=True, timeout=120, env=env)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "over 2 ranks" in r.stdout, r.stdout
    assert (tmp_path / "sweep.csv").read_bytes() == (threaded / "sweep.csv").read_bytes()


@pytest.mark.parametrize("text,expected", [
    ('[list]\ncontrol = ["passive_off"]\n', "key 'outputs': is required for this sweep"),
    ('outputs = ["peaks.drift_mm"]\n[list]\ncontrol = []\n', "list.control"),
    ('outputs = ["peaks.drift_mm"]\nlist_mode = "zip"\n[list]\ncontrol = ["passive_off"]\nsetup = ["sim", "lehigh"]\n',
     'list_mode = "zip" needs lists of the same length'),
    ('outputs = ["peaks.drift_mm"]\n[random]\nsamples = 2\nseed = 1\n"excitation.scale" = { uniform = [1.5, 0.5] }\n',
     "needs a < b"),
    ('outputs = ["peaks.drift_mm"]\n[random]\nsamples = 2\n"excitation.scale" = { normal = [1, 0.1] }\n',
     "random.seed"),
    ('outputs = ["peaks.drift_mm"]\n[list]\ncontrol = ["nope"]\n', "control"),
])
def test_bad_sweep_files_exit_2(tmp_path, text, expected):
    f = tmp_path / "bad.toml"
    f.write_text(f'scenario = "{SCENARIO}"\n' + text)
    r = rths("sweep", str(f), "--out", str(tmp_path / "out"), "--quiet")
    assert r.returncode == 2, r.stderr
    assert str(f) in r.stderr and expected in r.stderr, r.stderr


@pytest.mark.skipif(MPIRUN is None, reason="mpirun (openmpi-bin) is not installed")
def test_rotor_analysis_under_two_ranks_equals_threads(tmp_path):
    f = tmp_path / "rotor.toml"
    f.write_text(f'scenario = "{os.path.join(SRC, "scenarios", "rotor_semi_active_sweep.toml")}"\n'
                 '[grid]\n"semi_active.p1" = { from = -1.0, to = 1.0, points = 3 }\n'
                 '"semi_active.p2" = { from = -1.0, to = 1.0, points = 3 }\n'
                 '[reference]\n"semi_active.p1" = 0.0\n"semi_active.p2" = 0.0\n')
    r = rths("sweep", str(f), "--out", str(tmp_path / "t"), "--threads", "2", "--quiet", "--no-plots")
    assert r.returncode == 0, r.stderr
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_btl="self,tcp", OMPI_MCA_btl_tcp_if_include="lo", OMPI_MCA_oob_tcp_if_include="lo")
    r = subprocess.run([MPIRUN, "-n", "2", "--oversubscribe", RTHS, "sweep", str(f), "--out", str(tmp_path / "m"),
                        "--threads", "1", "--quiet", "--no-plots"], capture_output=True, text=True, timeout=120, env=env)
    assert r.returncode == 0, r.stdout + r.stderr
    assert (tmp_path / "m" / "sweep.csv").read_bytes() == (tmp_path / "t" / "sweep.csv").read_bytes()
    a, b = (json.loads((tmp_path / d / "sweep.json").read_text()) for d in ("t", "m"))
    a.pop("timing"), b.pop("timing")
    assert a == b
