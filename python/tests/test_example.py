"""examples/python/fly_pendulum.py runs, checks itself and writes its PNG."""

import os
import subprocess
import sys

EXAMPLE = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "python", "fly_pendulum.py")


def test_example_writes_png(tmp_path):
    png = tmp_path / "pendulum.png"
    out = subprocess.run([sys.executable, EXAMPLE, "--output", str(png)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert "energy drift" in out.stdout
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000
