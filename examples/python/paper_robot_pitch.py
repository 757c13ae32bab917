"""The paper's robot on the pivot from Python: counter-rotating at 20.94 rad/s, the pitch
rises to its steady state (the run of ``flagella run`` without a config).

    python examples/python/paper_robot_pitch.py           # 15 s, 5 mm segments, ~0.2 s
    python examples/python/paper_robot_pitch.py --quick   # 3 s, 10 mm segments

Writes ``paper_robot_pitch.png`` into ``--out`` (default ``out/python``) when matplotlib is
installed; prints the steady pitch either way.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import flagella


def main(argv: list[str] | None = None) -> flagella.RunResult:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("out/python"))
    parser.add_argument("--quick", action="store_true", help="3 s with 10 mm segments")
    args = parser.parse_args(argv)

    robot = flagella.Robot.paper()
    if args.quick:
        simulation = flagella.Simulation(robot, discretization={"segment_length": 0.01})
        result = simulation.run(duration=3.0, dt=0.01)
    else:
        result = flagella.Simulation(robot).run()
    s = result.summary
    analytic = s["steady_pitch_analytic_rad"]
    print(f"steady pitch: simulated {s['steady_pitch_deg']:.3f} deg, analytic {math.degrees(analytic):.3f} deg")
    print(f"mean thrust per flagellum (N): {s['mean_thrust_N']}")

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (pip install matplotlib): no plot")
        return result
    t = result.timeseries["time_s"]
    fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
    ax.plot(t, result.timeseries["pitch_deg"], label="simulated pitch")
    ax.axhline(math.degrees(analytic), ls="--", color="k", lw=1, label="analytic steady state")
    ax.set(xlabel="time t (s)", ylabel="pitch beta (deg)", title="Paper robot on the pivot, 20.94 rad/s")
    ax.legend()
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "paper_robot_pitch.png"
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")
    return result


if __name__ == "__main__":
    main()
