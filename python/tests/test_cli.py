"""The module and the command line give the same numbers, bit for bit."""

import json
import os
import subprocess

import numpy as np

import taylorc
from conftest import MODELS, OSCILLATOR, executable


def run_cli(*args):
    out = subprocess.run([executable("TAYLORC_EXE"), *args], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def test_kepler_final_state_equals_taylorc_run():
    path = os.path.join(MODELS, "kepler.ode")
    cli = run_cli("run", path, "--t-end", "20", "--tol", "1e-13", "--set", "e=0.7", "--json")
    m = taylorc.load(path)
    ig = m.integrator(tol=1e-13, params={"e": 0.7})
    res = ig.propagate_until(20.0)
    assert res.status == cli["status"] and res.steps == cli["steps"] and ig.order == cli["order"]
    np.testing.assert_array_equal(ig.state, [cli["state"][name] for name in m.states])
    assert ig.outputs == cli["outputs"]


def test_events_equal_taylorc_run(tmp_path):
    path = tmp_path / "osc.ode"
    path.write_text(OSCILLATOR)
    cli = run_cli("run", str(path), "--t-end", "10", "--tol", "1e-14", "--json")
    ig = taylorc.load(str(path)).integrator(tol=1e-14)
    ig.propagate_until(10.0)
    assert [(e["name"], e["t"], e["kind"]) for e in cli["events"]] == ig.events
    assert len(ig.events) == 3  # x = cos(2t) goes down through 0 at pi/4 + n pi
    np.testing.assert_array_equal(ig.state, [cli["state"]["x"], cli["state"]["v"]])


def test_jet_equals_taylorc_jet():
    path = os.path.join(MODELS, "kepler.ode")
    cli = run_cli("jet", path, "--order", "12", "--json")
    m = taylorc.load(path)
    j = m.jet(order=12)
    for i, name in enumerate(m.states):
        np.testing.assert_array_equal(j[i], cli["jet"][name])


def test_jet_of_a_piecewise_model_is_an_error_not_a_crash():
    out = subprocess.run([executable("TAYLORC_EXE"), "jet", os.path.join(MODELS, "ball.ode"), "--order", "3"],
                         capture_output=True, text=True)
    assert out.returncode == 2  # a request the command cannot serve, as a bad option (README: exit codes)
    assert out.stderr == "taylorc: error: jet: models with piecewise definitions or tables are not supported (use run)\n"
