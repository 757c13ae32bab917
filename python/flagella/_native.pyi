"""Type stubs of flagella._native, the Rust extension (re-exported by ``flagella``).

SI units throughout: m, s, kg, N, N m, rad, rad/s, Pa s. Keys and column names carry their
unit (``time_s``, ``pitch_rad``, ``f1z_N``, ``viscosity_Pa_s``).

A *config* is TOML text (a str holding a newline or ``=``), a path (str or
``os.PathLike``) or a dict with the TOML's keys (nested dicts for sections, a list of dicts
for ``[[flagellum]]``; ``None`` values mean the default). Every form goes through the same
parser as the CLI, so a config gives the CLI's numbers to the last bit.
"""

from __future__ import annotations

import os
from typing import Any, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

Config = Union[str, "os.PathLike[str]", Mapping[str, Any]]
FloatArray = npt.NDArray[np.float64]

__version__: str

class FlagellaError(Exception):
    """Base class of the errors of flagella."""

class ConfigError(FlagellaError):
    """An invalid configuration.

    Attributes:
        field: dotted key of the offending value (``"fluid.viscosity"``,
            ``"flagellum[1].pitch"``), or None when the error is not about one key.
        line: 1-based line of the value in the TOML text (None for a dict or a key left out).
        column: 1-based column (as ``line``).
        value: the offending value as text (range errors), else None.
        allowed: the allowed range or rule in words (range errors), else None.
        path: the config file, when the config was a path.
    """

    field: Optional[str]
    line: Optional[int]
    column: Optional[int]
    value: Optional[str]
    allowed: Optional[str]
    path: Optional[str]

class SolveError(FlagellaError):
    """A numerical solve failed: ill-conditioned or singular system, diverged time
    integration, non-finite result."""

class ControlError(FlagellaError):
    """A control objective cannot be met.

    Attributes:
        achievable: the largest reachable value in the unit of the request (rad for a
            pitch), when known.
    """

    achievable: Optional[float]

class RunResult:
    """The result of :func:`run`, :func:`control` or :meth:`Simulation.run`."""

    kind: str
    """``"run"`` or ``"control"``."""
    summary: dict[str, Any]
    """The keys of ``summary.json`` (e.g. ``steady_pitch_rad``, ``mean_thrust_N``)."""
    timeseries: dict[str, FloatArray]
    """The columns of ``timeseries.csv`` (name with unit -> 1-D float64 array), e.g.
    ``time_s``, ``pitch_rad``, ``pitch_deg``, ``f1z_N``, ``torque_approx_y_N_m``."""
    out: Optional[os.PathLike[str]]
    """The output directory, when files were written."""

class SweepResult:
    """The result of :func:`sweep`."""

    total: int
    """Points of the sweep."""
    computed: int
    """Points computed by this call."""
    skipped: int
    """Points found finished on disk (resumed) and skipped."""
    errors: int
    """Points whose result is an error."""
    csv: os.PathLike[str]
    """The merged ``results.csv``."""
    json: os.PathLike[str]
    """The merged ``results.json``."""
    results: dict[str, Any]
    """The points as columns: ``index`` (int64), the axis keys and the outputs (float64,
    NaN where a point has none; units in the names, e.g. ``thrust_1_N``), ``error`` (a
    list of str or None)."""

def resistance(config: Config) -> dict[str, Any]:
    """The 6x6 grand resistance matrix of a rigid set of filaments (``flagella resistance``).

    ``config`` has the keys of ``examples/table1_flagellum.toml`` (``model``,
    ``reference_point``, ``[fluid]``, ``[discretization]``, ``[[filament]]``).

    Returns the CLI's JSON as a dict, with ``"resistance"`` a (6, 6) float64 array ``K``:
    ``[F; T]`` on the body ``= -K [U; Omega]``, rows and columns (x, y, z, rot_x, rot_y,
    rot_z) about ``reference_point`` (m); blocks in N s/m, N s and N m s. Also ``axial``
    (``drag_A_N_s_per_m``, ``thrust_B_N_s``, ``torque_D_N_m_s``), ``relative_asymmetry``,
    ``viscosity_Pa_s``, ``nodes``, ``filaments``, ``condition_estimate_1norm``, ...
    """

def run(config: Optional[Config] = None, out: Optional[Union[str, os.PathLike[str]]] = None) -> RunResult:
    """Simulates the robot (``flagella run``): the paper's robot on the pivot, counter-rotating
    at 20.94 rad/s for 15 s, when ``config`` is None.

    Writes ``timeseries.csv``, ``summary.json``, ``config_used.toml``, the ParaView series
    and ``manifest.json`` into ``out`` only when it is given (the CLI's files but its plots).
    Releases the GIL; Ctrl-C raises ``KeyboardInterrupt``.
    """

def modes(config: Optional[Config] = None) -> dict[str, Any]:
    """The locomotion modes of the spin-sign patterns (``flagella modes --json``): for each,
    the period-averaged force (``force_N``) and torque (``torque_N_m``) on the body about
    the head centre, the overdamped velocity (``velocity_m_s``) and angular velocity
    (``angular_velocity_rad_s``), body frame, and the classified ``motion``."""

