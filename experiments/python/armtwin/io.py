"""Readers of the files armtwin writes (docs/python.md "Reading outputs").

Columns are found by their names in the header, never by position; a name may carry its unit as
a suffix (``t_s``, ``ua_wx_rad_s``), so a column is looked up by its base name with or without
one. Arrays are NumPy float64 unless the column holds text.
"""

import csv
import json
import os
import struct
import tomllib

import numpy as np

__all__ = [
    "read",
    "read_csv",
    "column",
    "read_truth",
    "read_series",
    "read_json",
    "read_metrics",
    "read_toml",
    "read_best",
    "read_trace",
    "read_journal",
    "read_raw",
    "read_run_dir",
    "read_twin_recording",
]

_NODES = (("ua", "upper_arm"), ("fa", "forearm"))
# Unit suffixes a joint column may carry after the joint's name (q_<joint>_rad).
_JOINT_UNITS = ("_rad_s", "_rad")


def _as_column(values):
    """Numbers as float64 (empty cells NaN), anything else as an array of str."""
    try:
        return np.array([float(v) if v.strip() != "" else np.nan for v in values], dtype=np.float64)
    except ValueError:
        return np.array(values, dtype=str)


def read_csv(path, delimiter=","):
    """A CSV with one header row as {column name: array}, in the header's order."""
    path = os.fspath(path)
    with open(path, newline="", encoding="utf-8") as f:
        header = f.readline().rstrip("\r\n").split(delimiter)
        if header == [""]:
            raise ValueError(f"{path}:1: empty file, no header")
        try:
            # All-numeric files (truth, series, trace without text cells) through NumPy's parser.
            data = np.loadtxt(f, delimiter=delimiter, dtype=np.float64, ndmin=2)
        except ValueError:
            data = None
        if data is not None:
            if data.size == 0:
                data = np.zeros((0, len(header)))
            if data.shape[1] != len(header):
                raise ValueError(f"{path}: {data.shape[1]} cells a row, the header has {len(header)}")
            return {name: data[:, i].copy() for i, name in enumerate(header)}
        f.seek(0)
        rows = list(csv.reader(f, delimiter=delimiter))[1:]
    for n, r in enumerate(rows, start=2):
        if len(r) != len(header):
            raise ValueError(f"{path}:{n}: {len(r)} cells, the header has {len(header)}")
    return {name: _as_column([r[i] for r in rows]) for i, name in enumerate(header)}


# The unit suffixes armtwin's column names carry (`ua_wx_rad_s`, `t_s`, `kp_rad_s`).
_UNITS = {"s", "ns", "ms", "m", "m_s", "m_s2", "rad", "rad_s", "rad_s2", "rad2", "rad2_s", "deg",
          "deg_s", "uT", "hz", "Hz", "ppm", "us"}


def column(table, base, path="table"):
    """The column named `base`, or `base` with a unit suffix (`base_<unit>`): a known unit first,
    else the one column starting with `base_`."""
    if base in table:
        return table[base]
    found = [k for k in table if k.startswith(base + "_")]
    units = [k for k in found if k[len(base) + 1:] in _UNITS]
    if len(units) == 1:
        return table[units[0]]
    if len(found) == 1:
        return table[found[0]]
    if not found:
        raise KeyError(f"{path}: no column '{base}' (nor '{base}_<unit>')")
    raise KeyError(f"{path}: column '{base}' is ambiguous: {', '.join(found)}")


def _vec(table, names, path):
    return np.column_stack([column(table, n, path) for n in names])


def _joint_name(col, prefix):
    name = col[len(prefix):]
    for u in _JOINT_UNITS:
        if name.endswith(u):
            return name[: -len(u)]
    return name


