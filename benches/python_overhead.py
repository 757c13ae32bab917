"""Overhead of the Python layer on one resistance matrix of the paper robot.

Times ``flagella.resistance(toml_text)`` (and ``Robot.paper().resistance()``) from Python
against the same library work done entirely in Rust (parse, build, solve, report:
``flagella._native._rust_resistance_seconds``), interleaved, and prints the medians and the
overhead ``python / rust - 1``. The target is below 10 %. Not a test (timing is never
asserted in the test suite):

    python benches/python_overhead.py [--repeats 300]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import flagella
from flagella import _native

CONFIG = Path(__file__).resolve().parents[1] / "python" / "tests" / "data" / "paper_pair_resistance.toml"


def main(argv: list[str] | None = None) -> float:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=300)
    args = parser.parse_args(argv)
    text = CONFIG.read_text()
    robot = flagella.Robot.paper()
    # Warm up (first-call costs: imports, allocator, caches).
    for _ in range(20):
        flagella.resistance(text)
        robot.resistance()
    _native._rust_resistance_seconds(text, 20)

    python, objects, rust = [], [], []
    for _ in range(args.repeats):
        start = time.perf_counter()
        flagella.resistance(text)
        python.append(time.perf_counter() - start)
        start = time.perf_counter()
        robot.resistance()
        objects.append(time.perf_counter() - start)
        rust.extend(_native._rust_resistance_seconds(text, 1))
    r, p, o = (statistics.median(x) for x in (rust, python, objects))
    overhead = p / r - 1.0
    nodes = flagella.resistance(text)["nodes"]
    print(f"paper robot, {nodes} nodes (RSS, 5 mm segments), median of {args.repeats}:")
    print(f"  Rust (parse + build + solve + report):     {r * 1e3:8.3f} ms")
    print(f"  Python flagella.resistance(toml_text):     {p * 1e3:8.3f} ms  overhead {100 * overhead:+.2f} %")
    print(f"  Python Robot.paper().resistance():         {o * 1e3:8.3f} ms  ({100 * (o / r - 1):+.2f} % vs the Rust time)")
    fastest = min(python) / min(rust) - 1.0
    print(f"  fastest calls: Rust {min(rust) * 1e3:.3f} ms, Python {min(python) * 1e3:.3f} ms, overhead {100 * fastest:+.2f} %")
    print("target: overhead < 10 %:", "met" if overhead < 0.10 else "NOT met")
    return overhead


if __name__ == "__main__":
    main()
