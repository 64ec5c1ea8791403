"""Errors become Python exceptions with the model diagnostic (file:line:col, caret)."""

import pytest

import taylorc


def test_compile_error_has_position_line_and_caret():
    src = "model bad\nstate x = 1\nder x = foo + 1\n"
    with pytest.raises(taylorc.CompileError) as info:
        taylorc.compile(src, "bad.ode")
    lines = str(info.value).splitlines()
    assert lines[0] == "bad.ode:3:9: error: unknown name 'foo'"
    assert lines[1].endswith("| der x = foo + 1")
    assert lines[2].endswith("|         ^")
    assert isinstance(info.value, ValueError)


def test_load_error_names_the_file(tmp_path):
    path = tmp_path / "m.ode"
    path.write_text("model m\nstate x = 1\nder x = x +\n")
    with pytest.raises(taylorc.CompileError) as info:
        taylorc.load(str(path))
    assert str(info.value).startswith(f"{path}:3:")
    assert "^" in str(info.value).splitlines()[2]
    with pytest.raises(taylorc.CompileError, match="cannot open"):
        taylorc.load(str(tmp_path / "missing.ode"))


def test_bad_arguments_are_value_errors(oscillator):
    with pytest.raises(ValueError, match=r"unknown parameter 'k' \(the model's: w\)"):
        oscillator.integrator(params={"k": 1.0})
    with pytest.raises(ValueError, match="unknown state 'z'"):
        oscillator.integrator(state={"z": 1.0})
    with pytest.raises(ValueError, match="unknown backend 'gpu'"):
        oscillator.integrator(backend="gpu")
    with pytest.raises(ValueError, match="tol"):
        oscillator.integrator(tol=-1.0)


def test_failed_integration_is_a_status_not_an_exception():
    m = taylorc.compile("model blow\nstate x = 1\nder x = x^2\n")  # x = 1 / (1 - t)
    ig = m.integrator(tol=1e-12, max_steps=100_000)
    res = ig.propagate_until(2.0)
    assert not res.ok and res.status in ("non-finite", "step-too-small", "max-steps")
    assert 0.99 < ig.t < 1.0 + 1e-12  # at the pole, within rounding
