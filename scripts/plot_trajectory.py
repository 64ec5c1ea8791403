#!/usr/bin/env python3
"""Altitude-velocity and control profiles of reentry flights (paper Fig. 1),
and the path constraints along them.

    plot_trajectory.py --csv "no wind=out/ref.csv" --csv "wind 1=out/wind1.csv" \
        --out out/fig1_trajectory.png [--constraints-out out/constraints.png]

Each CSV is `reentry simulate --csv` output (t, H, ..., SI units, radians).
"""
import argparse
import csv
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DEG = 180.0 / math.pi


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{path}: no rows")
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def labelled(items):
    out = []
    for item in items:
        label, sep, path = item.partition("=")
        if not sep:
            raise SystemExit(f"--csv: expected LABEL=PATH, got {item!r}")
        out.append((label, read(path)))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--csv", action="append", required=True, help="LABEL=trajectory.csv (repeatable)")
    ap.add_argument("--out", required=True, help="PNG: altitude-velocity and controls")
    ap.add_argument("--constraints-out", help="PNG: q_c, n_g, q_bar along the flight with their limits")
    a = ap.parse_args()
    flights = labelled(a.csv)

    fig, ax = plt.subplots(1, 3, figsize=(15, 4.6))
    for label, d in flights:
        ax[0].plot([v / 1000 for v in d["V"]], [h / 1000 for h in d["H"]], label=label)
        ax[1].plot(d["t"], [x * DEG for x in d["alpha"]], label=label)
        ax[2].plot(d["t"], [x * DEG for x in d["sigma"]], label=label)
    ax[0].set(xlabel="groundspeed V [km/s]", ylabel="altitude H [km]", title="altitude - velocity")
    ax[1].set(xlabel="time [s]", ylabel="angle of attack alpha [deg]", title="angle of attack")
    ax[2].set(xlabel="time [s]", ylabel="bank angle sigma [deg]", title="bank angle (sign: reversals)")
    for x in ax:
        x.grid(True, alpha=0.3)
        x.legend(fontsize=8)
    fig.suptitle("HORUS-2B entry to the TAEM interface")
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)

    if a.constraints_out:
        fig, ax = plt.subplots(1, 3, figsize=(15, 4.2))
        spec = [("q_c", 1e-3, 530.0, "heat flux q_c [kW/m^2]"), ("n_g", 1.0, 2.5, "load factor n_g [g]"),
                ("q_bar", 1.0, 1e4, "dynamic pressure q_bar [Pa]")]
        for x, (key, scale, limit, name) in zip(ax, spec):
            for label, d in flights:
                x.plot(d["t"], [v * scale for v in d[key]], label=label)
            x.axhline(limit, color="red", ls="--", lw=1, label="limit")
            x.set(xlabel="time [s]", ylabel=name)
            x.grid(True, alpha=0.3)
            x.legend(fontsize=8)
        fig.suptitle("path constraints")
        fig.tight_layout()
        fig.savefig(a.constraints_out, dpi=110)


if __name__ == "__main__":
    main()
