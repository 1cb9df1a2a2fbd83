"""Shared by the Python module's tests: the module under test is the build's (PYTHONPATH, set by
the ctest in CMakeLists.txt), the CLI beside it (ARMTWIN_EXE) writes the files compared against,
and a short scenario keeps every run within a second."""

import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[3]


def pytest_configure(config):
    # The module under test is the one PYTHONPATH names (the build's), not an installed one.
    import armtwin

    wanted = os.environ.get("PYTHONPATH", "").split(os.pathsep)[0]
    if wanted:
        here = pathlib.Path(armtwin.__file__).resolve()
        assert pathlib.Path(wanted).resolve() in here.parents, f"armtwin imported from {here}, not {wanted}"


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE_DIR


@pytest.fixture(scope="session")
def armtwin_exe():
    exe = os.environ.get("ARMTWIN_EXE", str(SOURCE_DIR / "build" / "armtwin"))
    assert os.access(exe, os.X_OK), f"no armtwin executable at {exe} (ARMTWIN_EXE)"
    return exe


@pytest.fixture(scope="session")
def cli(armtwin_exe):
    """Runs `armtwin ARGS...` from the source root; returns its stdout, fails on a non-zero exit."""

    def run(*args):
        p = subprocess.run([armtwin_exe, *map(str, args)], cwd=SOURCE_DIR, capture_output=True,
                           text=True)
        assert p.returncode == 0, f"armtwin {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}"
        return p.stdout

    return run


@pytest.fixture(scope="session")
def broad_dir():
    import armtwin

    d = pathlib.Path(armtwin.default_broad_dir)
    assert (d / "24_disturbed_tapping_A.csv").exists(), f"BROAD trials not unpacked in {d}"
    return d


SHORT_SCENARIO = """\
# The static test (experiments/scenarios/static.toml) cut to 3 s.
[scenario]
name = "py_static"
seed = 5
duration = "3 s"

[truth]
scene = "arm"

[motion]
kind = "rest"
duration = "60 s"

[fusion]
level_calibration = true
"""


@pytest.fixture(scope="session")
def short_scenario(tmp_path_factory):
    p = tmp_path_factory.mktemp("scenario") / "py_static.toml"
    p.write_text(SHORT_SCENARIO)
    return p
