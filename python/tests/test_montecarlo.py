"""taylorc.reentry.montecarlo returns the rows `reentry montecarlo --out` writes."""

import csv
import subprocess

import numpy as np
import pytest

import taylorc
from conftest import executable


def cli_rows(tmp_path, *args):
    out = tmp_path / "mc.csv"
    subprocess.run([executable("REENTRY_EXE"), "montecarlo", "--progress", "off", "--out", str(out), *args],
                   check=True, capture_output=True, text=True)
    with open(out, newline="") as f:
        return list(csv.DictReader(f))


def assert_rows_equal(rows, cli):
    assert len(rows) == len(cli)
    for got, want in zip(rows, cli):
        for name in taylorc.reentry.MONTECARLO_COLUMNS:
            if name == "cpu_us":
                continue  # the flight's CPU time: the only column that differs between runs
            if name in ("outcome", "status"):
                assert got[name] == want[name], name
            else:  # %.17g in the CSV reads back as the same double
                assert float(got[name]) == float(want[name]), (name, got[name], want[name])


def test_rows_equal_cli(tmp_path):
    rows = taylorc.reentry.montecarlo(6, seed=11, tol=1e-8, backend="cpp", threads=2)
    assert rows.dtype.names == tuple(taylorc.reentry.MONTECARLO_COLUMNS)
    assert list(rows["index"]) == list(range(6))
    assert np.all(rows["wind_seed"] == -1)
    assert np.all(rows["steps"] > 0) and np.all(rows["cpu_us"] > 0)
    assert_rows_equal(rows, cli_rows(tmp_path, "--n", "6", "--seed", "11", "--tol", "1e-8", "--backend", "cpp",
                                     "--threads", "1"))


def test_wind_and_uniform_controls_equal_cli(tmp_path):
    rows = taylorc.reentry.montecarlo(3, seed=5, wind=True, controls="uniform", tol=1e-7, backend="cpp", threads=1)
    assert np.all(rows["wind_seed"] >= 0)
    assert np.all((rows["alpha1"] >= 15) & (rows["alpha1"] <= 40))
    assert_rows_equal(rows, cli_rows(tmp_path, "--n", "3", "--seed", "5", "--wind", "--controls", "uniform", "--tol",
                                     "1e-7", "--backend", "cpp"))


def test_bad_options_are_value_errors():
    with pytest.raises(ValueError, match="--n"):
        taylorc.reentry.montecarlo(0, backend="cpp")
    with pytest.raises(ValueError, match="--tol"):
        taylorc.reentry.montecarlo(2, tol=0.0, backend="cpp")
    with pytest.raises(ValueError):
        taylorc.reentry.montecarlo(2, controls="sideways", backend="cpp")
