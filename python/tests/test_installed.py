"""The package installed by `cmake --install` (the staging prefix) stands alone."""

import os

import numpy as np

import taylorc

STAGING = os.path.realpath(os.environ["TAYLORC_STAGING"])


def test_imported_from_the_prefix():
    assert os.path.realpath(taylorc.__file__).startswith(STAGING + os.sep)
    models = os.path.realpath(taylorc.reentry.MODELS_DIR)
    assert models == os.path.join(STAGING, "share", "taylorc", "models")
    assert os.path.isfile(os.path.join(models, "horus.ode"))


def test_installed_models_fly():
    ig = taylorc.load(os.path.join(taylorc.reentry.MODELS_DIR, "pendulum.ode")).integrator(tol=1e-14)
    e0 = ig.outputs["energy"]
    ig.propagate_until(10.0)
    assert abs(ig.outputs["energy"] - e0) < 1e-12
    report = taylorc.reentry.simulate(backend="interp", tol=1e-8)
    assert report["outcome"] == "taem"
    assert np.isfinite(report["t"])