def read_truth(path):
    """A truth CSV (run's and device's truth.csv, `armtwin truth`, the twin's mirror.csv).

    Returns k, t_s, per node ("upper_arm", "forearm") q_WS (N, 4: w x y z), p_WS_W_m,
    v_WS_W_m_s, omega_S_rad_s, alpha_S_rad_s2, f_S_m_s2, m_S_uT, rpy_rad (N, 3), and joints
    {names, true_rad {joint: (N,)}, true_rate_rad_s {joint: (N,)}}: the keys of armtwin.run().
    """
    path = os.fspath(path)
    t = read_csv(path)
    out = {"columns": t}
    out["k"] = column(t, "k", path).astype(np.int64)
    if "t_ns" in t:
        # As the runner's t = t_ns * 1e-9, so both give the same doubles.
        out["t_s"] = t["t_ns"].astype(np.int64) * 1e-9
    else:
        out["t_s"] = column(t, "t_s", path)
    for p, node in _NODES:
        n = {}
        n["q_WS"] = _vec(t, [f"{p}_q{c}" for c in "wxyz"], path)
        for key, g in (("p_WS_W_m", "p"), ("v_WS_W_m_s", "v"), ("omega_S_rad_s", "w"),
                       ("alpha_S_rad_s2", "a"), ("f_S_m_s2", "f"), ("m_S_uT", "m")):
            n[key] = _vec(t, [f"{p}_{g}{c}" for c in "xyz"], path)
        n["rpy_rad"] = _vec(t, [f"{p}_{a}" for a in ("roll", "pitch", "yaw")], path)
        out[node] = n
    names = [_joint_name(c, "q_") for c in t if c.startswith("q_")]
    out["joints"] = {
        "names": names,
        "true_rad": {j: column(t, f"q_{j}", path) for j in names},
        "true_rate_rad_s": {j: column(t, f"qd_{j}", path) for j in names},
    }
    return out


def read_series(path):
    """A run's series.csv: t_s; per node true/before/after z-y-x angles [deg] (N, 3) and the
    before/after quaternions (N, 4); the elbow's true, paper's and relative-rotation angle [deg].
    """
    path = os.fspath(path)
    t = read_csv(path)
    out = {"columns": t, "t_s": column(t, "t", path)}
    for p, node in _NODES:
        n = {}
        for what in ("true", "before", "after"):
            n[f"{what}_rpy_deg"] = _vec(t, [f"{p}_{what}_{a}_deg" for a in ("roll", "pitch", "yaw")], path)
        for m in ("before", "after"):
            n[f"{m}_q_WS"] = _vec(t, [f"{m}_{p}_q{c}" for c in "wxyz"], path)
        out[node] = n
    for e in ("true", "paper", "relative"):
        out[f"elbow_{e}_deg"] = column(t, f"elbow_{e}_deg", path)
    return out


def read_json(path):
    """Any JSON armtwin writes (metrics.json, stats.json, device.json, summary.json, --json)."""
    with open(os.fspath(path), encoding="utf-8") as f:
        return json.load(f)


read_metrics = read_json


def read_toml(path):
    """A TOML file (scenario.toml, a fusion file) as the dict tomllib reads; quantities stay text."""
    with open(os.fspath(path), "rb") as f:
        return tomllib.load(f)


def read_best(path):
    """The tuner's best.toml: fusion (its [fusion] table as written, quantities as text),
    comments (its comment lines: objectives, bound warnings) and params (the table read by the
    project's own reader, every filter's parameters in SI units: armtwin.read_fusion_file)."""
    from armtwin._core import read_fusion_file

    path = os.fspath(path)
    with open(path, encoding="utf-8") as f:
        comments = [ln.rstrip("\n")[1:].strip() for ln in f if ln.lstrip().startswith("#")]
    return {"fusion": read_toml(path).get("fusion", {}), "comments": comments,
            "params": read_fusion_file(path)}


def read_trace(path):
    """The tuner's trace.csv (index, phase, the tuned keys, objective and its parts): read_csv."""
    return read_csv(path)


