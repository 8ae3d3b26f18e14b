"""The examples under examples/python/ run and write what they say."""
import csv
import os
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR


def run_example(name, *args):
    env = dict(os.environ)
    r = subprocess.run([sys.executable, str(SOURCE_DIR / "examples/python" / name), *map(str, args)],
                       capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_forecast_modes(ms, tmp_path):
    out = run_example("forecast_modes.py", "--out", tmp_path, "--every", 20)
    assert "9 forecasts" in out
    rows = list(csv.DictReader(open(tmp_path / "modes.csv")))
    assert [int(r["frame"]) for r in rows] == list(range(49, 227, 20))
    for r in rows:
        assert sum(float(r["pi_%d" % z]) for z in range(5)) == pytest.approx(1.0, abs=1e-5)
        assert 0 <= int(r["ml_mode"]) < 5 and float(r["root_spread_m_at_1000_ms"]) > 0
    try:
        import matplotlib  # noqa: F401
        assert (tmp_path / "modes.png").stat().st_size > 10000
    except ImportError:
        assert not (tmp_path / "modes.png").exists()


def test_scenario_policy(ms):
    out = run_example("scenario_policy.py")
    assert "safety layer" in out and "distance rule" in out and "task done at 6.04 s" in out
