#!/usr/bin/env python3
"""Work-precision diagram (reentry workprecision --json): final-state error
against the high-precision reference vs CPU time per trajectory, log-log,
one line per method over the tolerances (the DiffEqBenchmarks style).

    plot_workprecision.py --json out/workprecision.json --out out/workprecision.png
"""
import argparse
import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    with open(a.json) as f:
        d = json.load(f)
    series = {}
    for p in d["points"]:
        series.setdefault(p["method"], []).append(p)
    fig, ax = plt.subplots(figsize=(8, 6))
    floor = 1e-17  # errors of exactly 0 on a log axis
    for method, pts in series.items():
        pts.sort(key=lambda p: -p["tol"])
        x = [max(p["error_median"], floor) for p in pts]
        y = [p["cpu_us"] for p in pts]
        (line,) = ax.loglog(x, y, marker="o", label=method)
        for p, xi, yi in zip(pts, x, y):
            ax.annotate(f"{p['tol']:.0e}", (xi, yi), fontsize=6, color=line.get_color(),
                        xytext=(3, 3), textcoords="offset points")
    ax.set_xlabel("final-state error vs reference (median over trajectories, max over H, tau, delta, V_G, Q)")
    ax.set_ylabel("CPU time per trajectory [us]")
    wind = "with wind" if d.get("wind") else "no wind"
    ax.set_title(f"HORUS work-precision, {d['n']} random trajectories, {wind}")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)


if __name__ == "__main__":
    main()
