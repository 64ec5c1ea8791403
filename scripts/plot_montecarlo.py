#!/usr/bin/env python3
"""Monte Carlo campaign plots (reentry montecarlo --out): the landing
footprint (final longitude/latitude, coloured by outcome) on the reference
ground track, and histograms of the q_c, n_g and q_bar maxima and of the
heat load, with the path-constraint limits.

    plot_montecarlo.py --csv out/mc.csv [--track out/reference.csv] \
        --footprint out/mc_footprint.png --histograms out/mc_histograms.png
"""
import argparse
import csv
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DEG = 180.0 / math.pi
TARGET = (-53.0, 5.0 + 12000.0 / 6378137.0 * DEG)  # lon, lat [deg]
LIMITS = {"q_c_max": 530.0, "n_g_max": 2.5, "q_bar_max": 10000.0}  # kW/m^2, g, Pa
COLOURS = {"taem": "tab:green", "low_mach": "tab:orange", "miss": "tab:red", "skip_out": "tab:purple",
           "ground": "tab:brown", "t_max": "tab:gray", "error": "black"}


def read_rows(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{path}: no rows")
    return rows


def footprint(rows, track, out, title):
    fig, ax = plt.subplots(figsize=(8, 6))
    if track:
        with open(track, newline="") as f:
            t = list(csv.DictReader(f))
        ax.plot([float(r["tau"]) * DEG for r in t], [float(r["delta"]) * DEG for r in t], color="0.6", lw=1,
                label="reference ground track")
    by_outcome = {}
    for r in rows:
        by_outcome.setdefault(r["outcome"], []).append(r)
    for outcome, rs in sorted(by_outcome.items(), key=lambda kv: -len(kv[1])):
        ax.scatter([float(r["tau"]) * DEG for r in rs], [float(r["delta"]) * DEG for r in rs], s=8,
                   color=COLOURS.get(outcome, None), label=f"{outcome} ({len(rs)})")
    ax.plot(*TARGET, marker="*", color="k", ms=12, ls="", label="TAEM target")
    ax.set_xlabel("longitude [deg]")
    ax.set_ylabel("latitude [deg]")
    ax.set_title(title)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def histograms(rows, out, title):
    terminal = [r for r in rows if r["status"] == "stopped"]
    quantities = [("q_c_max", 1e-3, "max heat flux q_c [kW/m^2]"), ("n_g_max", 1.0, "max load factor n_g [g]"),
                  ("q_bar_max", 1.0, "max dynamic pressure q_bar [Pa]"), ("Q", 1e-6, "heat load Q [MJ/m^2]")]
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5))
    for ax, (key, scale, label) in zip(axes.flat, quantities):
        v = [float(r[key]) * scale for r in terminal if math.isfinite(float(r[key]))]
        ax.hist(v, bins=max(10, min(60, len(v) // 5)), color="tab:blue", alpha=0.8)
        if key in LIMITS:
            ax.axvline(LIMITS[key], color="tab:red", ls="--", label="limit")
            ax.legend(fontsize=8)
        ax.set_xlabel(label)
        ax.set_ylabel("trajectories")
        ax.grid(alpha=0.3)
    fig.suptitle(f"{title}: {len(terminal)} of {len(rows)} flights ended on a model event")
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--csv", required=True, help="reentry montecarlo --out file")
    ap.add_argument("--track", help="a trajectory CSV (reentry simulate --csv) to draw under the footprint")
    ap.add_argument("--footprint", required=True)
    ap.add_argument("--histograms", required=True)
    ap.add_argument("--title", default="Monte Carlo campaign")
    a = ap.parse_args()
    rows = read_rows(a.csv)
    footprint(rows, a.track, a.footprint, a.title)
    histograms(rows, a.histograms, a.title)


if __name__ == "__main__":
    main()
