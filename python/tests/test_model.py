"""A model from a string: names, parameters, the closed-form solution, jets."""

import math

import numpy as np
import pytest

import taylorc


def test_names_in_kernel_order(oscillator):
    assert oscillator.name == "osc"
    assert oscillator.states == ["x", "v"]
    assert oscillator.params == ["w"]
    assert oscillator.outputs == ["energy"]
    assert oscillator.events == ["crossing"]
    assert oscillator.param_defaults == {"w": 2.0}


def test_harmonic_oscillator_against_closed_form(oscillator):
    for backend in ("jit", "interp"):
        ig = oscillator.integrator(tol=1e-15, params={"w": 3.0}, backend=backend)
        res = ig.propagate_until(10.0)
        assert res.status == "success" and res.outcome == "t_end" and res.ok
        assert res.t == 10.0 and ig.t == 10.0 and res.steps > 10
        x = ig.state
        assert isinstance(x, np.ndarray) and x.shape == (2,)
        assert abs(x[0] - math.cos(30.0)) < 1e-13
        assert abs(x[1] + 3.0 * math.sin(30.0)) < 1e-12
        assert abs(ig.outputs["energy"] - 4.5) < 1e-13


def test_grid_shape_and_values(oscillator):
    ig = oscillator.integrator(tol=1e-14)
    grid = np.linspace(0.0, 5.0, 101)
    ts, X = ig.propagate_grid(grid)
    assert X.shape == (101, 2)
    np.testing.assert_array_equal(ts, grid)
    np.testing.assert_allclose(X[:, 0], np.cos(2.0 * grid), rtol=0, atol=1e-12)
    np.testing.assert_allclose(X[:, 1], -2.0 * np.sin(2.0 * grid), rtol=0, atol=1e-12)


def test_array_parameters_and_initial_state():
    m = taylorc.compile("""
model decay
param k[2] = [1.0, 2.0]
param a = 3
state x = a
state y = 2 * a
der x = -k[0] * x
der y = -k[1] * y
""")
    np.testing.assert_array_equal(m.initial_state(), [3.0, 6.0])
    np.testing.assert_array_equal(m.initial_state({"a": 1.5}), [1.5, 3.0])
    ig = m.integrator(tol=1e-15, params={"k": np.array([0.5, 0.25])})
    ig.propagate_until(2.0)
    np.testing.assert_allclose(ig.state, [3 * math.exp(-1.0), 6 * math.exp(-0.5)], rtol=1e-14)
    ig = m.integrator(state={"y": 1.0})
    np.testing.assert_array_equal(ig.state, [3.0, 1.0])


def test_jet_of_exp_is_one_over_factorial():
    m = taylorc.compile("model e\nparam c = 1\nstate x = 1\nder x = c * x\n")
    for backend in ("jit", "interp"):
        j = m.jet(order=20, state=[2.0], params={"c": 0.5}, backend=backend)
        assert j.shape == (1, 21)
        expected = [2.0 * 0.5**k / math.factorial(k) for k in range(21)]
        np.testing.assert_allclose(j[0], expected, rtol=1e-15, atol=0)


def test_jet_refuses_piecewise_models():
    m = taylorc.compile("model p\nstate x = 1\nlet f = piecewise(x) { < 0 : 1  else : 2 }\nder x = f\n")
    with pytest.raises(ValueError, match="piecewise"):
        m.jet(order=3)
