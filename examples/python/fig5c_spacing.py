"""The paper's Fig. 5c, d from Python: the turnover torque and the thrust of a counter-rotating
pair of flagella against their axis spacing d/R (R the helix radius), with the library's
figure functions (the numbers of ``flagella figures --only fig5c_torque_vs_spacing``).

    python examples/python/fig5c_spacing.py             # the figure's grid, ~2 s
    python examples/python/fig5c_spacing.py --quick     # 6 spacings, 8 phases per period

Writes ``fig5c_spacing.png`` into ``--out`` (default ``out/python``) when matplotlib is
installed (``pip install matplotlib``); prints the numbers either way. Dimensionless:
``T_bar = T / (mu omega R^2 L)``, ``F_bar = F / (mu omega R L)``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import flagella


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("out/python"))
    parser.add_argument("--quick", action="store_true", help="6 spacings, 8 phase samples")
    args = parser.parse_args(argv)

    if args.quick:
        f = flagella.fig5_spacing(d_over_r=list(np.geomspace(2.5, 20.0, 6)), phase_samples=8)
    else:
        f = flagella.fig5_spacing()
    d = f["d_over_r"]
    thrust_ratio_counter = f["counter_thrust_bar"] / f["isolated_thrust_bar"]
    thrust_ratio_co = f["co_thrust_bar"] / f["isolated_thrust_bar"]
    print(f"{'d/R':>6} {'|T_bar|':>10} {'paper T_bar':>12} {'F/F_iso counter':>16} {'F/F_iso co':>11}")
    for i in range(len(d)):
        print(
            f"{d[i]:6.2f} {abs(f['torque_bar'][i]):10.4f} {abs(f['torque_approx_bar'][i]):12.4f}"
            f" {thrust_ratio_counter[i]:16.4f} {thrust_ratio_co[i]:11.4f}"
        )

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (pip install matplotlib): no plot")
        return f
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    left.loglog(d, np.abs(f["torque_bar"]), "o-", label="exact (RSS, distributed forces)")
    left.loglog(d, np.abs(f["torque_approx_bar"]), "s--", label="paper: ((f1 - f2) x d/2)_y")
    left.set(xlabel="d/R", ylabel="turnover torque |T_bar|", title="Fig. 5c: counter-rotating pair")
    left.legend()
    right.semilogx(d, thrust_ratio_counter, "o-", label="counter-rotating")
    right.semilogx(d, thrust_ratio_co, "s-", label="co-rotating")
    right.axhline(1.0, color="gray", lw=0.8, ls=":")
    right.set(xlabel="d/R", ylabel="thrust / isolated flagellum", title="Fig. 5d: thrust of flagellum 1")
    right.legend()
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "fig5c_spacing.png"
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")
    return f


if __name__ == "__main__":
    main()
