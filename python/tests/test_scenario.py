"""motron_sim.run_scenario against `motron-sim run` (the same results.csv, byte for byte), its
summary against summary.json, overrides as a dict and as --set strings, check_scenario, errors."""
import json

import numpy as np
import pytest

from conftest import CROSSING, SOURCE_DIR, run_cli

SHORT = {"duration_ms": 2000}


def test_matches_cli(ms, cli, tmp_path):
    out_cli = tmp_path / "cli"
    run_cli(cli, "run", CROSSING, "--out", out_cli, "--set", "duration_ms=2000")
    r = ms.run_scenario(CROSSING, SHORT, out_dir=tmp_path / "py")
    expected = (out_cli / "results.csv").read_text()
    assert r["results_csv"] == expected
    assert (tmp_path / "py" / "results.csv").read_text() == expected
    js = json.loads((out_cli / "summary.json").read_text())
    s = r["summary"]
    for key in ("run", "task", "forecaster", "safety_rule", "seed", "steps", "success"):
        assert s[key] == js[key], key
    assert s["steps"] == 50 and s["simulated_s"] == pytest.approx(2.0)
    assert s["task_time_s"] is None and js["task_time_s"] is None
    assert s["scenario"] == str(CROSSING) and s["wall_s"] > 0
    # The results table: one row per results.csv line, the same numbers.
    t = r["results"]
    n = len(expected.splitlines()) - 1
    assert len(t["metric"]) == n and t["value"].shape == (n,) and t["horizon_ms"].dtype == np.int32
    for row, m in zip(js["metrics"], range(n)):
        assert t["metric"][m] == row["metric"] and t["joint_group"][m] == row["joint_group"]
        assert t["horizon_ms"][m] == (-1 if row["horizon_ms"] is None else row["horizon_ms"])
        assert t["count"][m] == row["count"]
        if row["value"] is None:
            assert np.isnan(t["value"][m])
        else:
            assert t["value"][m] == pytest.approx(row["value"], rel=1e-8, abs=1e-12)
        assert s["metrics"][(row["metric"], row["horizon_ms"], row["joint_group"])] == (
            None if row["value"] is None else pytest.approx(row["value"], rel=1e-8, abs=1e-12))
    assert s["metrics"][("min_distance_m", None, "body")] == pytest.approx(1.5, abs=0.01)


def test_overrides_forms_and_no_output(ms, tmp_path):
    a = ms.run_scenario(CROSSING, ["duration_ms=1000", "safety.rule=iso"])
    b = ms.run_scenario(CROSSING, {"duration_ms": 1000, "safety.rule": "iso"}, run_id="iso_run")
    assert a["summary"]["safety_rule"] == "iso" and a["summary"]["steps"] == 25
    assert a["results_csv"].replace("crossing_walk,", "iso_run,") == b["results_csv"]
    assert b["summary"]["run"] == "iso_run"
    assert "iso_run," in b["results_csv"]


def test_check_scenario(ms):
    s = ms.check_scenario(CROSSING, SHORT)
    assert s.startswith("human root from") and "frames at 30 Hz" in s


def test_errors(ms, tmp_path):
    with pytest.raises(ms.Error, match="no_such.yaml"):
        ms.run_scenario(tmp_path / "no_such.yaml")
    with pytest.raises(ms.Error, match="crossing_walk.yaml"):
        ms.run_scenario(CROSSING, {"no_such_field": 3})
    bad = tmp_path / "bad.yaml"
    bad.write_text((SOURCE_DIR / "scenarios/examples/crossing_walk.yaml").read_text()
                   .replace("control_rate_hz: 25", "control_rate_hz: -5"))
    with pytest.raises(ms.Error, match="bad.yaml"):
        ms.check_scenario(bad)
