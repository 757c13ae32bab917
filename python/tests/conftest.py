"""Shared fixtures: the repository, the test configs and the release CLI binary the Python
results are compared with (``FLAGELLA_CLI``, else ``target/release/flagella``, built by
``cargo test --release --workspace`` or ``cargo build --release``)."""

from __future__ import annotations

import csv
import json
import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
DATA = Path(__file__).resolve().parent / "data"


def cli_path() -> Path:
    given = os.environ.get("FLAGELLA_CLI")
    if given:
        return Path(given)
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    return target / "release" / "flagella"


@pytest.fixture(scope="session")
def cli():
    """Runs the CLI with arguments, returning its standard output; fails with its stderr."""
    binary = cli_path()
    if not binary.is_file():
        pytest.fail(f"the release CLI {binary} is missing: run `cargo build --release` first")

    def call(*args: str) -> str:
        done = subprocess.run([str(binary), *map(str, args)], capture_output=True, text=True)
        assert done.returncode == 0, f"flagella {' '.join(map(str, args))} failed:\n{done.stderr}"
        return done.stdout

    return call


@pytest.fixture
def data() -> Path:
    return DATA


@pytest.fixture
def repo() -> Path:
    return REPO


def read_csv_columns(path: Path) -> dict[str, list[float]]:
    """The columns of a CSV written by the CLI, each cell read with float() (exact: the CLI
    writes shortest round-trip numbers)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {name: [float(r[c]) if r[c] else float("nan") for r in body] for c, name in enumerate(header)}


def read_json(path: Path):
    return json.loads(Path(path).read_text())
