#!/usr/bin/env python3
"""Plots of the armtwin experiment suite (matplotlib, Agg backend: no display needed).

Usage: plots.py JOBS.json OUT_DIR

JOBS.json holds {"jobs": [...]}, written by the C++ suite (experiments/suite/report.cpp); paths in
it are relative to OUT_DIR. Job types:
  series: {"csv", "png", "errors_png", "title", "window": [t0, t1] (optional)}
      a run's series.csv (columns: experiments/runner/runner.cpp, docs/metrics.md): one figure of
      each node's roll, pitch and yaw (truth, before = Mahony, after = Mahony-EKF), one of their
      errors (estimate - truth, wrapped to +-180 deg, of the estimate's equivalent Euler triple
      nearer the truth; roll and yaw left out where |true pitch| > 75 deg) beside the rotation
      error from the quaternions (total, heading, inclination; the truth's from the run's
      truth.csv, else from its true Euler angles), like the paper's Figs. 5-7.
  lines: {"png", "title", "xlabel", "ylabel", "x", "xticklabels", "series": [{"label", "style",
      "y", "yerr"}]}: a summary figure (ours beside the paper's).
  ekf_sweep: {"csv", "png", "title"}: the EKF sweep's change of overshoot and error std over its
      R and Q grid (sweep_plot.py).
Files are written to a temporary name and renamed (atomic_save.py).
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from atomic_save import save_figure  # noqa: E402
from sweep_plot import plot_ekf_sweep  # noqa: E402

NODES = [("ua", "upper arm"), ("fa", "forearm")]
ANGLES = ["roll", "pitch", "yaw"]
METHODS = [("true", "truth", "k-", 1.6), ("before", "before (Mahony)", "C1--", 1.0),
           ("after", "after (Mahony-EKF)", "C0-", 1.0)]
SINGULAR_PITCH_DEG = 75.0  # |pitch| beyond which roll and yaw errors are not drawn
GRID = dict(left=0.06, right=0.99, top=0.90, bottom=0.08, wspace=0.25, hspace=0.25)
METADATA = {"Software": None}  # keep the PNGs byte-identical between runs


def save(fig, path):
    save_figure(fig, path, dpi=90, metadata=METADATA)
    plt.close(fig)


def read_series(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    cols = {name: [] for name in header}
    for r in rows[1:]:
        for name, v in zip(header, r):
            try:
                cols[name].append(float(v))
            except ValueError:
                cols[name].append(math.nan)
    return cols


def wrap180(d):
    if math.isnan(d):
        return d
    return (d + 180.0) % 360.0 - 180.0


def robust_ylim(ax, t, ys, window):
    """Limits from everything after the first second of estimates, so the start-up transient
    does not flatten the rest of the plot (the window is only shaded)."""
    vals = []
    t0 = None
    for y in ys:
        for ti, v in zip(t, y):
            if math.isnan(v):
                continue
            if t0 is None or ti < t0:
                t0 = ti
    for y in ys:
        for ti, v in zip(t, y):
            if math.isnan(v):
                continue
            if t0 is not None and ti < t0 + 1.0:
                continue
            vals.append(v)
    if not vals:
        return
    lo, hi = min(vals), max(vals)
    pad = max(0.1, 0.15 * (hi - lo))
    ax.set_ylim(lo - pad, hi + pad)


def shade(ax, window):
    if window:
        ax.axvspan(window[0], window[1], color="0.9", zorder=0)


def quat_from_euler_deg(r, p, y):
    """q_WS (w, x, y, z) of the z-y-x Euler angles: Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr = math.cos(math.radians(r) / 2), math.sin(math.radians(r) / 2)
    cp, sp = math.cos(math.radians(p) / 2), math.sin(math.radians(p) / 2)
    cy, sy = math.cos(math.radians(y) / 2), math.sin(math.radians(y) / 2)
    return (cy * cp * cr + sy * sp * sr, cy * cp * sr - sy * sp * cr,
            cy * sp * cr + sy * cp * sr, sy * cp * cr - cy * sp * sr)


