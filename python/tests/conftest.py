"""Shared pieces of the Python suites: the executables and models of the build."""

import os

import pytest

MODELS = os.environ.get("TAYLORC_MODELS_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "models"))

OSCILLATOR = """
model osc
param w = 2.0
state x = 1
state v = 0
der x = v
der v = -w^2 * x
output energy = (v^2 + w^2 * x^2) / 2
event crossing: x down -> record
"""


@pytest.fixture
def oscillator():
    import taylorc
    return taylorc.compile(OSCILLATOR, "osc.ode")


def executable(name):
    path = os.environ.get(name)
    if not path:
        pytest.fail(f"${name} is not set (ctest sets it)")
    return path
