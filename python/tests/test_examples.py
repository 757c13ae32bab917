"""The Python examples run (quick settings, no display; the plots need matplotlib, the
numbers do not)."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

EXAMPLES = ["fig5c_spacing.py", "paper_robot_pitch.py", "custom_controller.py"]


@pytest.mark.parametrize("name", EXAMPLES)
def test_the_example_runs(repo, tmp_path, name):
    done = subprocess.run(
        [sys.executable, str(repo / "examples" / "python" / name), "--quick", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        env={**os.environ, "MPLBACKEND": "Agg"},
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        assert "matplotlib is not installed" in done.stdout
    else:
        assert list(tmp_path.glob("*.png")), done.stdout


def test_the_python_controller_tracks(repo, tmp_path):
    done = subprocess.run(
        [sys.executable, str(repo / "examples" / "python" / "custom_controller.py"), "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        env={**os.environ, "MPLBACKEND": "Agg"},
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    error = float(done.stdout.split("error ")[1].split(" deg")[0])
    assert abs(error) < 0.15, done.stdout
