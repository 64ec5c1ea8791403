"""Events and G-stops, and tables from NumPy arrays, against closed forms."""

import math

import numpy as np
import pytest

import taylorc

BALL = """
model ball
param g = 9.81
param c = 0.8
state h = 10
state v = 2
mode bounces = 0
der h = v
der v = -g
event bounce: h down -> v = -c * v, bounces = bounces + 1
event apex: v down -> record
event timeout: t - 5 up -> stop
"""


def test_bouncing_ball_events_against_closed_form():
    m = taylorc.compile(BALL)
    ig = m.integrator(tol=1e-15)
    res = ig.propagate_until(100.0)
    assert res.status == "stopped" and res.outcome == "timeout" and res.t == pytest.approx(5.0, abs=1e-14)
    g, c, h0, v0 = 9.81, 0.8, 10.0, 2.0
    v1 = math.sqrt(v0 * v0 + 2 * g * h0)  # the speed at the first impact
    t1 = (v0 + v1) / g  # then flights of 2 c^k v1 / g, apexes half way
    bounces = [t1, t1 + 2 * c * v1 / g]
    apexes = [v0 / g, t1 + c * v1 / g, bounces[1] + c * c * v1 / g]
    log = ig.events
    assert [name for name, _, kind in log] == ["apex", "bounce", "apex", "bounce", "apex", "timeout"]
    assert {kind for _, _, kind in log} == {"event"}
    np.testing.assert_allclose([t for name, t, _ in log if name == "bounce"], bounces, rtol=0, atol=1e-13)
    np.testing.assert_allclose([t for name, t, _ in log if name == "apex"], apexes, rtol=0, atol=1e-12)
    assert ig.modes == {"bounces": 2.0}
    assert res.n_events == 6


def test_linear_table_from_numpy_is_integrated_exactly():
    m = taylorc.compile("""
model quad
table f(s)
state s = 0
state y = 0
der s = 1
der y = f(s)
""")
    x = np.linspace(0.0, 4.0, 9)
    y = np.sin(x)
    ig = m.integrator(tol=1e-15, tables={"f": ("linear", x, y)})
    res = ig.propagate_until(4.5)
    assert res.ok
    # The integral of the piecewise-linear function (the trapezoidal rule),
    # then the end value held beyond the last knot.
    assert abs(ig.state[1] - (np.sum((y[1:] + y[:-1]) / 2 * np.diff(x)) + 0.5 * y[-1])) < 1e-14
    assert ig.gstops["table"] == 8  # every knot crossed is a G-stop
    assert [kind for _, _, kind in ig.events] == ["table"] * 8
    np.testing.assert_allclose([t for _, t, _ in ig.events], x[1:], rtol=0, atol=1e-14)


def test_spline_and_coefficient_tables():
    m = taylorc.compile("model q\ntable f(s)\nstate s = 0\nstate y = 0\nder s = 1\nder y = f(s)\n")
    knots = np.array([0.0, 1.0, 3.0])
    coeffs = np.array([[1.0, 0.0, 0.0, 0.0], [2.0, 1.0, 0.0, 0.0]])  # 1, then 2 + (s - 1)
    ig = m.integrator(tables={"f": ("coeffs", knots, coeffs)})
    ig.propagate_until(3.0)
    assert abs(ig.state[1] - (1.0 + 2.0 * 2 + 2.0)) < 1e-13
    # A natural spline through points of a straight line is that line.
    ig = m.integrator(tables={"f": ("spline", [0, 1, 2, 3], [0.0, 2.0, 4.0, 6.0])})
    ig.propagate_until(3.0)
    assert abs(ig.state[1] - 9.0) < 1e-13


def test_table_errors():
    m = taylorc.compile("model q\ntable f(s)\nstate s = 0\nder s = f(s)\n")
    with pytest.raises(ValueError, match="table 'f' has no data"):
        m.integrator()
    with pytest.raises(ValueError, match="no table 'g'"):
        m.integrator(tables={"f": ("linear", [0, 1], [0, 1]), "g": ("linear", [0, 1], [0, 1])})
    with pytest.raises(ValueError, match=r"table f: .*x must increase strictly \(x\[2\] <= x\[1\]\)"):
        m.integrator(tables={"f": ("pchip", [0, 2, 1], [0, 1, 2])})
    with pytest.raises(ValueError, match="unknown kind 'cubic'"):
        m.integrator(tables={"f": ("cubic", [0, 1], [0, 1])})