def attitude_error_deg(qe, qt):
    """Total, heading and inclination angle of q_err = q_est * conj(q_true), as
    experiments/scoring/metrics.cpp attitude_error (sign- and scale-invariant)."""
    if any(math.isnan(v) for v in qe + qt):
        return (math.nan, math.nan, math.nan)
    aw, ax, ay, az = qe
    bw, bx, by, bz = qt[0], -qt[1], -qt[2], -qt[3]
    w = abs(aw * bw - ax * bx - ay * by - az * bz)
    x = aw * bx + ax * bw + ay * bz - az * by
    y = aw * by - ax * bz + ay * bw + az * bx
    z = abs(aw * bz + ax * by - ay * bx + az * bw)
    xy2 = x * x + y * y
    return (math.degrees(2 * math.atan2(math.sqrt(xy2 + z * z), w)),
            math.degrees(2 * math.atan2(z, w)),
            math.degrees(2 * math.atan2(math.sqrt(xy2), math.sqrt(w * w + z * z))))


def euler_errors_deg(est, truth):
    """Errors of the z-y-x angles (estimate - truth, each wrapped to +-180 deg), of whichever of
    the estimate's two equivalent triples, (r, p, y) or (r + 180, 180 - p, y + 180), is nearer the
    truth: near pitch +-90 deg the two sides may pick different triples of the same rotation,
    which would show as a 180 deg jump that is no error."""
    r, p, y = est
    if any(math.isnan(v) for v in est + truth):
        return (math.nan, math.nan, math.nan)
    a = tuple(wrap180(e - g) for e, g in zip((r, p, y), truth))
    b = tuple(wrap180(e - g) for e, g in zip((r + 180.0, 180.0 - p, y + 180.0), truth))
    return a if max(map(abs, a)) <= max(map(abs, b)) else b


def read_truth_quats(path, rows):
    """The truth's q_WS per node from truth.csv when it has one row per series row; else None."""
    if not os.path.exists(path):
        return None
    t = read_series(path)
    if len(t.get("ua_qw", [])) != rows:
        return None
    return {key: list(zip(t[key + "_qw"], t[key + "_qx"], t[key + "_qy"], t[key + "_qz"]))
            for key, _ in NODES}


def shade_spans(ax, t, mask, **kw):
    """Shades the time spans where mask holds."""
    start = None
    for ti, m in zip(t + [math.nan], mask + [False]):
        if m and start is None:
            start = ti
        elif not m and start is not None:
            ax.axvspan(start, ti if not math.isnan(ti) else t[-1], zorder=0, **kw)
            start = None


