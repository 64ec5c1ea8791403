"""Integration control from Python: the GIL, Ctrl-C, step limits, backends."""

import _thread
import threading
import time

import numpy as np
import pytest

import taylorc


def test_ctrl_c_interrupts_a_long_integration_and_the_gil_is_released(oscillator):
    ig = oscillator.integrator(tol=1e-15, max_steps=0)
    ticks = []

    def ctrl_c():  # runs only if the integration released the GIL
        ticks.append(time.monotonic())
        _thread.interrupt_main()

    timer = threading.Timer(0.3, ctrl_c)
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        ig.propagate_until(1e12)  # hours of steps
    timer.join()
    assert ticks, "the timer thread never ran: the GIL was held"
    assert time.monotonic() - ticks[0] < 5.0
    assert 0.0 < ig.t < 1e12  # interrupted between chunks, the state is consistent
    assert abs(ig.outputs["energy"] - 2.0) < 1e-9


def test_max_steps_is_exact(oscillator):
    for limit in (7, 1000, 2500):
        ig = oscillator.integrator(tol=1e-15, max_steps=limit)
        res = ig.propagate_until(1e6)
        assert res.status == "max-steps" and not res.ok
        assert res.steps == limit


def test_chunked_integration_is_one_integration(oscillator):
    # 1000-step chunks (signal checks) against one call per step budget.
    a = oscillator.integrator(tol=1e-15)
    b = oscillator.integrator(tol=1e-15, max_steps=1_000_003)  # gcd 1: one-step chunks
    ra, rb = a.propagate_until(3000.0), b.propagate_until(3000.0)
    assert ra.steps == rb.steps > 2000
    np.testing.assert_array_equal(a.state, b.state)
    ta, Xa = a.propagate_grid(np.linspace(3000.0, 4000.0, 11))
    tb, Xb = b.propagate_grid(np.linspace(3000.0, 4000.0, 11))
    np.testing.assert_array_equal(Xa, Xb)


def test_jit_and_interpreter_agree_bit_for_bit(oscillator):
    a = oscillator.integrator(tol=1e-13, backend="jit")
    b = oscillator.integrator(tol=1e-13, backend="interp")
    a.propagate_until(50.0)
    b.propagate_until(50.0)
    np.testing.assert_array_equal(a.state, b.state)


def test_state_and_time_can_be_set(oscillator):
    ig = oscillator.integrator()
    ig.t = 1.0
    ig.state = {"x": 0.0, "v": 2.0}  # x = sin(2 (t - 1))
    ig.propagate_until(2.0)
    assert abs(ig.state[0] - np.sin(2.0)) < 1e-14
    with pytest.raises(ValueError, match="expected 2 values"):
        ig.state = [1.0, 2.0, 3.0]
