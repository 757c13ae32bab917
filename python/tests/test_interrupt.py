"""Ctrl-C during a long sweep: SIGINT to a Python process running ``flagella.sweep`` stops
it promptly with ``KeyboardInterrupt``; the points it finished are on disk (valid point
files), the one it was computing is not, and running the same sweep again resumes."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import flagella

SCRIPT = """
import sys, flagella
flagella.sweep(sys.argv[1], sys.argv[2], threads=1)
print("finished")
"""


def default_sigint() -> None:
    """In the child before exec: SIGINT to its default action. A process started in the
    background of a non-interactive shell (``cmd &``, nohup) inherits SIGINT ignored, and a
    Python started with it ignored installs no KeyboardInterrupt handler: the test would
    measure the launcher, not flagella."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def point_files(out: Path) -> list[Path]:
    points = out / "points"
    return sorted(points.glob("point_*.json")) if points.is_dir() else []


def test_ctrl_c_during_a_sweep_keeps_the_finished_points(data, tmp_path):
    config = data / "slow_sweep.toml"
    out = tmp_path / "sweep"
    child = subprocess.Popen(
        [sys.executable, "-c", SCRIPT, str(config), str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        preexec_fn=default_sigint,
        text=True,
    )
    try:
        deadline = time.monotonic() + 120
        while len(point_files(out)) < 2:
            assert child.poll() is None, child.communicate()
            assert time.monotonic() < deadline, "no point finished in 120 s"
            time.sleep(0.05)
        child.send_signal(signal.SIGINT)
        interrupted_at = time.monotonic()
        stdout, stderr = child.communicate(timeout=60)
    finally:
        if child.poll() is None:
            child.kill()
    stopped_after = time.monotonic() - interrupted_at
    assert child.returncode != 0
    assert "KeyboardInterrupt" in stderr, stderr
    assert "finished" not in stdout
    # Promptly: within the current time step, not at the end of the point or the sweep.
    assert stopped_after < 10, stopped_after
    finished = point_files(out)
    assert 2 <= len(finished) < 12, [p.name for p in finished]
    for p in finished:
        point = json.loads(p.read_text())
        assert point.get("error") is None, point
    # No temporary file of a point stopped half-way stays under a final name.
    assert not (out / "results.csv").exists()
    # Resuming computes only the rest.
    result = flagella.sweep(config, out, threads=2)
    assert (result.total, result.skipped, result.computed) == (12, len(finished), 12 - len(finished))
    assert result.errors == 0
    assert os.path.isfile(result.csv)
    assert len(result.results["steady_pitch_rad"]) == 12


RUN_SCRIPT = """
import flagella
print("started", flush=True)
flagella.run({"discretization": {"segment_length": 0.01},
              "time": {"duration": 600.0, "dt": 0.001, "vtk_every": 0, "output_every": 100}})
print("finished")
"""


def test_ctrl_c_stops_a_long_run_promptly():
    child = subprocess.Popen(
        [sys.executable, "-c", RUN_SCRIPT],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=default_sigint,
    )
    try:
        assert child.stdout.readline().strip() == "started"
        time.sleep(1.0)
        assert child.poll() is None, child.communicate()
        child.send_signal(signal.SIGINT)
        interrupted_at = time.monotonic()
        stdout, stderr = child.communicate(timeout=60)
    finally:
        if child.poll() is None:
            child.kill()
    assert time.monotonic() - interrupted_at < 5
    assert child.returncode != 0 and "KeyboardInterrupt" in stderr, stderr
    assert "finished" not in stdout
