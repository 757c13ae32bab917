"""A pitch controller written in Python, driving the full simulation step by step.

The paper's robot on the pivot; every 10 ms the controller reads the pitch, computes a
differential spin rate ``u`` (rad/s) with a PI law (anti-windup by clamping) and commands
``omega = (u, -u)`` (the paper's counter-rotation, which gives the largest turnover torque);
``flagella.PivotStepper`` solves the flagella's hydrodynamics at the new phases and advances
the pitch equation (BDF2), exactly as the library's own closed loops.

    python examples/python/custom_controller.py           # 8 s: 5 deg, then 2 deg
    python examples/python/custom_controller.py --quick   # 2 s, 10 mm segments

Writes ``custom_controller.png`` into ``--out`` (default ``out/python``) when matplotlib is
installed.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import flagella

KP = 2000.0  # rad/s per rad of pitch error
KI = 850.0  # rad/s per (rad s)
U_MAX = 30.0  # rad/s, the motors' limit


def reference(t: float) -> float:
    """The pitch to hold (rad): 5 deg, then 2 deg from t = 4 s."""
    return math.radians(5.0 if t < 4.0 else 2.0)


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("out/python"))
    parser.add_argument("--quick", action="store_true", help="2 s with 10 mm segments")
    args = parser.parse_args(argv)

    segment = 0.01 if args.quick else 0.005
    duration = 2.0 if args.quick else 8.0
    simulation = flagella.Simulation(flagella.Robot.paper(), discretization={"segment_length": segment},
                                     time={"dt": 0.01})
    stepper = simulation.stepper(omega=[0.0, 0.0])
    integral = 0.0
    log = {"time_s": [0.0], "pitch_rad": [stepper.pitch], "reference_rad": [reference(0.0)], "u_rad_s": [0.0]}
    while stepper.time < duration - 1e-9:
        error = reference(stepper.time) - stepper.pitch
        raw = KP * error + KI * integral
        u = max(-U_MAX, min(U_MAX, raw))
        if u == raw:  # integrate only when not saturated (anti-windup)
            integral += error * stepper.dt
        sample = stepper.step([u, -u])
        log["time_s"].append(sample["time_s"])
        log["pitch_rad"].append(sample["pitch_rad"])
        log["reference_rad"].append(reference(sample["time_s"]))
        log["u_rad_s"].append(u)
    final_error = math.degrees(log["pitch_rad"][-1] - log["reference_rad"][-1])
    print(f"{stepper.steps} steps; final pitch {math.degrees(stepper.pitch):.3f} deg (error {final_error:+.3f} deg)")

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (pip install matplotlib): no plot")
        return log
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6, 6), sharex=True, constrained_layout=True)
    top.plot(log["time_s"], [math.degrees(b) for b in log["pitch_rad"]], label="pitch")
    top.plot(log["time_s"], [math.degrees(r) for r in log["reference_rad"]], "--", label="reference")
    top.set(ylabel="pitch (deg)", title="PI controller in Python on the full simulation")
    top.legend()
    bottom.plot(log["time_s"], log["u_rad_s"])
    bottom.set(xlabel="time t (s)", ylabel="differential rate u (rad/s)")
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "custom_controller.png"
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")
    return log


if __name__ == "__main__":
    main()
