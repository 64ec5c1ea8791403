"""taylorc: Taylor-series integration of ODE models with G-stop (docs/python.md).

    import numpy as np, taylorc
    m = taylorc.compile('''
    model osc
    param k = 1.0
    state x = 1
    state v = 0
    der x = v
    der v = -k * x
    ''')
    ig = m.integrator(tol=1e-14, params={"k": 4.0})
    ts, X = ig.propagate_grid(np.linspace(0.0, 10.0, 101))   # X.shape == (101, 2)

Errors in a model raise taylorc.CompileError (a ValueError) whose text is the
diagnostic: file:line:col, the line and a caret under the column.
"""

from ._taylorc import CompileError, Integrator, Model, Result, compile, load
from . import reentry

__all__ = ["CompileError", "Integrator", "Model", "Result", "compile", "load", "reentry"]
