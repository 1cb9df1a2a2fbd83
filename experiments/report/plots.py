#!/usr/bin/env python3
"""Plots of the armtwin experiment suite (matplotlib, Agg backend: no display needed).

Usage: plots.py JOBS.json OUT_DIR

JOBS.json holds {"jobs": [...]}, written by the C++ suite (experiments/suite/report.cpp); paths in
it are relative to OUT_DIR. Job types:
  series: {"csv", "png", "errors_png", "title", "window": [t0, t1] (optional)}
      a run's series.csv (columns: experiments/runner/runner.cpp, docs/metrics.md): one figure of
      each node's roll, pitch and yaw (truth, before = Mahony, after = Mahony-EKF), one of their
      errors (estimate - truth, wrapped to +-180 deg), like the paper's Figs. 5-7.
  lines: {"png", "title", "xlabel", "ylabel", "x", "xticklabels", "series": [{"label", "style",
      "y", "yerr"}]}: a summary figure (ours beside the paper's).
Files are written to a temporary name and renamed.
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

NODES = [("ua", "upper arm"), ("fa", "forearm")]
ANGLES = ["roll", "pitch", "yaw"]
METHODS = [("true", "truth", "k-", 1.6), ("before", "before (Mahony)", "C1--", 1.0),
           ("after", "after (Mahony-EKF)", "C0-", 1.0)]
GRID = dict(left=0.06, right=0.99, top=0.90, bottom=0.08, wspace=0.25, hspace=0.25)
METADATA = {"Software": None}  # keep the PNGs byte-identical between runs


def save(fig, path):
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=90, metadata=METADATA)
    plt.close(fig)
    os.replace(tmp, path)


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

    fig, axes = plt.subplots(2, 3, figsize=(13, 6.5), sharex=True)
    for i, (key, name) in enumerate(NODES):
        for j, a in enumerate(ANGLES):
            ax = axes[i][j]
            shade(ax, window)
            truth = c[f"{key}_true_{a}_deg"]
            errs = []
            for m, label, style, lw in METHODS[1:]:
                est = c[f"{key}_{m}_{a}_deg"]
                errs.append([wrap180(e - g) for e, g in zip(est, truth)])
                ax.plot(t, errs[-1], style, lw=lw, label=label)
            robust_ylim(ax, t, errs, window)
            ax.axhline(0.5, color="0.5", lw=0.6, ls=":")
            ax.axhline(-0.5, color="0.5", lw=0.6, ls=":")
            ax.set_title(f"{name} {a} error")
            ax.set_ylabel("deg")
            ax.grid(True, alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("t [s]")
    axes[0][0].legend(fontsize=8)
    fig.suptitle(job["title"] + ": errors (estimate - truth; dotted: +-0.5 deg; shaded: scored)")
    fig.subplots_adjust(**GRID)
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
            else:
                raise ValueError("unknown job type " + job["type"])
        except Exception as e:  # name the job, then fail
            sys.stderr.write(f"plots.py: job {json.dumps(job)[:200]}: {e}\n")
            raise
        print(job.get("png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
