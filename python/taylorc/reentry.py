"""The reentry application from Python (docs/python.md, docs/reentry.md).

simulate() flies the HORUS-2B entry exactly as `reentry simulate --json` does
(the same C++ code) and returns the same report as a dict; montecarlo()
flies a campaign as `reentry montecarlo` does and returns its rows as a NumPy
structured array.
"""

import json

from . import _paths
from ._taylorc import _reentry_montecarlo, _reentry_simulate

__all__ = ["simulate", "montecarlo", "MONTECARLO_COLUMNS", "MODELS_DIR"]

MODELS_DIR = _paths.MODELS_DIR


def _nodes(values, name):
    if values is None:
        return ""
    values = [float(v) for v in values]
    if len(values) != 6:
        raise ValueError(f"{name}: expected 6 node values in degrees, got {len(values)}")
    return ",".join(repr(v) for v in values)


def simulate(alpha=None, sigma=None, wind_seed=None, tol=1e-10, *, wind_file=None, order=0, backend="jit",
             integrator="tsi", cartesian=False, profile="reference", models_dir=None, t_max=1e4):
    """One flight to the terminal event; the report of `reentry simulate --json`.

    alpha, sigma: 6 node values each [deg] replacing the profile's (None: keep);
    wind_seed: fly horus_wind.ode with the wind generated from this seed (or
    wind_file: altitude_m,v_north,v_east,v_down); tol: relative = absolute
    tolerance; backend: jit, cpp or interp; integrator: tsi, rkf56,
    rkf56-gstop, dopri5 or rkf78; profile: reference or model.
    Keys: model, backend, integrator, tol, order, wind, outcome, status, t,
    state, H, mach, d, ..., max, violations, steps, gstops, events (docs/reentry.md).
    """
    report = _reentry_simulate(_nodes(alpha, "alpha"), _nodes(sigma, "sigma"),
                               None if wind_seed is None else int(wind_seed), wind_file or "", float(tol),
                               int(order), backend, integrator, bool(cartesian), profile,
                               models_dir or MODELS_DIR, float(t_max))
    return json.loads(report)


# The columns of `reentry montecarlo --out` (apps/reentry/campaign_csv.hpp), in order.
_INT_COLUMNS = {"index", "wind_seed", "violations", "steps", "gstops"}
_TEXT_COLUMNS = {"outcome", "status"}
MONTECARLO_COLUMNS = (["index"] + [f"alpha{i}" for i in range(1, 7)] + [f"sigma{i}" for i in range(1, 7)] +
                      ["wind_seed", "outcome", "status", "t", "H", "mach", "d_deg", "r", "tau", "delta", "V",
                       "gamma", "chi", "Q", "q_c_max", "n_g_max", "q_bar_max", "violations", "steps", "gstops",
                       "cpu_us"])


def montecarlo(n, seed=1, *, wind=False, controls="dispersed", alpha_spread=2.0, sigma_spread=10.0, tol=1e-10,
               order=0, integrator="tsi", backend="jit", cartesian=False, jit_shape="auto", models_dir=None,
               t_max=1e4, threads=0):
    """A Monte Carlo campaign: the rows of `reentry montecarlo --out` as a NumPy structured array.

    Trajectory i depends on (the options, seed, i) only, as in the CLI: row i
    equals the CLI's row i bit for bit (but cpu_us, the flight's CPU time).
    Fields: the CSV's columns (MONTECARLO_COLUMNS; outcome and status as str).
    threads: 0 uses every core. Ctrl-C interrupts between blocks of flights.
    """
    import numpy as np
    cols = _reentry_montecarlo(int(n), int(seed), bool(wind), controls, float(alpha_spread), float(sigma_spread),
                               float(tol), int(order), integrator, backend, bool(cartesian), jit_shape,
                               models_dir or MODELS_DIR, float(t_max), int(threads))
    width = max([len(s) for s in cols["outcome"] + cols["status"]] + [1])
    dtype = [(c, "i8" if c in _INT_COLUMNS else (f"U{width}" if c in _TEXT_COLUMNS else "f8"))
             for c in MONTECARLO_COLUMNS]
    rows = np.zeros(int(n), dtype=dtype)
    for c in MONTECARLO_COLUMNS:
        rows[c] = cols[c]
    return rows
