"""The reentry application from Python (docs/python.md, docs/reentry.md).

simulate() flies the HORUS-2B entry exactly as `reentry simulate --json` does
(the same C++ code) and returns the same report as a dict.
"""

import json

from . import _paths
from ._taylorc import _reentry_simulate

__all__ = ["simulate", "MODELS_DIR"]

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
