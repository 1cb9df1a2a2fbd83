#!/usr/bin/env python3
"""Sensitivity plot of an `armtwin tune` run: the objective along each tuned parameter through the
optimum (others held). Usage: plot_sensitivity.py sensitivity.csv sensitivity.png"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "report"))
from atomic_save import save_figure  # noqa: E402


def main(src, dst):
    rows = list(csv.DictReader(open(src)))
    params = []
    for r in rows:
        if r["param"] not in params:
            params.append(r["param"])
    fig, axes = plt.subplots(1, len(params), figsize=(4 * len(params), 3.4), squeeze=False)
    for ax, p in zip(axes[0], params):
        pts = sorted((float(r["value"]), float(r["objective"]), r["is_optimum"] == "1")
                     for r in rows if r["param"] == p)
        xs = [x for x, _, _ in pts]
        ax.plot(xs, [y for _, y, _ in pts], "o-", ms=3)
        for x, y, opt in pts:
            if opt:
                ax.plot([x], [y], "r*", ms=12, label="optimum")
        if min(xs) > 0 and max(xs) / min(xs) > 20:
            ax.set_xscale("log")
        unit = next((r.get("unit", "") for r in rows if r["param"] == p), "")
        ax.set_xlabel(f"{p} [{unit}]" if unit else p)
        ax.set_ylabel("objective")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    fig.suptitle(os.path.basename(os.path.dirname(os.path.abspath(src))) or "sensitivity")
    fig.tight_layout()
    save_figure(fig, dst, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
