"""armtwin from Python (docs/python.md).

The runner, the firmware's fusion filters and the scoring of recorded logs, compiled
(armtwin._core), and readers of every file armtwin writes (armtwin.io). Frames and units as in
the README: world ENU, q_WS rotates sensor vectors into the world (w, x, y, z), z-y-x Euler angles
(roll, pitch, yaw); rad, rad/s, m/s^2, uT, s unless a name says otherwise.
"""

import os
import pathlib


def _installed_data_dir():
    """<prefix>/share/armtwin for a module installed under <prefix>/lib/python3*/..., else None.

    The compiled part finds its data beside the running program, which here is the Python
    interpreter; an installed module knows its own prefix better.
    """
    here = pathlib.Path(__file__).resolve().parent
    for up in here.parents:
        if up.name == "lib":
            candidate = up.parent / "share" / "armtwin"
            if candidate.is_dir():
                return str(candidate)
            break
    return None


if not os.environ.get("ARMTWIN_DATA_DIR") and _installed_data_dir():
    os.environ["ARMTWIN_DATA_DIR"] = _installed_data_dir()

from armtwin import _core  # noqa: E402  (after the data directory is known)
from armtwin._core import Madgwick, Mahony, MahonyEkf, ScenarioError, Vqf, default_broad_dir
from armtwin.io import (
    column,
    read,
    read_best,
    read_csv,
    read_journal,
    read_json,
    read_metrics,
    read_raw,
    read_run_dir,
    read_series,
    read_toml,
    read_trace,
    read_truth,
    read_twin_recording,
)

__all__ = [
    "run", "truth", "log", "broad", "broad_table", "read_trial", "read_fusion_file",
    "MahonyEkf", "Mahony", "Madgwick", "Vqf", "ScenarioError", "default_broad_dir",
    "read", "read_csv", "column", "read_truth", "read_series", "read_json", "read_metrics",
    "read_toml", "read_best", "read_trace", "read_journal", "read_raw", "read_run_dir",
    "read_twin_recording",
]


def _overrides(duration, seed, overrides):
    o = dict(overrides or {})
    if duration is not None:
        # A number is seconds; text carries its unit ("5 s", "500 ms").
        o["scenario.duration"] = duration if isinstance(duration, str) else f"{float(duration)!r} s"
    if seed is not None:
        o["scenario.seed"] = int(seed)
    return o


def run(scenario, *, duration=None, seed=None, overrides=None, fusion=None, every=1, out=None,
        progress=False):
    """Runs a scenario end to end, as `armtwin run` does, and returns its arrays and metrics.

    duration ("5 s" or seconds) and seed set [scenario] duration and seed; overrides
    ({"fusion.kp": 1.0, ...}) sets any other key; fusion is a [fusion] file (`--fusion`); every
    keeps every n-th 1 kHz tick; out also writes the CLI's files there. Keys of the result:
    docs/python.md.
    """
    return _core.run(os.fspath(scenario), _overrides(duration, seed, overrides),
                     None if fusion is None else os.fspath(fusion), every,
                     None if out is None else os.fspath(out), progress)


def truth(scenario, *, duration=None, seed=None, overrides=None, every=1):
    """The scenario's physics alone (`armtwin truth`): t_s, k, truth per node, joints."""
    return _core.truth(os.fspath(scenario), _overrides(duration, seed, overrides), every)


def _path(p):
    return None if p is None else os.fspath(p)


def read_trial(path, format="broad"):
    """A recorded IMU log's samples as arrays (CSV through `format`: "broad" or a format file, or
    a BROAD .mat): t_s, gyr_rad_s, acc_m_s2, mag_uT (NaN rows: none), q_ref_WS, p_ref_W_m (NaN:
    none), scored, line, rate_hz. The filter classes take them as they are."""
    return _core.read_trial(os.fspath(path), os.fspath(format))


def read_fusion_file(path):
    """A [fusion] file (best.toml) by the project's reader: algorithm and every filter's
    parameters in SI units, by the filter classes' keywords."""
    return _core.read_fusion_file(os.fspath(path))


def broad(dir=None):
    """The six shipped BROAD trials under every filter: `armtwin broad --json`'s object."""
    return _core.broad(_path(dir))


def broad_table(dir=None):
    """`armtwin broad`'s table: columns (8 heads), trials {file: (8, 3)}, mean (8, 3); RMS
    total / heading / inclination [deg]."""
    return _core.broad_table(_path(dir))


def _trials(paths):
    out = []
    for p in paths:
        p = os.fspath(p)
        if os.path.isdir(p):
            found = sorted(os.path.join(p, f) for f in os.listdir(p)
                           if f.lower().endswith((".csv", ".mat")))
            if not found:
                raise ValueError(f"{p}: no .csv or .mat trial in it")
            out += found
        else:
            out.append(p)
    return out


def log(path, *, algorithm=None, fusion=None, kp=None, ki=None, use_magnetometer=True,
        format="broad"):
    """Scores recorded IMU logs as `armtwin log` does (the same options).

    One file: {path, algorithm, scores (`armtwin log --json`), errors (every scored row's
    t_s, total_deg, heading_deg, inclination_deg), mahony_ekf {before, after}}. A directory or a
    list: {logs: [one per trial], mean: the mean estimate over the scored ones}.
    """
    kw = dict(algorithm=algorithm, fusion=None if fusion is None else os.fspath(fusion), kp=kp,
              ki=ki, use_magnetometer=use_magnetometer, format=os.fspath(format))
    if not isinstance(path, (list, tuple)) and not os.path.isdir(path):
        return _core.log(os.fspath(path), **kw)
    logs = [_core.log(p, **kw) for p in _trials(path if isinstance(path, (list, tuple)) else [path])]
    scored = [r["scores"]["estimate"] for r in logs if "estimate" in r["scores"]]
    mean = {k: sum(s[k] for s in scored) / len(scored) for k in scored[0]} if scored else None
    return {"logs": logs, "mean": mean}
