"""flagella: multi-flagellated robots in Stokes flow, from Python.

A thin layer over the Rust library that the ``flagella`` command-line tool uses: the same
configurations (TOML text, a path, or a dict with the TOML's keys), the same functions and
so the same numbers, to the last bit. SI units throughout (m, s, kg, N, rad); column and
key names carry their unit (``time_s``, ``pitch_rad``, ``f1z_N``).

Functions (one per CLI verb):

* :func:`resistance` -- the 6x6 grand resistance matrix of rigid filaments;
* :func:`run` -- a pivot, free-swimming or clamped simulation;
* :func:`modes` -- the locomotion modes of the spin-sign patterns;
* :func:`control` -- attitude control (open loop, PID, LQR; free-swimming steering);
* :func:`sweep` -- a resumable parameter sweep;
* :func:`flow` -- the velocity field around the robot (head and wall in the solve);
* :func:`fig5_spacing` -- the data of the paper's Fig. 5c, d.

Objects: :class:`Robot`, :class:`Simulation`, :class:`PivotStepper` (a pivot simulation
stepped from Python, for controllers written in Python).

Errors: :class:`ConfigError` (``.field``, ``.line``), :class:`SolveError`,
:class:`ControlError`, all :class:`FlagellaError`; Ctrl-C interrupts long calls
(``KeyboardInterrupt``), a sweep keeping its finished points on disk.

See docs/python.md for the reference.
"""

from ._native import (
    ConfigError,
    ControlError,
    FlagellaError,
    PivotStepper,
    Robot,
    RunResult,
    Simulation,
    SolveError,
    SweepResult,
    __version__,
    control,
    fig5_spacing,
    flow,
    modes,
    resistance,
    run,
    sweep,
)

__all__ = [
    "ConfigError",
    "ControlError",
    "FlagellaError",
    "PivotStepper",
    "Robot",
    "RunResult",
    "Simulation",
    "SolveError",
    "SweepResult",
    "__version__",
    "control",
    "fig5_spacing",
    "flow",
    "modes",
    "resistance",
    "run",
    "sweep",
]
