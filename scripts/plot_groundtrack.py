#!/usr/bin/env python3
"""Ground track (latitude vs longitude) of reentry flights, with the target
point and the runway near Kourou.

    plot_groundtrack.py --csv "no wind=out/ref.csv" --out out/groundtrack.png
"""
import argparse
import csv
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DEG = 180.0 / math.pi
RUNWAY = (-53.0, 5.0)  # lon, lat [deg]
TARGET = (-53.0, 5.0 + 12000.0 / 6378137.0 * DEG)


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{path}: no rows")
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--csv", action="append", required=True, help="LABEL=trajectory.csv (repeatable)")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    fig, ax = plt.subplots(1, 2, figsize=(14, 5.2))
    for item in a.csv:
        label, sep, path = item.partition("=")
        if not sep:
            raise SystemExit(f"--csv: expected LABEL=PATH, got {item!r}")
        d = read(path)
        lon = [v * DEG for v in d["tau"]]
        lat = [v * DEG for v in d["delta"]]
        for x in ax:
            x.plot(lon, lat, label=label)
        ax[0].plot(lon[0], lat[0], "k^")
    for x in ax:
        x.plot(*TARGET, "r*", ms=12, label="target (12 km N of runway)")
        x.plot(*RUNWAY, "ks", ms=5, label="runway, Kourou")
        x.add_patch(plt.Circle(TARGET, 0.75, fill=False, color="red", ls="--", lw=1))
        x.set(xlabel="longitude [deg]", ylabel="latitude [deg]")
        x.grid(True, alpha=0.3)
        x.set_aspect("equal", adjustable="datalim")
    ax[0].set_title("ground track (entry: triangle)")
    ax[1].set_title("terminal area (circle: d = 0.75 deg)")
    ax[1].set_xlim(TARGET[0] - 6, TARGET[0] + 2)
    ax[1].set_ylim(TARGET[1] - 4, TARGET[1] + 2)
    ax[0].legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)


if __name__ == "__main__":
    main()
