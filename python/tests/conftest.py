"""Fixtures of the motron_sim tests: the module, the source tree, the motron-sim program.

A missing module or program skips the tests that need it on a user's machine and fails them under
CI (CI or MOTRON_REQUIRE_DATA set, not 0/false), as the C++ suite does (tests/test_util.h).
"""
import os
import pathlib
import subprocess

import pytest

HERE = pathlib.Path(__file__).resolve().parent
SOURCE_DIR = pathlib.Path(os.environ.get("MOTRON_SOURCE_DIR", HERE.parent.parent))
BINARY_DIR = pathlib.Path(os.environ.get("MOTRON_BINARY_DIR", SOURCE_DIR / "build"))

WALK = SOURCE_DIR / "assets/mocap/dataset-2_walk_normal_001.bvh.gz"
BYE = SOURCE_DIR / "assets/mocap/dataset-1_bye_normal_001.bvh.gz"
BANDAI_CKPT = SOURCE_DIR / "models/motron_sim_bandai.ckpt"
H36M_CKPT = SOURCE_DIR / "models/motron_h36m.ckpt"
CROSSING = SOURCE_DIR / "scenarios/examples/crossing_walk.yaml"


def required():
    for v in ("CI", "MOTRON_REQUIRE_DATA"):
        if os.environ.get(v, "") not in ("", "0", "false"):
            return True
    return False


def missing(what):
    if required():
        pytest.fail("missing prerequisite (required under CI / MOTRON_REQUIRE_DATA=1): " + what)
    pytest.skip("missing " + what)


@pytest.fixture(scope="session")
def ms():
    try:
        import motron_sim
    except ImportError as e:
        missing("the motron_sim module (build the target motron_sim_py, set PYTHONPATH): %s" % e)
    return motron_sim


@pytest.fixture(scope="session")
def cli():
    exe = BINARY_DIR / "motron-sim"
    if not exe.is_file():
        missing(str(exe))
    return str(exe)


def run_cli(cli, *args):
    r = subprocess.run([cli, *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 0, "motron-sim %s failed: %s" % (" ".join(map(str, args)), r.stderr)
    return r