def control(config: Optional[Config] = None, out: Optional[Union[str, os.PathLike[str]]] = None) -> RunResult:
    """Attitude control (``flagella control``; a ``[control]`` section, see
    ``examples/control_pid.toml``): identification, the inverse problem, the open-loop, PID
    or LQR controller on the pivot, or the free swimmer's steering. Files into ``out`` as
    :func:`run`."""

def sweep(
    config: Config, out: Union[str, os.PathLike[str]], threads: Optional[int] = None
) -> SweepResult:
    """A parameter sweep (``flagella sweep``; see ``examples/sweep_pitch_vs_omega.toml``)
    into the directory ``out``: one file per point under ``out/points`` as soon as it is
    finished, then ``results.csv`` and ``results.json``. Resumes: points already on disk
    are skipped. ``threads`` workers (default ``SLURM_CPUS_PER_TASK``, else the CPUs).
    Ctrl-C stops it (``KeyboardInterrupt``) with the finished points kept."""

def flow(
    config: Optional[Config] = None,
    time: float = 0.0,
    points: int = 40,
    out: Optional[Union[str, os.PathLike[str]]] = None,
) -> dict[str, Any]:
    """The velocity field around the robot held at rest with its motors spinning
    (``flagella flow``): the head a regularized Stokeslet surface, a ``[wall]`` in the solve,
    the flagella at the phase their motors have turned to at ``time`` (s), a grid of about
    ``points`` points ([4, 200]) along the robot.

    Returns ``x_m``, ``y_m``, ``z_m`` (grid axes, float64 arrays), ``velocity_m_s`` (float64,
    shape (nx, ny, nz, 3): ``velocity_m_s[i, j, k]`` at ``(x_m[i], y_m[j], z_m[k])``, body
    frame, zero inside the head and beyond a wall) and the keys of ``flow.json``
    (``time_s``, ``grid_origin_m``, ``grid_spacing_m``, ``grid_dims``,
    ``max_speed_m_per_s``, ...). Writes ``flow.vti`` and ``flow.json`` into ``out`` only when
    it is given (the slice plots are the CLI's)."""

def fig5_spacing(
    d_over_r: Optional[Sequence[float]] = None, phase_samples: Optional[int] = None
) -> dict[str, Any]:
    """The data of the paper's Fig. 5c, d: the counter-rotating pair of the Fig. 5 flagellum
    (``R = 6.4 mm``, ``lambda/l = 1/3``, ``R/lambda = 0.2``) against the axis spacing
    ``d/R`` (default the figure's grid, the one ``flagella figures`` uses).

    Returns arrays (dimensionless, ``F_bar = F / (mu omega R L)``, ``T_bar = T / (mu omega
    R^2 L)``, ``L = sqrt((2 pi R)^2 + lambda^2)``): ``d_over_r``, ``torque_bar`` (exact
    turnover torque), ``torque_approx_bar`` (the paper's point-force formula),
    ``counter_thrust_bar``, ``co_thrust_bar`` (thrust of flagellum 1, counter- and
    co-rotating), ``counter_force_bar``, ``co_force_bar`` (``|F|``), the isolated
    flagellum's ``isolated_thrust_bar`` and ``isolated_force_bar`` (floats), and
    ``design`` (``helix_radius_m``, ``pitch_m``, ``axial_length_m``, ``filament_radius_m``).
    ``phase_samples`` phases per period (default 32)."""

class Robot:
    """A head and its flagella: the ``[head]`` and ``[[flagellum]]`` (or ``[flagella]`` +
    ``[spin]``) tables of a run configuration."""

    def __init__(self, flagella: Sequence[Mapping[str, Any]], head: Optional[Mapping[str, Any]] = None) -> None:
        """One dict per flagellum with the keys of a ``[[flagellum]]`` table (``position``
        (m, body frame), ``direction``, ``phase`` (rad), ``omega`` (rad/s), ``helix_radius``,
        ``pitch``, ``axial_length``, ``filament_radius``, ``shaft_length`` (m),
        ``handedness``, ...); ``head`` with the keys of ``[head]`` (``shape``, ``radius``,
        ``height`` (m), ``mass`` (kg), ``com_offset`` (m), ...). Raises ConfigError."""

    @staticmethod
    def paper() -> Robot:
        """The paper's robot (Table I): a cylindrical head (r = 25 mm, h = 43 mm, 0.1 kg)
        and two right-handed flagella (R = 6.36 mm, lambda = 31.8 mm, l = 95.4 mm) 22 mm
        apart, counter-rotating at 20.94 rad/s."""

    @staticmethod
    def pair(
        flagella: Optional[Mapping[str, Any]] = None,
        spin: Optional[Mapping[str, Any]] = None,
        head: Optional[Mapping[str, Any]] = None,
    ) -> Robot:
        """The paper's layout with the ``[flagella]`` (shared geometry, ``spacing`` m) and
        ``[spin]`` (``omega`` rad/s, one per flagellum) shorthand tables."""

    @property
    def count(self) -> int:
        """Number of flagella."""

    @property
    def config(self) -> dict[str, Any]:
        """The robot's tables as a dict."""

    def resistance(
        self,
        phase: Optional[Sequence[float]] = None,
        reference_point: Optional[Sequence[float]] = None,
        model: Optional[str] = None,
        fluid: Optional[Mapping[str, Any]] = None,
        discretization: Optional[Mapping[str, Any]] = None,
    ) -> dict[str, Any]:
        """The grand resistance matrix of the flagella held rigid at ``phase`` (rad, one per
        flagellum; default the initial phases) about ``reference_point`` (m, body frame;
        default the head centre), with ``model`` (``"rss"``, ``"rft-gray-hancock"``,
        ``"rft-lighthill"``), ``fluid`` and ``discretization`` sections; the dict of
        :func:`resistance`."""

