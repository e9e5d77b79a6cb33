"""The worked example of examples/python runs as written and draws its figure."""

import os
import subprocess
import sys

from conftest import REPO


def test_learn_example_runs(tmp_path):
    script = REPO / "examples" / "python" / "learn_kinesthetic.py"
    png = tmp_path / "learned.png"
    env = dict(os.environ, MPLBACKEND="Agg")
    r = subprocess.run([sys.executable, str(script), "-o", str(png)], cwd=REPO, env=env,
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert png.stat().st_size > 10000 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "cluster" in r.stdout
