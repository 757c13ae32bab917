#!/usr/bin/env python3
"""One solve of the same two-helix RSS problem by a NumPy/SciPy peer and by flagella, in
one run, as a Markdown table of times and ratios (docs/benchmarks.md, "Against NumPy").

    python3 tools/compare_numpy_peer.py PATH/TO/numpy_rss.py [--sizes 64 256 1024 2048]
        [--solver auto] [--threads 1] [--repeats 5]

The peer is any script with the interface of the reference `numpy_rss.py`: run as
`python3 numpy_rss.py rss N...`, it solves the problem of `examples/peer_problem.rs` (two
right-handed helices at x = -+11 mm, N/2 nodes each, dense assembly + LU + one solve) and
writes its timings to /tmp/peers/numpy_rss_timings.json (`N`, `t_assemble`, `t_lu`,
`t_solve`, `t_total`, `F1z`). Run it single-threaded (this script sets
OPENBLAS_NUM_THREADS=1 etc. for it) on a quiet machine. flagella's side is
`cargo run --release --workspace --example peer_problem` (built first; `--workspace` keeps the
features of the workspace build, `-p flagella` would rebuild every dependency). Both report the
axial force of helix 1 on the fluid; the table shows their relative difference as a check
that the two solve the same system.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
PEER_OUTPUT = Path("/tmp/peers/numpy_rss_timings.json")


def run_peer(peer: Path, sizes: list[int]) -> dict[int, dict]:
    env = dict(os.environ)
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        env[var] = "1"
    PEER_OUTPUT.parent.mkdir(parents=True, exist_ok=True)
    subprocess.run([sys.executable, str(peer), "rss", *map(str, sizes)], check=True, env=env)
    rows = json.loads(PEER_OUTPUT.read_text())
    return {int(r["N"]): r for r in rows}


def run_flagella(sizes: list[int], solver: str, threads: int, repeats: int) -> dict[int, dict]:
    subprocess.run(
        ["cargo", "build", "--release", "--quiet", "--workspace", "--example", "peer_problem"],
        check=True,
        cwd=REPO,
    )
    binary = REPO / "target" / "release" / "examples" / "peer_problem"
    args = [str(binary), *map(str, sizes), "--solver", solver, "--threads", str(threads), "--repeats", str(repeats)]
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    records = [json.loads(line) for line in out.splitlines() if line.strip()]
    return {int(r["nodes"]): r for r in records}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("peer", type=Path, help="path of the NumPy peer script (numpy_rss.py)")
    parser.add_argument("--sizes", type=int, nargs="+", default=[64, 256, 1024, 2048])
    parser.add_argument("--solver", default="auto", choices=["auto", "dense", "iterative", "fast"])
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--repeats", type=int, default=5, help="flagella: best of this many solves")
    args = parser.parse_args()
    if not args.peer.is_file():
        parser.error(f"peer script {args.peer} not found")
    if any(n < 8 for n in args.sizes):
        parser.error("--sizes: at least 8 nodes")
    peer = run_peer(args.peer, args.sizes)
    ours = run_flagella(args.sizes, args.solver, args.threads, args.repeats)
    print(f"flagella: --solver {args.solver}, {args.threads} thread(s), best of {args.repeats}; "
          "NumPy/SciPy: one run, OpenBLAS single-threaded\n")
    print("| nodes | NumPy total | flagella total | speed-up | flagella solver | assemble | factor | solve "
          "| GMRES it. | F1z rel. diff. |")
    print("|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|")
    for n in args.sizes:
        p, r = peer[n], ours[n]
        t = r["timing_s"]
        diff = abs(r["F1z_N"] - p["F1z"]) / abs(p["F1z"])
        print(f"| {n} | {p['t_total'] * 1e3:.2f} ms | {r['total_s'] * 1e3:.2f} ms | {p['t_total'] / r['total_s']:.1f}x "
              f"| {r['solver']} | {t['assemble'] * 1e3:.2f} ms | {t['factor'] * 1e3:.2f} ms | {t['solve'] * 1e3:.2f} ms "
              f"| {r['gmres_iterations']} | {diff:.1e} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