class PivotStepper:
    """A pivot simulation advanced one step at a time from Python (custom controllers).

    Each :meth:`step` moves the motors linearly from their current rates to the requested
    ones over ``dt`` (the phases advance by the trapezoid), solves the flagella's loads at
    the new phases and advances the pitch equation with the run's integrator (BDF2 by
    default), exactly as the library's own closed loops.
    """

    time: float
    """Time (s)."""
    pitch: float
    """Pitch beta (rad)."""
    rate: float
    """Pitch rate (rad/s)."""
    dt: float
    """The step (s)."""
    steps: int
    """Steps taken."""
    righting_stiffness: float
    """``m g r_m`` (N m): the largest righting moment."""

    def step(self, omega: Sequence[float], torque: float = 0.0) -> dict[str, Any]:
        """One step with the motors reaching ``omega`` (rad/s, one per flagellum) and an
        external torque ``torque`` (N m, about y_B); returns :meth:`sample`. Raises
        ConfigError (``.field`` ``omega``/``torque``) or SolveError (diverged)."""

    def sample(self) -> dict[str, Any]:
        """``time_s``, ``pitch_rad``, ``pitch_rate_rad_s``, ``omega_rad_s`` (array),
        ``force_N`` and ``torque_N_m`` ((n, 3) arrays: each flagellum's load on the body,
        body frame, torque about the pivot), ``torque_y_N_m`` (flagella, about y_B),
        ``torque_approx_y_N_m`` (the paper's point-force formula), ``damping_N_m_s``."""

class Simulation:
    """A robot in a set-up: the sections of a run configuration besides the robot's.
    ``flagella.run(simulation.config)`` is ``simulation.run()``, to the last bit."""

    def __init__(
        self,
        robot: Optional[Robot] = None,
        *,
        setup: Optional[str] = None,
        model: Optional[str] = None,
        coupling: Optional[str] = None,
        fluid: Optional[Mapping[str, Any]] = None,
        discretization: Optional[Mapping[str, Any]] = None,
        pivot: Optional[Mapping[str, Any]] = None,
        free: Optional[Mapping[str, Any]] = None,
        time: Optional[Mapping[str, Any]] = None,
        modes: Optional[Mapping[str, Any]] = None,
    ) -> None:
        """``robot`` (default :meth:`Robot.paper`); ``setup`` ``"pivot"`` (default),
        ``"free"`` or ``"clamped"``; ``model`` ``"rss"`` (default), ``"rft-gray-hancock"``,
        ``"rft-lighthill"``; ``coupling`` ``"paper"`` (default) or ``"coupled"``; the
        sections as dicts: ``fluid`` (``viscosity`` Pa s, ``density`` kg/m^3),
        ``discretization`` (``segment_length`` m, ``epsilon_factor``, ...), ``pivot``
        (``point`` m, ``initial_pitch`` rad, ``initial_rate`` rad/s), ``free``
        (``position`` m, ``initial_pitch`` rad, ``orientation``), ``time`` (``dt``,
        ``duration`` s, ``integrator``, ``output_every``, ``vtk_every``), ``modes``.
        Raises ConfigError naming the field."""

    @property
    def config(self) -> dict[str, Any]:
        """The whole run configuration as a dict."""

    def to_toml(self) -> str:
        """The configuration as TOML text (for ``flagella run CONFIG.toml``)."""

    def run(
        self,
        duration: Optional[float] = None,
        dt: Optional[float] = None,
        out: Optional[Union[str, os.PathLike[str]]] = None,
    ) -> RunResult:
        """Runs for ``duration`` (s) in steps of ``dt`` (s) (default the ``time``
        section's: 15 s, 0.01 s); files into ``out`` as :func:`run`."""

    def modes(self) -> dict[str, Any]:
        """The locomotion modes (as :func:`modes`)."""

    def resistance(
        self, phase: Optional[Sequence[float]] = None, reference_point: Optional[Sequence[float]] = None
    ) -> dict[str, Any]:
        """The flagella's resistance matrix with this simulation's model, fluid and
        discretisation (as :meth:`Robot.resistance`)."""

    def stepper(self, omega: Optional[Sequence[float]] = None) -> PivotStepper:
        """A :class:`PivotStepper` of this (pivot) simulation, the motors starting at
        ``omega`` (rad/s; default the motors' rates at t = 0), step ``time.dt``."""