def series_job(job, out):
    c = read_series(os.path.join(out, job["csv"]))
    t = c["t_s"]
    window = job.get("window")
    fig, axes = plt.subplots(2, 3, figsize=(13, 6.5), sharex=True)
    for i, (key, name) in enumerate(NODES):
        for j, a in enumerate(ANGLES):
            ax = axes[i][j]
            shade(ax, window)
            for m, label, style, lw in METHODS:
                ax.plot(t, c[f"{key}_{m}_{a}_deg"], style, lw=lw, label=label)
            ax.set_title(f"{name} {a}")
            ax.set_ylabel("deg")
            ax.grid(True, alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("t [s]")
    axes[0][0].legend(fontsize=8)
    fig.suptitle(job["title"] + ": angles")
    fig.subplots_adjust(**GRID)
    save(fig, os.path.join(out, job["png"]))

    # Errors: each Euler angle's (wrapped, of the nearer equivalent triple), and the rotation
    # error from the quaternions, which is what counts near the z-y-x singularity: there roll and
    # yaw are not defined apart, so their errors are left out (hatched) rather than drawn.
    run_dir = os.path.dirname(os.path.join(out, job["csv"]))
    truth_q = read_truth_quats(os.path.join(run_dir, "truth.csv"), len(t))
    near = job.get("singular_pitch_deg", SINGULAR_PITCH_DEG)
    fig, axes = plt.subplots(2, 4, figsize=(16, 6.5), sharex=True)
    for i, (key, name) in enumerate(NODES):
        truth = [c[f"{key}_true_{a}_deg"] for a in ANGLES]
        singular = [abs(p) > near for p in truth[1]]
        if truth_q is not None:
            qt = truth_q[key]
        else:
            qt = [quat_from_euler_deg(*v) for v in zip(*truth)]
        errs = {}
        for m, _, _, _ in METHODS[1:]:
            est = [c[f"{key}_{m}_{a}_deg"] for a in ANGLES]
            e = [euler_errors_deg(v, g) for v, g in zip(zip(*est), zip(*truth))]
            errs[m] = [[v[k] for v in e] for k in range(3)]
            for k in (0, 2):  # roll and yaw: undefined apart near the singularity
                errs[m][k] = [math.nan if s else v for v, s in zip(errs[m][k], singular)]
        for j, a in enumerate(ANGLES):
            ax = axes[i][j]
            shade(ax, window)
            if j != 1 and any(singular):
                shade_spans(ax, t, singular, facecolor="none", hatch="///", edgecolor="0.75", lw=0)
            ys = []
            for m, label, style, lw in METHODS[1:]:
                ys.append(errs[m][j])
                ax.plot(t, ys[-1], style, lw=lw, label=label)
            robust_ylim(ax, t, ys, window)
            ax.axhline(0.5, color="0.5", lw=0.6, ls=":")
            ax.axhline(-0.5, color="0.5", lw=0.6, ls=":")
            ax.set_title(f"{name} {a} error")
            ax.set_ylabel("deg")
            ax.grid(True, alpha=0.3)
        ax = axes[i][3]
        shade(ax, window)
        ys = []
        for m, label, style, lw in METHODS[1:]:
            qe = list(zip(*[c[f"{m}_{key}_{q}"] for q in ("qw", "qx", "qy", "qz")]))
            split = [attitude_error_deg(e, g) for e, g in zip(qe, qt)]
            ys.append([v[0] for v in split])
            ax.plot(t, ys[-1], style, lw=lw, label=f"total {label.split()[0]}")
            if m == "after":
                for k, part, st in ((1, "heading", "C2-"), (2, "inclination", "C3-")):
                    ys.append([v[k] for v in split])
                    ax.plot(t, ys[-1], st, lw=0.7, label=f"{part} after")
        robust_ylim(ax, t, ys, window)
        ax.set_title(f"{name} rotation error (quaternions)")
        ax.set_ylabel("deg")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    for ax in axes[1]:
        ax.set_xlabel("t [s]")
    axes[0][0].legend(fontsize=8)
    fig.suptitle(job["title"] + ": errors (estimate - truth, wrapped; dotted: +-0.5 deg; "
                 f"shaded: scored; hatched: |true pitch| > {near:g} deg, roll/yaw undefined apart)")
    fig.subplots_adjust(**dict(GRID, left=0.045, wspace=0.28))
    save(fig, os.path.join(out, job["errors_png"]))


def lines_job(job, out):
    fig, ax = plt.subplots(figsize=(7, 4.2))
    x = job["x"]
    for s in job["series"]:
        y = [math.nan if v is None else v for v in s["y"]]
        err = [0.0 if v is None else v for v in s.get("yerr", [])] or None
        if err and any(e > 0 for e in err):
            ax.errorbar(x, y, yerr=err, fmt=s.get("style", "o-"), capsize=3, label=s["label"])
        else:
            ax.plot(x, y, s.get("style", "o-"), label=s["label"])
    if job.get("xticklabels"):
        ax.set_xticks(x)
        ax.set_xticklabels(job["xticklabels"], fontsize=8)
    ax.set_title(job["title"])
    ax.set_xlabel(job["xlabel"])
    ax.set_ylabel(job["ylabel"])
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.subplots_adjust(left=0.11, right=0.97, top=0.91, bottom=0.17)
    save(fig, os.path.join(out, job["png"]))


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    with open(argv[1]) as f:
        jobs = json.load(f)["jobs"]
    out = argv[2]
    for job in jobs:
        try:
            if job["type"] == "series":
                series_job(job, out)
            elif job["type"] == "lines":
                lines_job(job, out)
            elif job["type"] == "ekf_sweep":
                plot_ekf_sweep(job, out, save)
            else:
                raise ValueError("unknown job type " + job["type"])
        except Exception as e:  # name the job, then fail
            sys.stderr.write(f"plots.py: job {json.dumps(job)[:200]}: {e}\n")
            raise
        print(job.get("png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
