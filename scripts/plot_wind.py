#!/usr/bin/env python3
"""Wind profile processing (paper Fig. 2): 2-km samples (mean + correlated
perturbation), their 5-point moving average, and the natural cubic spline
through it, per component.

    reentry wind --seed 1 --csv out/wind_samples.csv --fine out/wind_fine.csv
    plot_wind.py --samples out/wind_samples.csv --fine out/wind_fine.csv --out out/fig2_wind.png
"""
import argparse
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{path}: no rows")
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", required=True, help="reentry wind --csv output")
    ap.add_argument("--fine", required=True, help="reentry wind --fine output")
    ap.add_argument("--out", required=True)
    ap.add_argument("--title", default="wind profile")
    a = ap.parse_args()
    s, f = read(a.samples), read(a.fine)
    z = [v / 1000 for v in s["altitude_m"]]
    zf = [v / 1000 for v in f["altitude_m"]]
    fig, ax = plt.subplots(1, 3, figsize=(14, 6), sharey=True)
    for x, comp in zip(ax, ["north", "east", "down"]):
        x.plot(s["mean_" + comp], z, "k--", lw=1, label="mean")
        x.plot(s["raw_" + comp], z, "o", ms=3.5, mfc="none", color="tab:gray", label="samples (mean + perturbation)")
        x.plot(s["smooth_" + comp], z, "s", ms=3, color="tab:blue", label="5-point moving average")
        x.plot(f["v_" + comp], zf, "-", lw=1.2, color="tab:orange", label="natural cubic spline")
        x.set(xlabel=f"V_W,{comp} [m/s]", title=comp)
        x.grid(True, alpha=0.3)
    ax[0].set_ylabel("altitude [km]")
    ax[0].legend(fontsize=8, loc="upper left")
    fig.suptitle(a.title)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)


if __name__ == "__main__":
    main()