def read_journal(path):
    """The tuner's journal.tsv: u (N, P: the points in the unit cube), objective (N,), extra
    (N, E), from its hex floats; comments (its leading comment lines)."""
    comments, u, objective, extra = [], [], [], []
    with open(os.fspath(path), encoding="utf-8") as f:
        for ln in f:
            ln = ln.rstrip("\n")
            if not ln:
                continue
            if ln.startswith("#"):
                comments.append(ln[1:].strip())
                continue
            parts = ln.split("\t")
            u.append([float.fromhex(x) for x in parts[0].split(",") if x])
            objective.append(float.fromhex(parts[1]))
            extra.append([float.fromhex(x) for x in parts[2].split(",") if x] if len(parts) > 2 else [])
    return {"comments": comments, "u": np.array(u, dtype=np.float64),
            "objective": np.array(objective, dtype=np.float64), "extra": np.array(extra, dtype=np.float64)}


def read_raw(path):
    """The twin's raw.atwr (docs/twin.md): rx_ns (receive time of each chunk [ns], int64),
    chunks (the bytes of each), data (all bytes in order), version. A truncated last chunk (a
    session's raw.atwr.part) is left out, as --replay does."""
    path = os.fspath(path)
    with open(path, "rb") as f:
        blob = f.read()
    if len(blob) < 16 or blob[:8] != b"ATWINRAW":
        raise ValueError(f"{path}: not a raw twin log (no ATWINRAW header)")
    version, _ = struct.unpack_from("<II", blob, 8)
    if version != 1:
        raise ValueError(f"{path}: raw log version {version}, this reader knows 1")
    rx, chunks, at = [], [], 16
    while at + 12 <= len(blob):
        t_ns, n = struct.unpack_from("<qI", blob, at)
        if at + 12 + n > len(blob):
            break
        rx.append(t_ns)
        chunks.append(blob[at + 12: at + 12 + n])
        at += 12 + n
    return {"version": version, "rx_ns": np.array(rx, dtype=np.int64), "chunks": chunks,
            "data": b"".join(chunks)}


def read_run_dir(path):
    """An `armtwin run` (or suite run) directory: metrics, series, truth, scenario (those present)."""
    path = os.fspath(path)
    out = {}
    for key, name, reader in (("metrics", "metrics.json", read_json), ("series", "series.csv", read_series),
                              ("truth", "truth.csv", read_truth), ("scenario", "scenario.toml", read_toml)):
        f = os.path.join(path, name)
        if os.path.exists(f):
            out[key] = reader(f)
    return out


def read_twin_recording(path):
    """A twin recording (docs/twin.md): frames (frames.csv by column), mirror (mirror.csv as a
    truth), stats, metrics (after twin-score), raw (raw.atwr); those present."""
    path = os.fspath(path)
    out = {}
    for key, name, reader in (("frames", "frames.csv", read_csv), ("mirror", "mirror.csv", read_truth),
                              ("stats", "stats.json", read_json), ("metrics", "metrics.json", read_json),
                              ("raw", "raw.atwr", read_raw)):
        f = os.path.join(path, name)
        if os.path.exists(f):
            out[key] = reader(f)
    return out


def read(path):
    """Any output by its name: a run or twin directory, truth.csv/mirror.csv, series.csv,
    journal.tsv, raw.atwr, best.toml, other .toml, .json, other .csv (by column)."""
    path = os.fspath(path)
    name = os.path.basename(os.path.normpath(path))
    if os.path.isdir(path):
        if os.path.exists(os.path.join(path, "frames.csv")) or os.path.exists(os.path.join(path, "raw.atwr")):
            return read_twin_recording(path)
        return read_run_dir(path)
    if name in ("truth.csv", "mirror.csv"):
        return read_truth(path)
    if name == "series.csv":
        # A run's series; a log's --series has other columns and reads by column.
        with open(path, encoding="utf-8") as f:
            head = f.readline()
        return read_series(path) if "ua_true_roll" in head else read_csv(path)
    if name.endswith(".tsv"):
        return read_journal(path)
    if name.endswith((".atwr", ".atwr.part")):
        return read_raw(path)
    if name == "best.toml":
        return read_best(path)
    if name.endswith(".toml"):
        return read_toml(path)
    if name.endswith(".json"):
        return read_json(path)
    if name.endswith(".csv"):
        return read_csv(path)
    raise ValueError(f"{path}: not a file armtwin writes (by its name)")
