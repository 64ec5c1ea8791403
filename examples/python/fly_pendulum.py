#!/usr/bin/env python3
"""Fly a pendulum written in taylorc's model language and plot it.

    PYTHONPATH=build/python python3 examples/python/fly_pendulum.py --output pendulum.png

A large-amplitude pendulum (theta0 = 170 deg) against its small-angle
approximation, on a grid from the integrator's dense output; the energy
drift shows the integration error (docs/python.md).
"""

import argparse
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import taylorc  # noqa: E402

MODEL = """
model pendulum
param g = 9.81
param l = 1.0
param theta0 = 1.0
state theta = theta0
state omega = 0
der theta = omega
der omega = -g / l * sin(theta)
output energy = omega^2 / 2 - g / l * cos(theta)
event turn: omega down -> record
"""


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", default="pendulum.png", help="the PNG to write")
    parser.add_argument("--t-end", type=float, default=10.0)
    args = parser.parse_args()

    model = taylorc.compile(MODEL, "pendulum.ode")
    theta0 = math.radians(170.0)
    ig = model.integrator(tol=1e-15, params={"theta0": theta0})
    e0 = ig.outputs["energy"]
    ts, X = ig.propagate_grid(np.linspace(0.0, args.t_end, 1001))
    drift = abs(ig.outputs["energy"] - e0) / abs(e0)
    turns = [t for name, t, _ in ig.events if name == "turn"]
    print(f"pendulum: {len(ts)} points to t = {ts[-1]}, {len(turns)} turning points, "
          f"relative energy drift {drift:.2e}")
    if drift > 1e-12:
        raise SystemExit(f"energy drift {drift:.2e} above 1e-12")

    small = theta0 * np.cos(math.sqrt(9.81) * ts)
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(ts, np.degrees(X[:, 0]), label="taylorc (theta0 = 170 deg)")
    ax.plot(ts, np.degrees(small), "--", label="small-angle approximation")
    ax.plot(turns, [math.degrees(theta0)] * len(turns), "k.", label="turning points (events)")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("theta [deg]")
    ax.legend(loc="lower left")
    fig.tight_layout()
    fig.savefig(args.output, dpi=100)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
