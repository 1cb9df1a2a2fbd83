#!/usr/bin/python3
"""Plots the Allan deviation curves that write_allan_csv (sim/sensors/identify.hpp) wrote.

One log-log panel per path (gyro, accel): the measured Allan deviation of each axis as markers,
the fitted model AVAR = N^2/tau + sigma_gm^2 g(tau; tau_gm) + K^2 tau/3 as a line, and the
identified N, B and K per axis in the legend ("-" where the data do not resolve a term, with the
upper bound the curve sets). Dashed grey lines are the x axis' white-noise and random-walk lines,
marked where N (tau = 1 s) and K (tau = 3 s) are read off; dotted lines are the floors 0.664 B of
the axes that resolve B; the vertical line is the shortest fitted tau.

    /usr/bin/python3 sim/sensors/plot_allan.py allan.csv allan.png [--title TEXT]
"""
import argparse
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "experiments", "report"))
from atomic_save import save_figure  # noqa: E402

PATHS = ("gyro", "accel")
SUFFIX = {"gyro": "_rad_s", "accel": "_m_s2"}  # the unit in each column's name
AXES = "xyz"
COLOURS = {"x": "tab:red", "y": "tab:green", "z": "tab:blue"}


def read_csv(path):
    """The comment lines' fit figures per curve, and the columns by name."""
    fits, header, rows = {}, None, []
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            if line.startswith("#"):
                words = line[1:].split()
                fits[words[0]] = dict(w.split("=", 1) for w in words[1:])
                continue
            if header is None:
                header = line.split(",")
                continue
            rows.append([float(c) for c in line.split(",")])
    if header is None or not rows:
        sys.exit(f"{path}: no data rows")
    cols = {name: [r[i] for r in rows] for i, name in enumerate(header)}
    return fits, cols


def label(axis, fit):
    """Legend text of one axis: N, B, K with units; '-' and the bound where not resolved."""
    unit = fit["unit"]
    n, b, k = float(fit["N_analog"]), float(fit["B"]), float(fit["K"])
    b_text = f"B={b:.3g}" if b > 0 else f"B: - (<{float(fit['B_bound']):.2g})"
    k_text = f"K={k:.3g}" if k > 0 else f"K: - (<{float(fit['K_bound']):.2g})"
    tau = float(fit["gm_tau"])
    tau_text = f", tau_gm={tau:.3g} s" if b > 0 else ""
    return f"{axis}: N={n:.3g} {unit}/sqrtHz, {b_text} {unit}{tau_text}, {k_text} {unit}/sqrt(s)"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("png")
    ap.add_argument("--title", default="")
    args = ap.parse_args()
    fits, cols = read_csv(args.csv)
    tau = cols["tau_s"]

    fig, panels = plt.subplots(1, 2, figsize=(14, 6))
    for panel, path in zip(panels, PATHS):
        for axis in AXES:
            name = f"{path}_{axis}"
            measured = [(t, v) for t, v in zip(tau, cols[name + SUFFIX[path]])
                        if math.isfinite(v) and v > 0]
            if not measured:
                continue
            panel.loglog(*zip(*measured), "o", ms=3, color=COLOURS[axis],
                         label=label(axis, fits[name]))
            panel.loglog(tau, cols[name + "_fit" + SUFFIX[path]], "-", lw=1.2, color=COLOURS[axis])
        # The conventional read-outs of the x axis: N at tau = 1 s, K at tau = 3 s.
        fit = fits[f"{path}_x"]
        n, k = float(fit["N"]), float(fit["K"])
        if n > 0:
            panel.loglog(tau, [n / math.sqrt(t) for t in tau], "--", lw=0.8, color="grey")
            panel.plot([1.0], [n], "s", color="grey", ms=5)
        if k > 0:
            long_tau = [t for t in tau if t >= 0.3]
            panel.loglog(long_tau, [k * math.sqrt(t / 3.0) for t in long_tau], "--", lw=0.8,
                         color="grey")
            panel.plot([3.0], [k], "^", color="grey", ms=5)
        # The flicker floor 0.664 B of every axis that resolves B.
        for axis in AXES:
            b = float(fits[f"{path}_{axis}"]["B"])
            if b > 0:
                panel.axhline(0.664 * b, ls=":", lw=0.8, color=COLOURS[axis])
        panel.axvline(float(fit["fit_min_tau"]), color="lightgrey", lw=0.8)
        panel.set_xlabel("tau [s]")
        panel.set_ylabel(f"Allan deviation [{fit['unit']}]")
        panel.set_title(f"{path}: markers measured, lines fitted")
        panel.grid(True, which="both", alpha=0.3)
        panel.legend(fontsize=7, loc="lower left")
    if args.title:
        fig.suptitle(args.title)
    fig.tight_layout()
    save_figure(fig, args.png, dpi=120)


if __name__ == "__main__":
    main()
