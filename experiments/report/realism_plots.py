"""One realism plot: each filter's total error over time on a recording (solid) and on its
synthetic twin (dashed), from the two CSVs `armtwin realism` writes per trial.

usage: realism_plots.py errors_real.csv errors_synthetic.csv out.png title
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from atomic_save import save_figure  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], rows[1:]
    cols = {h: [float(r[i]) for r in data] for i, h in enumerate(header)}
    return header[1:], cols


def main():
    real_csv, synth_csv, out_png, title = sys.argv[1:5]
    names, real = read(real_csv)
    _, synth = read(synth_csv)
    fig, axes = plt.subplots(len(names), 1, figsize=(10, 2.2 * len(names)), sharex=True,
                             squeeze=False)
    for ax, name in zip(axes[:, 0], names):
        ax.plot(real["t_s"], real[name], lw=0.8, color="tab:blue", label="real")
        ax.plot(synth["t_s"], synth[name], lw=0.8, ls="--", color="tab:orange",
                label="synthetic (seed 0)")
        ax.set_ylabel("total error [deg]")
        ax.set_title(name.replace("_total_deg", ""), fontsize=9, loc="left")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(loc="upper right", fontsize=8)
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    save_figure(fig, out_png, dpi=90)


if __name__ == "__main__":
    main()
