"""taylorc.reentry.simulate returns what `reentry simulate --json` prints."""

import json
import subprocess

import pytest

import taylorc
from conftest import executable


def run_cli(*args):
    out = subprocess.run([executable("REENTRY_EXE"), "simulate", "--json", *args], check=True, capture_output=True,
                         text=True)
    return json.loads(out.stdout)


def test_reference_flight_equals_cli():
    report = taylorc.reentry.simulate()
    assert report == run_cli()
    assert report["outcome"] == "taem" and report["model"] == "horus"
    assert abs(report["H"] - 27500.0) < 50.0  # docs/reentry.md: taem at 27.5 km


def test_wind_and_nodes_equal_cli():
    alpha = [35.0, 32.5, 30.0, 25.0, 20.0, 18.0]
    sigma = [30.0, 40.0, 50.0, 60.0, 45.0, 10.0]
    report = taylorc.reentry.simulate(alpha=alpha, sigma=sigma, wind_seed=3, tol=1e-9, backend="cpp")
    cli = run_cli("--alpha", ",".join(map(str, alpha)), "--sigma", ",".join(map(str, sigma)), "--wind-seed", "3",
                  "--tol", "1e-9", "--backend", "cpp")
    assert report == cli
    assert report["model"] == "horus_wind" and report["wind"]


def test_errors_are_value_errors():
    with pytest.raises(ValueError, match="alpha: expected 6"):
        taylorc.reentry.simulate(alpha=[30.0] * 5)
    with pytest.raises(ValueError, match="alpha node 6"):
        taylorc.reentry.simulate(alpha=[30.0] * 5 + [50.0])
    with pytest.raises(ValueError, match="unknown backend"):
        taylorc.reentry.simulate(backend="fortran")
