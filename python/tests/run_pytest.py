"""CTest entry of the Python tests: `python3 -m pytest` on this folder.

Without numpy, pytest or the built module it exits 77 (CTest's skip code for this test), except
under CI (CI or MOTRON_REQUIRE_DATA set, not 0/false), where a missing prerequisite fails.
"""
import os
import sys


def required():
    for v in ("CI", "MOTRON_REQUIRE_DATA"):
        x = os.environ.get(v, "")
        if x not in ("", "0", "false"):
            return True
    return False


def main():
    missing = []
    for mod in ("numpy", "pytest", "motron_sim"):
        try:
            __import__(mod)
        except ImportError:
            missing.append(mod)
    if missing:
        msg = ("python tests: missing " + ", ".join(missing) +
               " (apt-get install python3-numpy python3-pytest; build the target motron_sim_py)")
        if required():
            print(msg + " -- required under CI / MOTRON_REQUIRE_DATA=1", file=sys.stderr)
            return 1
        print(msg + ": skipped", file=sys.stderr)
        return 77
    import pytest

    args = sys.argv[1:] or [os.path.dirname(os.path.abspath(__file__))]
    return pytest.main(["-q", "-p", "no:cacheprovider"] + args)


if __name__ == "__main__":
    sys.exit(main())
