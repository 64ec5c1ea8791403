#!/usr/bin/env python3
"""Error growth along the no-wind flight (paper Fig. 4): relative differences
(RKF5(6) - TSI) / TSI of altitude H and velocity V without and with G-stop in
RKF, with the discontinuities marked (G-stops of the atmosphere layers, of
Mach 20, of the control tables, of the guidance dead band; bank reversals).

    reentry compare --csv out/fig4.csv          # also writes out/fig4_marks.csv
    plot_compare.py --csv out/fig4.csv --out out/fig4_compare.png
"""
import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLUMNS = ["t", "H", "V", "dH_rkf56", "dV_rkf56", "dH_rkf56_gstop", "dV_rkf56_gstop"]

# Mark classes: (label, colour, line style), by the mark's kind and text.
CLASSES = {
    "atmosphere": ("US76 layer (H)", "tab:green", "--"),
    "mach": ("Mach 20 (aerodynamics)", "tab:purple", "--"),
    "table": ("control-table knot (alpha, sigma)", "tab:gray", ":"),
    "wind": ("wind-table knot", "tab:cyan", ":"),
    "guidance": ("dead-band switch (d)", "tab:olive", "-."),
    "reversal": ("bank reversal", "tab:red", "-"),
    "other": ("other G-stop", "black", ":"),
}


def read_rows(path, columns):
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            missing = [c for c in columns if c not in (reader.fieldnames or [])]
            if missing:
                raise SystemExit(f"{path}: missing column(s) {', '.join(missing)}")
            rows = list(reader)
    except OSError as e:
        raise SystemExit(f"{path}: {e.strerror}")
    return rows


def read_figure(path):
    rows = read_rows(path, COLUMNS)
    if not rows:
        raise SystemExit(f"{path}: no rows")
    try:
        return {k: [float(r[k]) for r in rows] for k in COLUMNS}
    except ValueError as e:
        raise SystemExit(f"{path}: {e}")


def classify(kind, what):
    if kind == "reversal":
        return "reversal"
    if what.startswith("H = "):
        return "atmosphere"
    if what.startswith("Mach = "):
        return "mach"
    if what.startswith("d = "):
        return "guidance"
    if "knot" in what:
        return "wind" if what.startswith("wind") else "table"
    return "other"


def read_marks(path):
    marks = {}  # time -> class (one line per time: the three US76 definitions switch together)
    for r in read_rows(path, ["t", "kind", "what"]):
        try:
            t = float(r["t"])
        except ValueError as e:
            raise SystemExit(f"{path}: {e}")
        marks.setdefault(t, classify(r["kind"], r["what"]))
    return marks


def default_marks_path(csv_path):
    stem, _ = os.path.splitext(csv_path)
    return stem + "_marks.csv"


def floor(values, tiny):
    # log axis: exact zeros (identical values) drawn at `tiny`
    return [max(abs(v), tiny) for v in values]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--csv", required=True, help="reentry compare --csv output")
    ap.add_argument("--marks", help="its discontinuities (default: <stem>_marks.csv)")
    ap.add_argument("--out", required=True, help="PNG to write")
    ap.add_argument("--floor", type=float, default=1e-17, help="smallest difference drawn (log axis)")
    ap.add_argument("--title", default="RKF5(6) vs TSI along the no-wind flight")
    a = ap.parse_args()
    if not a.floor > 0:
        ap.error("--floor must be positive")
    d = read_figure(a.csv)
    marks = read_marks(a.marks or default_marks_path(a.csv))

    fig, ax = plt.subplots(2, 1, figsize=(12, 8), sharex=True)
    for x, q, name in zip(ax, ["H", "V"], ["altitude H", "velocity V"]):
        x.semilogy(d["t"], floor(d[f"d{q}_rkf56"], a.floor), color="tab:blue", lw=1.3, label="RKF5(6) without G-stop")
        x.semilogy(d["t"], floor(d[f"d{q}_rkf56_gstop"], a.floor), color="tab:orange", lw=1.3,
                   label="RKF5(6) with G-stop")
        seen = set()
        for t, cls in sorted(marks.items()):
            label, color, ls = CLASSES[cls]
            x.axvline(t, color=color, ls=ls, lw=0.9, alpha=0.8, label=label if cls not in seen else None)
            seen.add(cls)
        x.set(ylabel=f"|(RKF - TSI) / TSI| of {q}", title=name)
        x.set_ylim(bottom=a.floor)
        x.grid(True, which="major", alpha=0.3)
    ax[1].set_xlabel("time [s]")
    ax[0].legend(fontsize=8, loc="upper left", ncol=2)
    fig.suptitle(a.title)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)


if __name__ == "__main__":
    main()
