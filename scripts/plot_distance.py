#!/usr/bin/env python3
"""Angular distance to the target along reentry flights (paper Fig. 3),
with the TAEM distance (0.75 deg) and, from the JSON reports, the bank
reversals.

    plot_distance.py --csv "no wind=out/ref.csv" --json "no wind=out/ref.json" --out out/fig3_distance.png
"""
import argparse
import csv
import json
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


def pairs(items, what):
    out = {}
    for item in items or []:
        label, sep, path = item.partition("=")
        if not sep:
            raise SystemExit(f"{what}: expected LABEL=PATH, got {item!r}")
        out[label] = path
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--csv", action="append", required=True, help="LABEL=trajectory.csv (repeatable)")
    ap.add_argument("--json", action="append", help="LABEL=report.json: bank reversals marked")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    reports = pairs(a.json, "--json")
    fig, ax = plt.subplots(1, 2, figsize=(13, 4.6))
    for i, (label, path) in enumerate(pairs(a.csv, "--csv").items()):
        d = read(path)
        color = f"C{i}"
        dist = [v * DEG for v in d["d"]]
        ax[0].plot(d["t"], dist, color=color, label=label)
        ax[1].plot(d["t"], dist, color=color, label=label)
        if label in reports:
            with open(reports[label]) as f:
                rep = json.load(f)
            for k, t in enumerate(rep.get("bank_reversals", [])):
                for x in ax:
                    x.axvline(t, color=color, ls=":", lw=1, label="bank reversal" if k == 0 and x is ax[0] else None)
    for x in ax:
        x.axhline(0.75, color="red", ls="--", lw=1, label="TAEM interface (0.75 deg)")
        x.set(xlabel="time [s]", ylabel="distance to target d [deg]")
        x.grid(True, alpha=0.3)
    ax[0].set_title("distance to target")
    ax[1].set_title("last 400 s")
    tmax = max(read(p)["t"][-1] for p in pairs(a.csv, "--csv").values())
    ax[1].set_xlim(tmax - 400, tmax + 5)
    ax[1].set_ylim(0, 12)
    ax[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)


if __name__ == "__main__":
    main()
